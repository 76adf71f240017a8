#include "display_service/ghost.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <pbi_idl/parameters.hpp>

namespace pbi::display_service {
namespace {

msg::Pose2 pose(double x, double y, double th)
{
    msg::Pose2 p;
    p.x(x);
    p.y(y);
    p.theta(th);
    return p;
}

TEST(Ghost, RunsTheRemainderInOrderFromTheCurrentPose)
{
    const auto run = simulate_ghost(nullptr, pose(1, 1, 0),
                                    {msg::primitive_call("Goto", {msg::point_parameter("position", 2.0, 1.0)}),
                                     msg::primitive_call("Goto", {msg::point_parameter("position", 2.0, 2.0)})},
                                    {});
    ASSERT_EQ(run.steps.size(), 2u);
    EXPECT_EQ(run.steps[0].state, "SUCCEEDED");
    EXPECT_EQ(run.steps[1].state, "SUCCEEDED");
    EXPECT_TRUE(run.complete);
    EXPECT_NEAR(run.poses.front().x(), 1.0, 1e-9);
    // The first Goto ends near (2, 1), where the second starts; the run ends near (2, 2).
    const auto& mid = run.poses[run.steps[1].first_pose];
    EXPECT_LT(std::hypot(mid.x() - 2, mid.y() - 1), 0.06);
    EXPECT_LT(std::hypot(run.poses.back().x() - 2, run.poses.back().y() - 2), 0.06);
    // 1 m + 1 m at most 0.5 m/s and a turn: at least 4 s, and poses every 0.1 s.
    EXPECT_GE(run.duration, 4.0);
    EXPECT_NEAR(static_cast<double>(run.poses.size()), run.duration / 0.1, 3);
}

TEST(Ghost, AMapObstacleIsDrivenAroundAndTimeRunsOut)
{
    // A 4 m x 2 m map with a wall of occupied cells across x = 1 except near y = 1.8.
    msg::GridMap m;
    m.resolution(0.1);
    m.width(40);
    m.height(20);
    m.origin(pose(-1, 0, 0));
    std::vector<float> occ(800, 0.1f);
    for (int j = 0; j < 13; ++j) {
        occ[j * 40 + 20] = 0.95f;
    }
    m.occupancy(occ);
    const auto run = simulate_ghost(&m, pose(0, 0.5, 0),
                                    {msg::primitive_call("Goto", {msg::point_parameter("position", 2.0, 0.5)})}, {});
    ASSERT_EQ(run.steps.size(), 1u);
    EXPECT_EQ(run.steps[0].state, "SUCCEEDED") << run.steps[0].message;
    double max_y = 0;
    for (const auto& p : run.poses) {
        max_y = std::max(max_y, p.y());
    }
    EXPECT_GT(max_y, 1.2);  // it went over the end of the wall at y = 1.3

    GhostParams quick;
    quick.max_time = 2;
    const auto cut = simulate_ghost(&m, pose(0, 0.5, 0),
                                    {msg::primitive_call("Goto", {msg::point_parameter("position", 2.0, 0.5)})}, quick);
    EXPECT_FALSE(cut.complete);
    EXPECT_EQ(cut.steps[0].state, "RUNNING");
    EXPECT_LE(cut.duration, 2.0 + 1e-9);
}

TEST(Ghost, ARefusedPrimitiveEndsTheRunWithItsReason)
{
    const auto run = simulate_ghost(nullptr, pose(0, 0, 0), {msg::primitive_call("Fly")}, {});
    ASSERT_EQ(run.steps.size(), 1u);
    EXPECT_EQ(run.steps[0].state, "REJECTED");
    EXPECT_NE(run.steps[0].message.find("Fly"), std::string::npos);
}

}  // namespace
}  // namespace pbi::display_service
