# pbi-bench-natops: isolated-gesture HMMs on NATOPS (UEA archive, real hand motion) against
# the published table, with a 1-NN DTW check; the data lives beside the repository.
pbi_executable(pbi-bench-natops SOURCES bench_natops.cpp DEPS pbi::hmm CLI11::CLI11)
target_compile_definitions(pbi-bench-natops PRIVATE
  PBI_NATOPS_DEFAULT_DIR="${PROJECT_SOURCE_DIR}/../shared/data/natops")
