# Issue 13: thesis scenario 1 end to end, every service its own process under `pbi up`,
# the simulated person (pbi-user) speaking through pbi-speech and gesturing through
# pbi-gesture.
set(scenario1_services pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-user)
pbi_targets_exist(have_all pbi pbi_store ${scenario1_services})
if(have_all)
  pbi_test(scenario1_test SOURCES scenario1_test.cpp DEPS pbi_test_support pbi::bus pbi::store LABELS e2e TIMEOUT 420)
  target_compile_definitions(scenario1_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(scenario1_test pbi ${scenario1_services})
endif()
