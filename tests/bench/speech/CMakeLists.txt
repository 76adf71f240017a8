# pbi-bench-speech: the Measured table of issue 6 (corpus synthesized inside the run).
pbi_executable(pbi-bench-speech SOURCES bench_speech.cpp DEPS pbi::speech CLI11::CLI11)
target_include_directories(pbi-bench-speech PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/speech)
target_compile_definitions(pbi-bench-speech PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PBI_BUILD_TESTS)
  # Smoke: the quick run, in two worker processes (the --jobs path), ends with its last figure.
  add_test(NAME SpeechBenchQuick COMMAND pbi-bench-speech --quick --jobs 2)
  set_tests_properties(SpeechBenchQuick PROPERTIES TIMEOUT 300 LABELS bench
    PASS_REGULAR_EXPRESSION "BENCH speech_heldout_false_accept [0-9.]+ %")
endif()
