# common/hand: the hand (CyberGlove joints, kinematics, pointing ray, calibration), the
# gesture vocabulary of thesis Table 2, simulated users, features and gesture spotting.
pbi_library(hand
  SOURCES
    src/joints.cpp
    src/kinematics.cpp
    src/calibration.cpp
    src/vocabulary.cpp
    src/simulator.cpp
    src/features.cpp
    src/sample.cpp
    src/spotter.cpp
    src/training.cpp
    src/script.cpp
    src/msg.cpp
    src/source.cpp
    src/adapt.cpp
    src/serial.cpp
    src/decoder.cpp
    src/online.cpp
  DEPS pbi::hmm pbi::idl Eigen3::Eigen)
