# common/glove: where hand samples come from, behind glove::GloveSource: a simulated user
# performing a script, a recording (JSON lines of GloveSample), a glove and tracker on a
# serial line. pbi-glove paces and publishes them. Knows nothing of gestures: no common/hmm,
# no common/gesture.
pbi_library(glove
  SOURCES
    src/source.cpp
    src/recording.cpp
    src/serial.cpp
  DEPS pbi::hand pbi::base pbi::idl)
