// What a test that drives robots through the arbiter waits for, read from the rig's logs
// of pbi/task/status and pbi/robot/state (ServiceRig::log):
//   auto d = decision(statuses, "cye", "c1");           // the arbiter's answer to request c1
//   ASSERT_TRUE(reaches(states, "cye", [](const msg::RobotState& s) { return near(s, 1, 0.5, 0.1); }, 60s));
#pragma once

#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <string>

#include <pbi_idl/pbi.h>

#include "sample_log.hpp"

namespace pbi::testing {

// The first status of `robot` whose last decision was about request `id`.
template <class Log>
std::optional<msg::ArbitrationStatus> decision(Log& statuses, const std::string& robot, const std::string& id,
                                               std::chrono::milliseconds timeout = std::chrono::seconds(30))
{
    return statuses.find(
        [&](const msg::ArbitrationStatus& s) { return s.robot_id() == robot && s.last_request_id() == id; }, timeout);
}

// Whether a state of `robot` published from now on satisfies `pred` (states come at the
// robot's rate, so the newest one decides).
template <class Log>
bool reaches(Log& states, const std::string& robot, const std::function<bool(const msg::RobotState&)>& pred,
             std::chrono::milliseconds timeout)
{
    states.skip_all();
    return states.wait([&](const msg::RobotState& s) { return s.robot_id() == robot && pred(s); }, timeout).has_value();
}

// The newest state of `robot` (a default one before the first).
template <class Log>
msg::RobotState newest(Log& states, const std::string& robot)
{
    return states.last([&](const msg::RobotState& s) { return s.robot_id() == robot; }).value_or(msg::RobotState{});
}

// Wheels still: what a Stop ends in, once the robot has braked.
inline bool at_rest(const msg::RobotState& s) { return s.velocity().vx() == 0 && s.velocity().omega() == 0; }

inline double distance(const msg::RobotState& s, double x, double y)
{
    return std::hypot(s.pose().x() - x, s.pose().y() - y);
}

}  // namespace pbi::testing
