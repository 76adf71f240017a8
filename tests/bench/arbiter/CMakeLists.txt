# pbi-bench-arbiter: Stop TaskRequest -> robot at rest, across three processes
# (this publisher, pbi-arbiter, pbi-robot), idle and under a flood of low-priority requests.
pbi_executable(pbi-bench-arbiter SOURCES arbiter_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
add_dependencies(pbi-bench-arbiter pbi-arbiter pbi-robot)
