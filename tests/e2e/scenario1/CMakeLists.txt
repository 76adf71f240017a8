# Thesis scenario 1 end to end, every service its own process under `pbi up`, the
# simulated person (pbi-user) speaking through pbi-speech and gesturing through
# pbi-gesture.
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(scenario1_test SOURCES scenario1_test.cpp RUNS ${pbi_scenario_services} DEPS pbi::store TIMEOUT 420)
