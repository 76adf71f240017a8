# Unit tests of common/gesture: features, the vocabulary's models, the decoder, the spotter,
# training, adaptation (supervised and online), the GestureEvent conversion.
pbi_test(gesture_test
  SOURCES features_test.cpp models_test.cpp decoder_test.cpp spotter_test.cpp training_test.cpp adapt_test.cpp
    online_test.cpp msg_test.cpp
  DEPS pbi::gesture)
# The committed models (deploy/models/gesture.hmm) are what the spotter and online tests run on.
target_compile_definitions(gesture_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
