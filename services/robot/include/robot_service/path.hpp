// The planned path of the running primitive, as pbi/robot/path carries it for displays.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <pbi_idl/pbi.h>

#include "robot/executor.hpp"

namespace pbi::robot_service {

// The executor's planned path as a RobotPath of robot `robot_id` stamped `stamp_ns`
// (system clock) when its path_revision() differs from `revision`, which then takes the
// new revision; nothing when the path has not changed since. The waypoints are copied
// (x, y; z 0); an empty path (nothing planned runs) is a RobotPath with no waypoints.
std::optional<msg::RobotPath> changed_path(const robot::Executor& executor, const std::string& robot_id,
                                           uint64_t& revision, int64_t stamp_ns);

}  // namespace pbi::robot_service
