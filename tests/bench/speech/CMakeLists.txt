# pbi-bench-speech: speech recognition figures (corpus synthesized inside the run).
pbi_executable(pbi-bench-speech SOURCES bench_speech.cpp DEPS pbi::speech CLI11::CLI11)
target_include_directories(pbi-bench-speech PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/speech)
target_compile_definitions(pbi-bench-speech PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PBI_BUILD_TESTS)
  # The quick run, in two worker processes (the --jobs path), against the targets on flite
  # clean: sentences >= 97 %, non-commands accepted <= 10 % (in-sample for the configured
  # model: slt was in its fit), and the real recording's prefix decoded and accepted.
  add_test(NAME SpeechBenchQuick COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/expect_figures.py
    speech_flite_clean_sentence_accuracy>=97 speech_flite_clean_false_accept<=10 speech_goforward_prefix_correct==1
    -- $<TARGET_FILE:pbi-bench-speech> --quick --jobs 2)
  set_tests_properties(SpeechBenchQuick PROPERTIES TIMEOUT 300 LABELS bench)
endif()
