# pbi-speech's library without a bus: the config loader, the choice of audio source by name
# and the file source, the entry gate of pbi/audio and its chunk conversion.
pbi_test(speech_service_test SOURCES config_test.cpp audio_source_test.cpp entry_gate_test.cpp
  DEPS pbi::speech_service pbi_test_support LABELS unit)
target_compile_definitions(speech_service_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
