# Issue 13: two robots, yellow and green, addressed by name; every service its own process
# under `pbi up` (deploy/tworobots.launch); poses checked on the simulations' ground
# truth (pbi/sim/truth).
set(tworobots_services pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-user)
pbi_targets_exist(have_all pbi pbi_store ${tworobots_services})
if(have_all)
  pbi_test(tworobots_test SOURCES tworobots_test.cpp DEPS pbi_test_support pbi::bus pbi::store LABELS e2e TIMEOUT 420)
  target_compile_definitions(tworobots_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # e2e_run.hpp: running a launch file, the ground truth and the decisions
  target_include_directories(tworobots_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../scenario1)
  add_dependencies(tworobots_test pbi ${tworobots_services})
endif()
