# common/hand: the hand (CyberGlove joints, kinematics, pointing ray, calibration, the
# checked HandSample and its GloveSample form), the gesture vocabulary of thesis Table 2,
# and simulated users performing scripts. No HMM here: the glove driver (pbi-glove, through
# common/glove) needs this library and must know nothing of gesture recognition.
# The vocabulary stays here because the simulator performs its words; the part of it that
# needed common/hmm only for a type (ModelShape, make_models, check_models, and the
# training dictionary that goes with them) builds and checks recognizer models, so it is
# common/gesture's (gesture/models.hpp).
pbi_library(hand
  SOURCES
    src/joints.cpp
    src/kinematics.cpp
    src/calibration.cpp
    src/vocabulary.cpp
    src/simulator.cpp
    src/sample.cpp
    src/script.cpp
    src/msg.cpp
  DEPS pbi::base pbi::idl Eigen3::Eigen)
