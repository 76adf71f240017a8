# Unit tests of common/hand and of the pbi-glove / pbi-gesture service cores.
pbi_test(hand_test
  SOURCES
    kinematics_test.cpp
    calibration_test.cpp
    features_test.cpp
    vocabulary_test.cpp
    sample_test.cpp
    script_test.cpp
    simulator_test.cpp
    msg_test.cpp
    serial_test.cpp
    adapt_test.cpp
    decoder_test.cpp
    online_test.cpp
    spotter_test.cpp
    services_test.cpp
  DEPS pbi::hand pbi_glove_service pbi_gesture_service)
# The committed models (deploy/models/gesture.hmm) are what the spotter tests run on.
target_compile_definitions(hand_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
