// The "ros2" executor kind (`kind: ros2`): a ROS 2 mobile base driven over ROS 2's own DDS
// topics, its keys under `ros2.` in pbi-robot's config (services/robot/README.md).
#pragma once

#include <string>

namespace pbi::robot_service {

// Registers the kind with robot::register_executor. configure() calls it before the
// executor is made; calling it again replaces the registration. The bridge announces
// itself to ROS 2 tools as the node /pbi/<robot_id> (bus::ros2::node_name_for).
void register_ros2_kind(const std::string& robot_id);

}  // namespace pbi::robot_service
