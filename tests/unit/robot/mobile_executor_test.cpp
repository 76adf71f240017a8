// The mobile executor in simulated time against the hidden world: the figures the
// robot bridge is measured by (Goto success, coverage, the map, GoHome's drift).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.hpp"

namespace pbi::robot {
namespace {

using namespace test;  // the helpers of every robot test (test_util.hpp)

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

// Measured: Goto reaches targets across a room with unknown obstacles, success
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
        auto ex = make_simulated_executor(w, sp, params_for(w), &sim);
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

World coverage_world()
{
    auto w = parse_world("room -0.6 -2.5 6.4 2.5\nbox 2.4 -0.4 2.9 0.2\n", "coverage.world");
    EXPECT_TRUE(w.ok());
    return *w;
}

// Fraction of the rectangle's free area the nozzle swept. Free: the cells where the
// robot's centre fits (clearance >= its radius), since a disc robot cannot bring its
// nozzle's centre closer to an obstacle than that.
double coverage_of(const SimulatedRobot& sim, const Box& area, double radius)
{
    int free = 0, swept = 0;
    for (double y = area.min.y + 0.025; y < area.max.y; y += 0.05) {
        for (double x = area.min.x + 0.025; x < area.max.x; x += 0.05) {
            if (sim.world().clearance({x, y}) >= radius) {
                ++free;
                swept += sim.swept({x, y}) ? 1 : 0;
            }
        }
    }
    return free ? static_cast<double>(swept) / free : 0;
}

// Measured: AreaCoverage covers >= 95% of the free area of the rectangle.
TEST(AreaCoverage, SweepsAnEmptyRectangle)
{
    const World w = coverage_world();
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, {}, params_for(w), &sim);
    sim->track_coverage(0.05);
    const Box area{{0.5, 0.8}, {3.0, 2.0}};
    const auto end = run(*ex, "c", call("AreaCoverage", {point("p0", 3.0, 2.0), point("p1", 0.5, 0.8)}), 600);
    ASSERT_EQ(end.state, msg::PRIMITIVE_SUCCEEDED) << end.message;
    const double c = coverage_of(*sim, area, 0.2);
    RecordProperty("coverage_empty", std::to_string(c));
    EXPECT_GE(c, 0.95) << end.message;
}

TEST(AreaCoverage, SweepsAroundAnUnknownObstacle)
{
    const World w = coverage_world();
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, {}, params_for(w), &sim);
    sim->track_coverage(0.05);
    const Box area{{1.2, -1.4}, {4.0, 1.2}};  // the box sits inside it
    const auto end = run(*ex, "c", call("AreaCoverage", {point("p0", 1.2, -1.4), point("p1", 4.0, 1.2)}), 900);
    ASSERT_EQ(end.state, msg::PRIMITIVE_SUCCEEDED) << end.message;
    const double c = coverage_of(*sim, area, 0.2);
    RecordProperty("coverage_obstacle", std::to_string(c));
    EXPECT_GE(c, 0.95) << end.message;
    EXPECT_GT(ex->map_revision(), 0u);

    // Measured: the map after a coverage run agrees with the hidden world on
    // >= 90% of the visited (observed) cells: free where the world is free, occupied
    // where an obstacle lies within the cell.
    const ProbabilityGrid& m = ex->map();
    int visited = 0, agree = 0, occupied = 0;
    for (int j = 0; j < m.spec().height; ++j) {
        for (int i = 0; i < m.spec().width; ++i) {
            const Cell cell{i, j};
            if (!m.known(cell)) {
                continue;
            }
            ++visited;
            const double p = m.probability(cell);
            const Vec2 c0 = m.center(cell);
            const bool world_occupied = w.clearance(c0) < m.spec().resolution;
            occupied += p > 0.5 ? 1 : 0;
            agree += (p > 0.5) == world_occupied ? 1 : 0;
        }
    }
    ASSERT_GT(visited, 1000);
    EXPECT_GT(occupied, 0);
    RecordProperty("map_agreement", std::to_string(static_cast<double>(agree) / visited));
    EXPECT_GE(static_cast<double>(agree) / visited, 0.90);
}

TEST(AreaCoverage, VacuumCollectsThePelletsInTheArea)
{
    auto w = parse_world("room -0.6 -2.5 6.4 2.5\npellet 1.0 1.0\npellet 1.5 1.3\npellet 2.0 0.9\npellet 4 -2\n", "p.world");
    ASSERT_TRUE(w.ok()) << w.error().message();
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(*w, {}, params_for(*w), &sim);
    EXPECT_EQ(run(*ex, "v", call("Vacuum", {word("state", "on")})).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_EQ(run(*ex, "c", call("AreaCoverage", {point("p0", 0.8, 0.8), point("p1", 2.2, 1.4)}), 600).state,
              msg::PRIMITIVE_SUCCEEDED);
    EXPECT_DOUBLE_EQ(sim->collected_mass(), 3 * kPelletMassKg);
    EXPECT_EQ(sim->pellets_left(), 1u);
}

// Measured: GoHome removes the drift.
TEST(GoHome, DockingRemovesTheOdometryDrift)
{
    const World w = coverage_world();
    SimParams sp;
    sp.odometry = {.scale_error_left = 0.0025, .scale_error_right = -0.0025, .noise = 0.002, .seed = 3};
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, sp, params_for(w), &sim);
    for (auto [x, y] : {std::pair{4.0, 1.5}, {5.0, -1.8}, {1.0, -2.0}}) {
        EXPECT_EQ(run(*ex, "g", call("Goto", {point("position", x, y)}), 240).state, msg::PRIMITIVE_SUCCEEDED);
    }
    auto drift = [&] {
        const Pose believed = ex->base().sense().odometry, truth = sim->true_pose();
        return distance(believed.position(), truth.position());
    };
    const double before = drift();
    RecordProperty("drift_before_gohome", std::to_string(before));
    EXPECT_GT(before, 0.1);  // the drift is real
    EXPECT_LT(before, 0.5);  // but within the station's reach
    const auto end = run(*ex, "home", call("GoHome"), 240);
    EXPECT_EQ(end.state, msg::PRIMITIVE_SUCCEEDED) << end.message;
    EXPECT_EQ(drift(), 0.0);
    EXPECT_EQ(sim->true_pose().x, 0.0);
    EXPECT_EQ(ex->base().sense().odometry.theta, 0.0);
}

TEST(GoHome, FailsWithAReasonWhenTheStationIsOutOfReach)
{
    const World w = coverage_world();
    SimParams sp;
    sp.dock_capture_radius = 0.01;
    sp.odometry = {.scale_error_left = 0.02, .scale_error_right = -0.02, .noise = 0, .seed = 1};
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, sp, params_for(w), &sim);
    run(*ex, "g", call("Goto", {point("position", 4.0, 1.5)}), 240);
    const auto end = run(*ex, "home", call("GoHome"), 240);
    EXPECT_EQ(end.state, msg::PRIMITIVE_FAILED);
    EXPECT_NE(end.message.find("charging station is not under the robot"), std::string::npos) << end.message;
}

// Move and Turn add velocity, also to a running Goto; Stop preempts everything.
TEST(Overlays, MoveAndTurnAddVelocityForTheirDuration)
{
    const World w = coverage_world();
    SimParams sp;
    sp.odometry = {.scale_error_left = 0, .scale_error_right = 0, .noise = 0, .seed = 1};
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, sp, params_for(w), &sim);
    double t = 0;
    EXPECT_EQ(run(*ex, "m", call("Move", {scalar("velocity", 0.4), scalar("duration", 2.0)}), 10, &t).state,
              msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(t, 2.0, 0.05);
    for (int i = 0; i < 100; ++i) {
        ex->step(0.02);  // coast to a stop
    }
    // Hand computation: 0.4 s ramping up at 1 m/s^2 (0.08 m), 1.6 s at 0.4 m/s (0.64 m),
    // 0.4 s ramping down (0.08 m): 0.80 m, within one 20 ms tick.
    EXPECT_NEAR(sim->true_pose().x, 0.80, 0.01);
    EXPECT_FALSE(ex->active());
    EXPECT_EQ(run(*ex, "t", call("Turn", {scalar("angular_velocity", -1.5)})).state, msg::PRIMITIVE_SUCCEEDED);
    for (int i = 0; i < 100; ++i) {
        ex->step(0.02);
    }
    // 0.25 s up at 6 rad/s^2, 0.75 s at 1.5, 0.25 s down: -1.5 rad (default duration 1 s).
    EXPECT_NEAR(sim->true_pose().theta, -1.5, 0.04);
}

TEST(Overlays, StopPreemptsGotoAndOverlaysAtOnce)
{
    const World w = coverage_world();
    auto ex = make_simulated_executor(w, {}, params_for(w));
    ex->submit("g", call("Goto", {point("position", 5.0, 2.0)}));
    ex->submit("m", call("Turn", {scalar("angular_velocity", 0.5), scalar("duration", 30)}));
    for (int i = 0; i < 100; ++i) {
        ex->step(0.02);
    }
    msg::RobotState s;
    ex->fill_state(s);
    EXPECT_EQ(s.active_primitive(), "Goto+Turn");
    EXPECT_GT(s.velocity().vx(), 0.1);
    const Updates u = ex->submit("stop", call("Stop"));
    ASSERT_EQ(u.size(), 4u);
    EXPECT_EQ(u[0].command_id, "g");
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(u[0].message, "stopped by Stop (command stop)");
    EXPECT_EQ(u[1].command_id, "m");
    EXPECT_EQ(u[1].state, msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(u[3].state, msg::PRIMITIVE_SUCCEEDED);
    ex->fill_state(s);
    EXPECT_EQ(s.active_primitive(), "");
    EXPECT_TRUE(ex->active());  // braking
    for (int i = 0; i < 30; ++i) {  // 0.6 s: from at most 0.5 m/s at 1 m/s^2
        ex->step(0.02);
    }
    ex->fill_state(s);
    EXPECT_EQ(s.velocity().vx(), 0.0);
    EXPECT_FALSE(ex->active());
}

TEST(Overlays, ASecondGotoReplacesTheFirst)
{
    const World w = coverage_world();
    auto ex = make_simulated_executor(w, {}, params_for(w));
    ex->submit("a", call("Goto", {point("position", 5.0, 2.0)}));
    ex->step(0.02);
    const Updates u = ex->submit("b", call("Goto", {point("position", 1.0, 1.0)}));
    ASSERT_EQ(u.size(), 2u);
    EXPECT_EQ(u[0].command_id, "a");
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(u[0].message, "replaced by Goto (command b)");
    EXPECT_EQ(u[1].state, msg::PRIMITIVE_ACCEPTED);
}

TEST(Bumps, MoveIntoAWallFailsAndTheMapLearnsTheWall)
{
    const World w = coverage_world();
    SimParams sp;
    sp.odometry = {.scale_error_left = 0, .scale_error_right = 0, .noise = 0, .seed = 1};
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, sp, params_for(w), &sim);
    // The left wall is 0.6 m behind home: reversing into it.
    const auto end = run(*ex, "m", call("Move", {scalar("velocity", -0.3), scalar("duration", 10)}), 20);
    EXPECT_EQ(end.state, msg::PRIMITIVE_FAILED);
    EXPECT_NE(end.message.find("bumped into an obstacle"), std::string::npos) << end.message;
    EXPECT_GE(sim->world().clearance(sim->true_pose().position()), 0.2);  // never inside the wall
    EXPECT_NEAR(sim->true_pose().x, -0.4, 0.02);
    // The contact point, radius + half a cell behind the believed pose: the wall's cell.
    EXPECT_GT(ex->map().probability(Vec2{-0.61, 0.0}), 0.65);
    EXPECT_LT(ex->map().probability(Vec2{-0.2, 0.0}), 0.5);  // where it drove
}

TEST(Refusal, ABadCommandChangesNothing)
{
    const World w = coverage_world();
    SimulatedRobot* sim = nullptr;
    auto ex = make_simulated_executor(w, {}, params_for(w), &sim);
    ex->submit("g", call("Goto", {point("position", 4.0, 1.0)}));
    for (int i = 0; i < 50; ++i) {
        ex->step(0.02);
    }
    const Updates u = ex->submit("bad", call("Move", {scalar("velocity", std::numeric_limits<double>::infinity())}));
    ASSERT_EQ(u.size(), 1u);
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_REJECTED);
    EXPECT_EQ(u[0].message, "Move: parameter 'velocity' = inf is not a finite number");
    msg::RobotState s;
    ex->fill_state(s);
    EXPECT_EQ(s.active_primitive(), "Goto");  // still running
}

}  // namespace
}  // namespace pbi::robot
