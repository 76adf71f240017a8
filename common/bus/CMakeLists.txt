# pbi::bus: typed publish/subscribe with QoS by intent. The vendor is chosen by PBI_DDS;
# only src/<vendor>_backend.cpp differs between the two builds.
if(PBI_DDS STREQUAL "fastdds")
  set(backend src/fastdds_backend.cpp)
  set(vendor_libs fastrtps)
else()
  set(backend src/cyclonedds_backend.cpp)
  set(vendor_libs CycloneDDS::ddsc)
endif()
pbi_library(bus
  SOURCES src/config.cpp src/participant.cpp src/type_support.cpp ${backend}
  DEPS pbi::idl Threads::Threads
  PRIVATE_DEPS ${vendor_libs})
