// An executor that runs nothing: its planned path and the path's revision are set by the
// test (robot_service's path and config tests).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "robot/executor.hpp"

namespace pbi::robot_service::testing {

class StubExecutor : public robot::Executor {
public:
    std::string kind() const override { return "stub"; }
    const std::vector<msg::PrimitiveSpec>& primitives() const override { return primitives_; }
    robot::Updates submit(const std::string&, const msg::PrimitiveCall&) override { return {}; }
    robot::Updates step(double) override { return {}; }
    robot::Updates halt(msg::PrimitiveState, const std::string&) override { return {}; }
    bool active() const override { return false; }
    void fill_state(msg::RobotState&) const override {}
    bool fill_map(msg::GridMap&) const override { return false; }
    uint64_t map_revision() const override { return 0; }
    robot::PlannedPath planned_path() const override { return path; }
    uint64_t path_revision() const override { return revision; }

    robot::PlannedPath path;
    uint64_t revision = 0;

private:
    std::vector<msg::PrimitiveSpec> primitives_;
};

}  // namespace pbi::robot_service::testing
