# pbi-display: the web GUI. Every key is optional; units SI.
# `pbi-display --config deploy/display.yaml [--port N] [--address A]`; it prints its URL.
log_level: info
address: 127.0.0.1         # loopback only; 0.0.0.0 lets other hosts open it (then set
                           # access_token_file: anyone who can reach the port may watch)
port: 8080                 # HTTP and WebSocket (/ws); 0 picks a free port
event_limit: 256           # events waiting per browser before its oldest one drops
event_history: 200         # events (speech, gestures, ...) a late-joining browser gets
max_state_rate_hz: 25      # robot states to browsers at most this often, per robot (0: all)
max_move_duration: 10      # s, the longest Move the GUI may send
priority:                  # TaskRequest priorities (thesis Table 5; Figure 11's numbers)
  high: 10                 # Stop
  medium: 5                # single primitives: Goto (click), Move (drag)
  low: 3                   # programs: Run in the library, an accepted suggestion
trail:
  spacing: 0.05            # m between trail points
  length: 2000             # points kept per robot
  period: 0.5              # s between trail updates to browsers, at most
# access_token_file: /etc/pbi/display.token   # first line, >= 16 characters (openssl rand
                           # -hex 16); then only browsers opened as /?token=<it> may command
                           # (Stop, Goto, Move, run, Accept/Decline, editor save), the others
                           # watch. PBI_DISPLAY_TOKEN in the environment overrides it.
limits:                    # browser messages outside these are refused (and counted)
  max_text: 200            # characters of a robot id, program name, suggestion id
  max_primitives: 200      # primitives in a program saved from the editor
  max_coordinate: 1000     # m, |x| |y| of a Goto click and of editor points
  max_velocity: 5          # m/s, |velocity| of a Move drag
run_accepted: false        # Accept also sends the remainder as a TaskRequest (source
                           # "suggestion"); off: pbi-interpret acts on the SuggestionResponse
ghost:
  max_time: 120            # s of simulated time for a suggestion's remainder
  sample_period: 0.1       # s between the ghost poses drawn
  occupied_above: 0.65     # map cells above this probability are obstacles for the ghost
