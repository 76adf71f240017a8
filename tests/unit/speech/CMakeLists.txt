pbi_test(speech_test
  SOURCES recognizer_test.cpp stream_test.cpp audio_test.cpp
  DEPS pbi::speech
  TIMEOUT 120)
target_compile_definitions(speech_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The keyphrase test asks PocketSphinx itself, at its own threshold, what the Recognizer's score says.
pkg_check_modules(POCKETSPHINX_FOR_TEST REQUIRED pocketsphinx sphinxbase)
target_include_directories(speech_test SYSTEM PRIVATE ${POCKETSPHINX_FOR_TEST_INCLUDE_DIRS})
target_link_libraries(speech_test PRIVATE ${POCKETSPHINX_FOR_TEST_LIBRARIES})
