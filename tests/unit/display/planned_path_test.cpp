// The robot executor's planned path, which pbi-robot publishes on pbi/robot/path for the
// display (robot::Executor::planned_path / path_revision).
#include <gtest/gtest.h>
#include <pbi_idl/parameters.hpp>

#include "robot/mobile_executor.hpp"

namespace pbi::robot {
namespace {

std::unique_ptr<MobileExecutor> executor()
{
    World w;
    w.room = {{-1, -2}, {4, 2}};
    MobileParams p;
    p.map.origin = {-1.5, -2.5};
    p.map.width = 120;
    p.map.height = 100;
    return make_simulated_executor(w, SimParams{}, p);
}

TEST(PlannedPath, AGotoPlansToItsTargetAndTheRevisionMarksEachChange)
{
    auto ex = executor();
    EXPECT_TRUE(ex->planned_path().waypoints.empty());
    const uint64_t r0 = ex->path_revision();
    ex->submit("c1", msg::primitive_call("Goto", {msg::point_parameter("position", 2.0, 1.0)}));
    ex->step(0.02);
    const PlannedPath p = ex->planned_path();
    EXPECT_EQ(p.command_id, "c1");
    ASSERT_FALSE(p.waypoints.empty());
    EXPECT_NEAR(p.waypoints.back().x, 2.0, 1e-6);  // A* ends at the goal itself
    EXPECT_NEAR(p.waypoints.back().y, 1.0, 1e-6);
    const uint64_t r1 = ex->path_revision();
    EXPECT_NE(r1, r0);
    ex->step(0.02);
    EXPECT_EQ(ex->path_revision(), r1);  // unchanged while it follows the same plan
    for (int i = 0; i < 50 * 30 && ex->active(); ++i) {
        ex->step(0.02);
    }
    EXPECT_TRUE(ex->planned_path().waypoints.empty());  // done: nothing planned runs
    EXPECT_NE(ex->path_revision(), r1);
}

TEST(PlannedPath, AreaCoverageShowsItsStripeWaypointsAndStopClearsIt)
{
    auto ex = executor();
    ex->submit("c2", msg::primitive_call("AreaCoverage", {msg::point_parameter("p0", 0.5, -1.0), msg::point_parameter("p1", 2.5, 0.0)}));
    ex->step(0.02);
    const PlannedPath p = ex->planned_path();
    EXPECT_EQ(p.command_id, "c2");
    // 1 m across with a 0.4 m nozzle and 10 % overlap: ceil((1 - 0.4) / 0.36) + 1 = 3 stripes,
    // each of ceil(2 / 0.25) + 1 = 9 waypoints.
    EXPECT_EQ(p.waypoints.size(), 27u);
    for (const auto& w : p.waypoints) {
        EXPECT_GE(w.x, 0.5 - 1e-9);
        EXPECT_LE(w.x, 2.5 + 1e-9);
    }
    const uint64_t r = ex->path_revision();
    ex->submit("c3", msg::primitive_call("Stop"));
    EXPECT_TRUE(ex->planned_path().waypoints.empty());
    EXPECT_NE(ex->path_revision(), r);
}

}  // namespace
}  // namespace pbi::robot
