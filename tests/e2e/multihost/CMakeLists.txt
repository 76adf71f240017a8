# Issue 13, several hosts: thesis scenario 1 with the services split across network
# namespaces (hosts.sh), DDS over UDP with multicast discovery and with a Fast DDS
# discovery server (deploy/dds/). Needs root (CAP_NET_ADMIN); skips otherwise.
if(TARGET pbi_store)
  pbi_test(multihost_test SOURCES multihost_test.cpp DEPS pbi_test_support pbi::bus pbi::store LABELS e2e TIMEOUT 600)
  target_compile_definitions(multihost_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBI_MULTIHOST_DDS="${PBI_DDS}")
  add_dependencies(multihost_test pbi pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-user)
endif()
