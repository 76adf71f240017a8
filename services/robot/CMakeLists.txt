# pbi-robot: the executor of one robot over the bus (logic in common/robot).
# pbi::robot_service holds the config, the entry gate, the planned path, the control
# clock, the bus adapter, the service loop and the "ros2" executor kind (a ROS 2 mobile
# robot over ROS 2's own DDS topics); main.cpp parses the flags and runs it.
find_package(spdlog REQUIRED)
pbi_service(robot
  SOURCES src/config.cpp src/path.cpp src/control_clock.cpp src/bus_adapter.cpp src/service.cpp src/ros2_kind.cpp
  DEPS pbi::robot pbi::bus pbi::app pbi::idl
  PRIVATE_DEPS spdlog::spdlog)
pbi_executable(pbi-robot SOURCES main.cpp DEPS pbi::robot_service CLI11::CLI11)
# A stand-in ROS 2 robot, for trying the "ros2" kind without ROS; and, when both vendors
# are built, one on each, for the cross-vendor bridge test (tests/integration/ros2).
pbi_executable(pbi-ros2-standin SOURCES ros2_standin.cpp DEPS pbi::bus pbi::app CLI11::CLI11)
if(PBI_BUILD_TESTS AND TARGET pbi_bus_fastdds AND TARGET pbi_bus_cyclonedds)
  foreach(v fastdds cyclonedds)
    pbi_executable(pbi-ros2-standin-${v} SOURCES ros2_standin.cpp DEPS pbi_bus_${v} pbi::app CLI11::CLI11)
  endforeach()
endif()
