# pbi-interpret: speech + gesture -> TaskRequests (thesis 5.2), the program library's writer.
# Every key is optional. `pbi-interpret --config deploy/interpret.yaml [--library FILE]`.
log_level: info
semantics: semantics.xml     # the semantics database (Table 5), relative to this file
# library: programs.pb       # the program library file, relative to this file; default
                             # $XDG_DATA_HOME/pbi/programs.pb, else ~/.local/share/pbi/programs.pb
binding_window: 1.5          # s: a deictic word binds the nearest pointing gesture this close, before or after
gesture_latency: 0.6         # s more to wait for the gesture event (the spotter decides ~150-300 ms late)
gesture_history: 20          # s of gestures kept for binding
gesture_rate: 50             # gesture events a second per user_id; beyond: dropped, counted
gesture_burst: 100           # events a user may send at once
inbox_gestures: 1024         # gesture events waiting for the service loop; beyond: dropped, counted
robots: [cye]                # robot ids (deploy/robot.yaml's robot_id); the first is addressed at start
names:
  cye: [cye, yellow]         # words that address it ("yellow robot go there")
address_words: [yellow, green, black]   # colours: one that names no robot is refused
intention:                   # intention recognition (thesis 6): suggests the rest of a stored program
  enable: true
  # models: programs.models.pb   # the program models, relative to this file; default next to
                                 # the library (programs.pb -> programs.models.pb)
  min_confidence: 0.5        # 0..1: the program's share of the recognizer's tokens
  goal_arcs: false           # true: a Goto's arc as a cone to its goal (common/intention/README.md)
  min_steps: 10              # 5 Hz ticks (2 s) the program must be the most likely before it is suggested
  min_state: 1               # primitive (0-based) that must be under way: 1 = the user did the first one
  priority: 3                # of the accepted remainder (programs run at 3)
  reset_jump: 1.0            # m: a pose jump this large restarts recognition
