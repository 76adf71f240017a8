# pbi-bench-intention: per-observation step time of the intention network against the
# number of programs, and suggestion quality on seeded random program libraries.
pbi_executable(pbi-bench-intention SOURCES intention_bench.cpp DEPS pbi::intention CLI11::CLI11)
target_compile_definitions(pbi-bench-intention PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PBI_BUILD_TESTS)
  # Smoke: the quick run ends with its last figure.
  add_test(NAME IntentionBenchQuick COMMAND pbi-bench-intention --quick)
  set_tests_properties(IntentionBenchQuick PROPERTIES TIMEOUT 120 LABELS bench
    PASS_REGULAR_EXPRESSION "BENCH intention_false_per_min [0-9.]+ /min")
endif()
