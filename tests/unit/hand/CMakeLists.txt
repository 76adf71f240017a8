# Unit tests of common/hand: joints and kinematics, calibration, the vocabulary, samples and
# their check, scripts, the simulator, the GloveSample conversion. The sources are tested in
# tests/unit/glove, the recognizer in tests/unit/gesture, the services that use them in
# tests/unit/glove_service and tests/unit/gesture_service.
pbi_test(hand_test
  SOURCES kinematics_test.cpp calibration_test.cpp vocabulary_test.cpp sample_test.cpp script_test.cpp
    simulator_test.cpp msg_test.cpp
  DEPS pbi::hand)
