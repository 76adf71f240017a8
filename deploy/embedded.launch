# The main job: the embedded default, every service on this host, a simulated robot
# and a simulated user (pbi-user: gloves and voice) performing thesis scenario 1. `pbi up deploy/embedded.launch` starts each line's executable
# from build/bin with its arguments, and stops them all on Ctrl-C. A line whose
# executable is not built yet is skipped with a note.
pbi-robot --config deploy/robot.yaml
pbi-gesture --config deploy/gesture.yaml
pbi-speech --config deploy/speech.yaml
pbi-interpret --config deploy/interpret.yaml
pbi-arbiter --config deploy/arbiter.yaml
pbi-display --config deploy/display.yaml
pbi-user --config deploy/user.yaml --stay
