# pbi-bench-faults: the long form of tests/e2e/faults (fault_rig.hpp): >= 10 SIGKILLs per
# service of scenario 1 under pbi up; arbiter stop delays and recoveries as BENCH lines.
if(TARGET pbi_store)
  pbi_executable(pbi-bench-faults SOURCES faults_bench.cpp DEPS pbi::bus pbi::store pbi_test_support CLI11::CLI11)
  target_include_directories(pbi-bench-faults PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e/faults)
  target_compile_definitions(pbi-bench-faults PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pbi-bench-faults pbi pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter)
endif()
