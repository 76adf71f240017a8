# Thesis scenario 2 (Figure 26) end to end, every service its own process under `pbi up`,
# the simulated person marking an area with both hands; pellets checked on the
# simulation's ground truth (pbi/sim/truth).
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(scenario2_test SOURCES scenario2_test.cpp RUNS ${pbi_scenario_services} DEPS pbi::store pbi::robot TIMEOUT 420)
