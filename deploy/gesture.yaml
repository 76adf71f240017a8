# pbi-gesture for the main job. The models are trained on three simulated training users
# (pbi-gesture train --out deploy/models/gesture.hmm; committed, ~100 KB).
models: deploy/models/gesture.hmm
# transform: deploy/models/sim-user.xform   # a user's adaptation (pbi-gesture adapt)
beam: 300
penalty: -10
decision_margin: 5     # decide once the hypotheses within 5 log units agree (gesture/decoder.hpp)
max_delay: 120         # only with decision_margin <= 0 (common/hmm's recognizer)
pair_window: 0.5
max_gap: 0.25
idle_timeout: 1.0
max_age: 0.5
adapt_online: false    # unsupervised adaptation to the user while running (gesture/online.hpp)
adapt_chunk: 30        # s of one hand's motion per adaptation step
log_level: info
