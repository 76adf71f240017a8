# Two simulated robots in the lab, yellow (starting at home) and green (starting at
# 1.0 1.2, deploy/robot-green.yaml), every other service once, and the simulated person
# of deploy/scenarios/tworobots.yaml, who sends yellow to a pointed place and green home.
# `pbi up deploy/tworobots.launch`; tests/e2e/tworobots runs it and checks the outcome.
pbi-robot --config deploy/robot.yaml --robot-id yellow
pbi-robot --config deploy/robot-green.yaml
pbi-gesture --config deploy/gesture.yaml
pbi-speech --config deploy/speech.yaml
pbi-interpret --config deploy/interpret-tworobots.yaml
pbi-arbiter --config deploy/arbiter.yaml
pbi-user --config deploy/user.yaml --scenario deploy/scenarios/tworobots.yaml
