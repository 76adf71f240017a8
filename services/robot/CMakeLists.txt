# pbi-robot: the executor of one robot over the bus (logic in common/robot).
pbi_executable(pbi-robot SOURCES main.cpp bus_adapter.cpp DEPS pbi::robot pbi::bus pbi::app CLI11::CLI11)
# kind "ros2": a ROS 2 mobile robot over ROS 2's own DDS topics; and a stand-in ROS 2 robot.
target_sources(pbi-robot PRIVATE ros2_kind.cpp)
pbi_executable(pbi-ros2-standin SOURCES ros2_standin.cpp DEPS pbi::bus pbi::app CLI11::CLI11)
