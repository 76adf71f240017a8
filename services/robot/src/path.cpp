#include "robot_service/path.hpp"

#include <utility>
#include <vector>

namespace pbi::robot_service {

std::optional<msg::RobotPath> changed_path(const robot::Executor& executor, const std::string& robot_id,
                                           uint64_t& revision, int64_t stamp_ns)
{
    if (executor.path_revision() == revision) {
        return std::nullopt;
    }
    revision = executor.path_revision();
    const robot::PlannedPath planned = executor.planned_path();
    msg::RobotPath p;
    p.robot_id(robot_id);
    p.stamp(stamp_ns);
    p.command_id(planned.command_id);
    std::vector<msg::Point3> points;
    for (const auto& w : planned.waypoints) {
        msg::Point3 q;
        q.x(w.x);
        q.y(w.y);
        points.push_back(q);
    }
    p.waypoints(std::move(points));
    return p;
}

}  // namespace pbi::robot_service
