# The main job with the simulated arm in place of the Cye: the same services,
# the arm's executor (deploy/arm.yaml, kind arm), its grammar and semantics, and a
# simulated person who teaches and replays a pick-and-place by speech and pointing
# (deploy/scenarios/arm-pick-place.yaml). `pbi up deploy/arm.launch [--without pbi-user]`;
# the GUI shows the tool as the robot on http://localhost:8080/.
restart pbi-robot --config deploy/arm.yaml
restart pbi-gesture --config deploy/gesture.yaml
restart pbi-speech --config deploy/speech-arm.yaml
restart pbi-interpret --config deploy/interpret-arm.yaml
restart pbi-arbiter --config deploy/arbiter.yaml
restart pbi-display --config deploy/display.yaml
pbi-user --config deploy/arm-user.yaml --stay
