# pbi::bus: typed publish/subscribe with QoS by intent. Only src/<vendor>_backend.cpp
# differs between vendors; pbi::bus is the one PBI_DDS chose. The other vendor's library
# (pbi_bus_fastdds / pbi_bus_cyclonedds) is built when installed, for interop tests.
set(bus_common src/config.cpp src/participant.cpp src/type_support.cpp src/ros2.cpp src/match_board.cpp
  src/matches.cpp)
if(TARGET fastrtps)
  pbi_library(bus_fastdds SOURCES ${bus_common} src/fastdds_backend.cpp
    DEPS pbi::base pbi::idl pbi::ros2_idl Threads::Threads PRIVATE_DEPS pbi::bus_idl fastrtps)
endif()
if(TARGET CycloneDDS::ddsc)
  pbi_library(bus_cyclonedds SOURCES ${bus_common} src/cyclonedds_backend.cpp
    DEPS pbi::base pbi::idl pbi::ros2_idl Threads::Threads PRIVATE_DEPS pbi::bus_idl CycloneDDS::ddsc)
endif()
add_library(pbi::bus ALIAS pbi_bus_${PBI_DDS})
