# The entry gate of pbi-speech's pbi/audio input and its chunk conversion
# (services/speech/sources.cpp, compiled in here: the service has no library of its own).
pbi_test(speech_gate_test SOURCES gate_test.cpp ${PROJECT_SOURCE_DIR}/services/speech/sources.cpp
  DEPS pbi::speech pbi::idl pbi::app LABELS unit)
target_include_directories(speech_gate_test PRIVATE ${PROJECT_SOURCE_DIR}/services/speech)
