# Issue 13, several hosts: thesis scenario 1 with the services split across network
# namespaces (hosts.sh), DDS over UDP with multicast discovery and with a Fast DDS
# discovery server (deploy/dds/). Needs root (CAP_NET_ADMIN); skips otherwise. Only when
# every service it runs is in the build (PBI_SKIP).
set(multihost_services pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-user)
pbi_targets_exist(multihost_have_all pbi pbi_store ${multihost_services})
if(multihost_have_all)
  pbi_test(multihost_test SOURCES multihost_test.cpp DEPS pbi_test_support pbi::bus pbi::store LABELS e2e TIMEOUT 600)
  target_compile_definitions(multihost_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBI_MULTIHOST_DDS="${PBI_DDS}"
    $<$<STREQUAL:${PBI_DDS},fastdds>:PBI_MULTIHOST_DISCOVERY_SERVER>)
  # scenario1_checks.hpp: the checks it shares with tests/e2e/scenario1
  target_include_directories(multihost_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../scenario1)
  add_dependencies(multihost_test pbi ${multihost_services})
endif()
