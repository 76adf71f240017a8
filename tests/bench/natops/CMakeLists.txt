# pbi-bench-natops: isolated-gesture HMMs on NATOPS (UEA archive, real hand motion) against
# the published table, with a 1-NN DTW check; the data lives beside the repository.
pbi_executable(pbi-bench-natops SOURCES bench_natops.cpp DEPS pbi::hmm CLI11::CLI11)
target_compile_definitions(pbi-bench-natops PRIVATE
  PBI_NATOPS_DEFAULT_DIR="${PROJECT_SOURCE_DIR}/../shared/data/natops")
# Smoke test when the data is there: the quick run's DTW check gives the published 0.883.
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/natops/NATOPS_TRAIN.ts)
  add_test(NAME NatopsBench.Quick COMMAND pbi-bench-natops --quick)
  set_tests_properties(NatopsBench.Quick PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "BENCH natops_accuracy 0\\.[89][0-9]* ratio.*BENCH natops_dtw_accuracy 0\\.883[0-9]* ratio")
endif()
