# pbi-bench-arbiter: Stop TaskRequest -> robot's wheels commanded zero, across three processes
# (this publisher, pbi-arbiter, pbi-robot), idle and under a flood of low-priority requests.
pbi_executable(pbi-bench-arbiter SOURCES arbiter_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
add_dependencies(pbi-bench-arbiter pbi-arbiter pbi-robot)
# pbi-bench-overload: Stop, memory and an accepted command while a misbehaving
# publisher floods the arbiter with requests and pbi-interpret with gesture events.
if(TARGET pbi-interpret)
  pbi_executable(pbi-bench-overload SOURCES overload_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
  target_compile_definitions(pbi-bench-overload PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pbi-bench-overload pbi-arbiter pbi-robot pbi-interpret)
endif()
if(TARGET pbi-bench-overload AND PBI_BUILD_TESTS)
  # Smoke (~35 s): the quick run; the accepted Goto completes and every request is accounted for.
  add_test(NAME OverloadBenchQuick COMMAND pbi-bench-overload --quick)
  set_tests_properties(OverloadBenchQuick PROPERTIES TIMEOUT 180 LABELS "bench;slow"
    PASS_REGULAR_EXPRESSION "BENCH overload_accepted_goto_completed 1 bool.*BENCH overload_requests_unaccounted 0 count")
endif()
