# pbi-bench-natops: isolated-gesture HMMs on NATOPS (UEA archive, real hand motion) against
# the published table, with a 1-NN DTW check; the data lives beside the repository.
pbi_executable(pbi-bench-natops SOURCES bench_natops.cpp DEPS pbi::hmm CLI11::CLI11)
target_compile_definitions(pbi-bench-natops PRIVATE
  PBI_NATOPS_DEFAULT_DIR="${PROJECT_SOURCE_DIR}/../shared/data/natops")
# The quick run's accuracy (target >= 0.90) and its DTW check, the published 0.883. Without
# the data it skips, and in CI (PBI_REQUIRE_ALL) it fails.
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/natops/NATOPS_TRAIN.ts)
  add_test(NAME NatopsBench.Quick COMMAND pbi-bench-natops --quick)
  set_tests_properties(NatopsBench.Quick PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "BENCH natops_accuracy 0\\.9[0-9]* ratio.*BENCH natops_dtw_accuracy 0\\.883[0-9]* ratio")
elseif(PBI_REQUIRE_ALL)
  message(FATAL_ERROR "NATOPS is not in ${PROJECT_SOURCE_DIR}/../shared/data/natops (PBI_REQUIRE_ALL: CI requires it)")
else()
  add_test(NAME NatopsBench.Quick COMMAND ${CMAKE_COMMAND} -E echo "missing capability: no NATOPS data")
  set_tests_properties(NatopsBench.Quick PROPERTIES SKIP_REGULAR_EXPRESSION "missing capability")
endif()
