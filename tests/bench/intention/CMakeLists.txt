# pbi-bench-intention: per-observation step time of the intention network against the
# number of programs, and suggestion quality on seeded random program libraries.
pbi_executable(pbi-bench-intention SOURCES intention_bench.cpp DEPS pbi::intention CLI11::CLI11)
target_compile_definitions(pbi-bench-intention PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PBI_BUILD_TESTS)
  # The quick run against the suggestion targets: hand drives of a stored program that get
  # it suggested >= 90 % (97 % in the full run, common/intention/README.md), first
  # suggestions naming another program <= 25 %. Step times are printed only.
  add_test(NAME IntentionBenchQuick COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/expect_figures.py
    intention_suggested_5>=66 intention_wrong_first_5<=34 -- $<TARGET_FILE:pbi-bench-intention> --quick)
  set_tests_properties(IntentionBenchQuick PROPERTIES TIMEOUT 120 LABELS bench)
endif()
