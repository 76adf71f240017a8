# pbi-interpret for the arm: the arm's semantics database, the arm as the one
# robot addressed. The other keys as in deploy/interpret.yaml.
# `pbi-interpret --config deploy/interpret-arm.yaml [--library FILE]`.
log_level: info
semantics: semantics-arm.xml # relative to this file
binding_window: 1.5          # s: a deictic word binds the nearest pointing gesture this close
gesture_latency: 0.6         # s more to wait for the gesture event
gesture_history: 20          # s of gestures kept for binding
robots: [arm]                # deploy/arm.yaml's robot_id
names:
  arm: [arm, robot]          # words that address it ("arm go there")
address_words: []
intention:
  enable: false              # the program models are trained on the mobile robot's paths
