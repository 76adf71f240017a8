# The main job: the embedded default, every service on this host, a simulated robot
# and a simulated user (pbi-user: gloves and voice) performing thesis scenario 1. The GUI
# (pbi-display, http://localhost:8080) and the Foxglove bridge (pbi-foxglove,
# ws://localhost:8765) watch it.
# `pbi up deploy/embedded.launch` starts each line's executable from build/bin with its
# arguments and stops them all on Ctrl-C; a `restart` line is started again when it dies
# (a death is reported either way). `--without pbi-user` leaves the simulated person out,
# for a person with a microphone (pbi-speech input) and the GUI.
restart pbi-robot --config deploy/robot.yaml
restart pbi-gesture --config deploy/gesture.yaml
restart pbi-speech --config deploy/speech.yaml
restart pbi-interpret --config deploy/interpret.yaml
restart pbi-arbiter --config deploy/arbiter.yaml
restart pbi-display --config deploy/display.yaml
restart pbi-foxglove --config deploy/foxglove.yaml
pbi-user --config deploy/user.yaml --stay
