# pbi-display: the web GUI. Every key is optional; units SI.
# `pbi-display --config deploy/display.yaml [--port N] [--address A]`; it prints its URL.
log_level: info
address: 0.0.0.0           # listen on every interface, so that other hosts can open it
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
run_accepted: false        # Accept also sends the remainder as a TaskRequest (source
                           # "suggestion"); off: pbi-interpret acts on the SuggestionResponse
ghost:
  max_time: 120            # s of simulated time for a suggestion's remainder
  sample_period: 0.1       # s between the ghost poses drawn
  occupied_above: 0.65     # map cells above this probability are obstacles for the ghost
