# Cross-vendor interop: needs both DDS vendors installed (deploy/debian-packages.txt has both).
if(TARGET pbi_bus_fastdds AND TARGET pbi_bus_cyclonedds)
  foreach(v fastdds cyclonedds)
    pbi_executable(pbi-test-interop-peer-${v} SOURCES interop_peer.cpp DEPS pbi_bus_${v} pbi::app)
  endforeach()
  pbi_test(interop_test SOURCES interop_test.cpp DEPS pbi_test_support pbi::bus LABELS integration interop TIMEOUT 240)
  add_dependencies(interop_test pbi-test-interop-peer-fastdds pbi-test-interop-peer-cyclonedds)
endif()
