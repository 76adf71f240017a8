pbi_test(speech_test
  SOURCES recognizer_test.cpp stream_test.cpp audio_test.cpp
  DEPS pbi::speech
  TIMEOUT 120)
target_compile_definitions(speech_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
