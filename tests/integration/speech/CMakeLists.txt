# pbi-speech in its own process: a synthesized session in, SpeechEvents out over DDS.
pbi_test(speech_process_test SOURCES speech_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
target_include_directories(speech_process_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/speech)
add_dependencies(speech_process_test pbi-speech)
