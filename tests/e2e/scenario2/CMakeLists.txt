# Issue 13: thesis scenario 2 (Figure 26) end to end, every service its own process under
# `pbi up`, the simulated person marking an area with both hands; pellets checked on the
# simulation's ground truth (pbi/sim/truth).
set(scenario2_services pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-user)
pbi_targets_exist(have_all pbi pbi_store ${scenario2_services})
if(have_all)
  pbi_test(scenario2_test SOURCES scenario2_test.cpp DEPS pbi_test_support pbi::bus pbi::store pbi::robot LABELS e2e TIMEOUT 420)
  target_compile_definitions(scenario2_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # e2e_run.hpp: running a launch file, the ground truth and the decisions
  target_include_directories(scenario2_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../scenario1)
  add_dependencies(scenario2_test pbi ${scenario2_services})
endif()
