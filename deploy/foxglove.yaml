# pbi-foxglove: every PBI topic live in Foxglove (open a Foxglove WebSocket connection to
# ws://localhost:8765, then the layout deploy/foxglove/pbi-layout.json). Every key is
# optional; units SI. `pbi-foxglove --config deploy/foxglove.yaml [--port N] [--address A]`.
log_level: info
address: 127.0.0.1         # loopback only; 0.0.0.0 lets other hosts connect (then set
                           # access_token_file: anyone who can reach the port may watch)
port: 8765                 # Foxglove's default; 0 picks a free port
max_clients: 32            # WebSocket clients at once; more are refused (HTTP 503)
event_limit: 1000          # event messages waiting per client before the oldest drops
queue_mib: 8               # MiB of event messages waiting per client, at most; state and
                           # stream topics keep only their newest message per key anyway
discovery_period: 0.5      # s between looks at the bus for topics that came or went
# access_token_file: /etc/pbi/foxglove.token   # first line, >= 16 characters (openssl rand
                           # -hex 16); then only clients connected as ws://host:8765/?token=<it>
                           # may publish pbi/task/request (Foxglove's Publish panel); the
                           # others watch. PBI_FOXGLOVE_TOKEN in the environment overrides it.
scene:                     # the derived /pbi/scene
  robot_radius: 0.2        # m, the robot's disc (the simulated Cye's body)
  gesture_lifetime: 5      # s a pointing target or marked area stays drawn
  ghost_lifetime: 10       # s a suggestion's ghost stays drawn
