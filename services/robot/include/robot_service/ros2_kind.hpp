// The "ros2" executor kind (`kind: ros2`): a ROS 2 mobile base driven over ROS 2's own DDS
// topics, its keys under `ros2.` in pbi-robot's config (services/robot/README.md).
#pragma once

namespace pbi::robot_service {

// Registers the kind with robot::register_executor. configure() calls it before the
// executor is made; calling it again replaces the registration with the same one.
void register_ros2_kind();

}  // namespace pbi::robot_service
