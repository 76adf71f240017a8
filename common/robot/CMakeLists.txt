# pbi::robot: the mobile vacuum robot (thesis 3.3, Table 6): hidden world, simulated
# differential drive with odometry drift and bump sensing, the robot's own probability
# grid map, A* planning, the primitive policies, the generic Executor interface and
# the service logic (RobotNode) that pbi-robot wraps. No DDS in here.
find_package(spdlog REQUIRED)
pbi_library(robot
  SOURCES src/geometry.cpp src/world.cpp src/sim.cpp src/grid_map.cpp src/planner.cpp src/executor.cpp
          src/mobile_executor.cpp src/node.cpp
  DEPS pbi::base pbi::idl pbi::primitive pbi::app spdlog::spdlog)
# The simulated manipulator (kind "arm"): planar 3R kinematics, Eigen for the jog.
target_sources(pbi_robot PRIVATE src/arm_kinematics.cpp src/arm_executor.cpp)
target_link_libraries(pbi_robot PRIVATE Eigen3::Eigen)
# The "ros2" executor (a ROS 2 mobile robot through a VelocityPort; the DDS side is bus/ros2.hpp).
target_sources(pbi_robot PRIVATE src/ros2_executor.cpp)
