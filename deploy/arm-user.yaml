# pbi-user at the arm's table: deploy/user.yaml with the arm and the pick-and-place.
user_id: sim-user          # GloveSample.user_id (pbi-gesture may listen to one user only)
user_seed: 7               # the person's hands: size, speed, style, tremor, glove errors
robot_id: arm              # the robot they watch for `wait until` (deploy/arm.yaml)
voice: slt                 # flite voice
microphone: sim-user-mic   # AudioChunk.source_id
noise_rms: 30              # room noise between utterances, 16-bit units
# The tracker's transmitter as measured from the robot's home: x y z (m), yaw (rad), and
# where it really is relative to that (as in deploy/glove.yaml).
transmitter: [-0.5, -1.5, 0.9, 0.0]
transmitter_error: [0.01, -0.005, 0.0]
scenario: scenarios/arm-pick-place.yaml   # relative to this file
listen_timeout: 30         # s for pbi-gesture and pbi-speech to subscribe before the first step (0: none)
log_level: info
