# Two robots, yellow and green, addressed by name; every service its own process under
# `pbi up` (deploy/tworobots.launch); poses checked on the simulations' ground truth
# (pbi/sim/truth).
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(tworobots_test SOURCES tworobots_test.cpp RUNS ${pbi_scenario_services} DEPS pbi::store TIMEOUT 420)
