# common/gesture: gesture recognition on hand samples (thesis 4.2): features, the models of
# the vocabulary, the spotting decoder and spotter with parameter extraction, training on
# simulated users, adaptation (supervised and online), and the GestureEvent conversion.
pbi_library(gesture
  SOURCES
    src/features.cpp
    src/models.cpp
    src/decoder.cpp
    src/spotter.cpp
    src/training.cpp
    src/adapt.cpp
    src/online.cpp
    src/msg.cpp
  DEPS pbi::hand pbi::hmm pbi::base pbi::idl Eigen3::Eigen)
