// The mobile executor in simulated time against the hidden world: the Measured
// figures of the robot bridge issue.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.hpp"

namespace pbi::robot {
namespace {

using test::call;
using test::point;
using test::run;

MobileParams map_for(const World& w)
{
    MobileParams p;
    p.map.resolution = 0.05;
    p.map.origin = {w.room.min.x - 1, w.room.min.y - 1};
    p.map.width = static_cast<int>(std::ceil((w.room.max.x - w.room.min.x + 2) / 0.05));
    p.map.height = static_cast<int>(std::ceil((w.room.max.y - w.room.min.y + 2) / 0.05));
    return p;
}

// A goal in the far half of the room with room for the robot around it.
Vec2 far_goal(const World& w, uint64_t seed, double clearance)
{
    std::mt19937_64 rng(seed * 7919 + 1);
    std::uniform_real_distribution<double> ux(w.room.min.x + (w.room.max.x - w.room.min.x) * 0.6, w.room.max.x);
    std::uniform_real_distribution<double> uy(w.room.min.y, w.room.max.y);
    for (;;) {
        const Vec2 g{ux(rng), uy(rng)};
        if (w.clearance(g) > clearance) {
            return g;
        }
    }
}

// Issue 7, Measured: Goto reaches targets across a room with unknown obstacles, success
// rate over 50 seeded layouts >= 95%. Success: the primitive says SUCCEEDED and the
// true pose is within 0.2 m of the target (odometry drifts).
TEST(Goto, ReachesTargetsAcrossRoomsWithUnknownObstacles)
{
    int reached = 0, bumped_layouts = 0;
    std::string failures;
    for (uint64_t seed = 1; seed <= 50; ++seed) {
        const World w = random_world(seed, {.width = 6, .height = 5, .boxes = 5, .gap = 0.6});
        const Vec2 goal = far_goal(w, seed, 0.4);
        SimulatedRobot* sim = nullptr;
        SimParams sp;
        sp.odometry.seed = seed;
        auto ex = make_simulated_executor(w, sp, map_for(w), &sim);
        const auto end = run(*ex, "g", call("Goto", {point("position", goal.x, goal.y)}), 240);
        const double err = distance(sim->true_pose().position(), goal);
        if (end.state == msg::PRIMITIVE_SUCCEEDED && err < 0.2) {
            ++reached;
        } else {
            failures += " seed " + std::to_string(seed) + ": " + end.message + " (true error " + std::to_string(err) + ");";
        }
        bumped_layouts += ex->map_revision() > 0 ? 1 : 0;
    }
    RecordProperty("goto_success_of_50", reached);
    EXPECT_GE(reached, 48) << failures;  // >= 95% of 50
}

}  // namespace
}  // namespace pbi::robot
