# pbi-bench-arbiter: Stop TaskRequest -> robot at rest, across three processes
# (this publisher, pbi-arbiter, pbi-robot), idle and under a flood of low-priority requests.
pbi_executable(pbi-bench-arbiter SOURCES arbiter_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
add_dependencies(pbi-bench-arbiter pbi-arbiter pbi-robot)
# pbi-bench-overload (issue 15): Stop, memory and an accepted command while a misbehaving
# publisher floods the arbiter with requests and pbi-interpret with gesture events.
if(TARGET pbi-interpret)
  pbi_executable(pbi-bench-overload SOURCES overload_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
  target_compile_definitions(pbi-bench-overload PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pbi-bench-overload pbi-arbiter pbi-robot pbi-interpret)
endif()
