# Unit tests of common/hand (pbi-glove's and pbi-gesture's libraries: tests/unit/glove_service,
# tests/unit/gesture_service).
set(hand_test_sources
  kinematics_test.cpp calibration_test.cpp features_test.cpp vocabulary_test.cpp sample_test.cpp
  script_test.cpp simulator_test.cpp msg_test.cpp serial_test.cpp adapt_test.cpp decoder_test.cpp
  online_test.cpp spotter_test.cpp training_test.cpp)
set(hand_test_deps pbi::hand)
pbi_test(hand_test SOURCES ${hand_test_sources} DEPS ${hand_test_deps})
# The committed models (deploy/models/gesture.hmm) are what the spotter tests run on.
target_compile_definitions(hand_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
