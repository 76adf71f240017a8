# pbi-glove for the main job: a simulated user performs this script over and over.
# Steps: hand/script.hpp ("[left|right|both] SYMBOL [at X Y [and X Y]] [hold S] [cycles N]
# [for S]", "[hand] garbage S", "pause S"); targets in metres, world frame (robot's home).
source: simulated
user_id: sim-user
user_seed: 7
repeat: true
script:
  - pause 1.0
  - right PTI at 2.0 1.5 hold 1.0
  - pause 1.0
  - right WVF for 2.0
  - pause 1.0
  - both PTI at 1.0 0.5 and 3.0 2.0 hold 1.0
  - pause 1.0
  - right TNO cycles 2
  - garbage 2.0
  - both GPW hold 0.8
  - pause 1.5
# The tracker's transmitter as measured from the robot's home: x y z (m), yaw (rad), and
# (simulated only) where it really is relative to that.
transmitter: [-0.5, -1.5, 0.9, 0.0]
transmitter_error: [0.01, -0.005, 0.0]
max_age: 0.5
log_level: info
