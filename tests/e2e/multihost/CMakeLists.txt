# Several hosts: thesis scenario 1 with the services split across network namespaces
# (hosts.sh), DDS over UDP with multicast discovery and with a Fast DDS discovery server
# (deploy/dds/). Needs root (CAP_NET_ADMIN); skips otherwise. The checks are
# scenario1_checks.hpp, shared with tests/e2e/scenario1.
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(multihost_test SOURCES multihost_test.cpp RUNS ${pbi_scenario_services} DEPS pbi::store TIMEOUT 600)
if(TARGET multihost_test)
  target_compile_definitions(multihost_test PRIVATE PBI_MULTIHOST_DDS="${PBI_DDS}"
    $<$<STREQUAL:${PBI_DDS},fastdds>:PBI_MULTIHOST_DISCOVERY_SERVER>)
endif()
