#include <gtest/gtest.h>

#include <cmath>

#include "robot/sim.hpp"

namespace pbi::robot {
namespace {

World open_room()
{
    World w;
    w.room = {{-10, -10}, {10, 10}};
    return w;
}

SimParams exact()
{
    SimParams p;
    p.odometry = {.scale_error_left = 0, .scale_error_right = 0, .noise = 0, .seed = 1};
    return p;
}

TEST(Sim, StraightRunFollowsTheAccelerationLimit)
{
    SimulatedRobot r(open_room(), exact());
    r.command(0.5, 0);
    for (int i = 0; i < 100; ++i) {  // 2 s at 50 Hz
        r.advance(0.02);
    }
    // By hand: 0.5 s ramp at 1 m/s^2 covers sum_{k=1..25} 0.02 * 0.02k = 0.13 m (the
    // discrete ramp), then 1.5 s at 0.5 m/s = 0.75 m: 0.88 m.
    EXPECT_NEAR(r.true_pose().x, 0.88, 1e-9);
    EXPECT_NEAR(r.true_pose().y, 0.0, 1e-12);
    EXPECT_NEAR(r.sense().v, 0.5, 1e-12);
    EXPECT_EQ(r.sense().odometry.x, r.true_pose().x);  // no drift configured
}

TEST(Sim, SpeedIsClampedToTheLimits)
{
    SimulatedRobot r(open_room(), exact());
    r.command(9, -9);
    for (int i = 0; i < 100; ++i) {
        r.advance(0.02);
    }
    EXPECT_NEAR(r.sense().v, 0.5, 1e-12);
    EXPECT_NEAR(r.sense().omega, -2.0, 1e-12);
    r.command(std::nan(""), 0);  // a non-finite command is zero
    r.brake();
    for (int i = 0; i < 50; ++i) {
        r.advance(0.02);
    }
    EXPECT_EQ(r.sense().v, 0.0);
}

// A Stop is not instant: the wheels ramp down at the deceleration limit, so from v the robot
// is at rest after v / a and has coasted v^2 / (2 a) (0.25 s and 6.25 cm from 0.5 m/s at
// 2 m/s^2); speeding up still follows the acceleration limit (0.5 s to 0.5 m/s at 1 m/s^2).
TEST(Sim, ABrakeComesToRestAtTheDecelerationLimit)
{
    SimParams p = exact();
    p.drive.max_acceleration = 1.0;
    p.drive.max_deceleration = 2.0;
    SimulatedRobot r(open_room(), p);
    const double dt = 0.001;
    r.command(0.5, 0);
    int steps = 0;
    while (r.sense().v < 0.5 - 1e-9 && steps < 10000) {
        r.advance(dt);
        ++steps;
    }
    EXPECT_NEAR(steps * dt, 0.5, 2 * dt);
    for (int i = 0; i < 500; ++i) {
        r.advance(dt);
    }
    const double x0 = r.true_pose().x;
    r.brake();
    EXPECT_NEAR(r.sense().v, 0.5, 1e-9);  // commanded zero, still moving
    steps = 0;
    while (r.sense().v > 0 && steps < 10000) {
        r.advance(dt);
        ++steps;
    }
    EXPECT_NEAR(steps * dt, 0.25, 2 * dt);
    EXPECT_NEAR(r.true_pose().x - x0, 0.0625, 0.5 * dt + 1e-9);
}

// A scale error between the wheels bends the believed path: the odometry thinks it
// turned by d * (e_r - e_l) / b while driving d metres straight.
TEST(Sim, WheelScaleErrorMakesOdometryDrift)
{
    SimParams p = exact();
    p.odometry.scale_error_left = 0.01;
    p.odometry.scale_error_right = -0.01;
    SimulatedRobot r(open_room(), p);
    r.command(0.5, 0);
    for (int i = 0; i < 500; ++i) {
        r.advance(0.02);
    }
    const double d = r.true_pose().x;
    EXPECT_NEAR(r.true_pose().theta, 0.0, 1e-12);
    EXPECT_NEAR(r.sense().odometry.theta, d * (-0.01 - 0.01) / p.drive.wheel_base, 1e-9);
    EXPECT_GT(distance(r.sense().odometry.position(), r.true_pose().position()), 0.05);
}

TEST(Sim, AWallStopsTheRobotAndTheMotorCurrentSpikes)
{
    World w;
    w.room = {{-1, -1}, {1, 1}};
    SimulatedRobot r(w, exact());
    r.command(0.4, 0);
    bool bumped = false;
    for (int i = 0; i < 300 && !bumped; ++i) {
        r.advance(0.02);
        bumped = r.sense().bumper;
        EXPECT_GE(w.clearance(r.true_pose().position()), r.params().drive.radius);
    }
    ASSERT_TRUE(bumped);
    EXPECT_GT(r.motor_current(), r.params().motor.bump_threshold);
    EXPECT_NEAR(r.true_pose().x, 0.8, 0.01);  // wall at 1, radius 0.2
    const double x = r.true_pose().x;
    r.advance(0.02);
    EXPECT_EQ(r.true_pose().x, x);            // pushes, goes nowhere
    EXPECT_TRUE(r.sense().bumper);
    r.command(-0.2, 0);                       // backing away clears it
    for (int i = 0; i < 20; ++i) {
        r.advance(0.02);
    }
    EXPECT_FALSE(r.sense().bumper);
    EXPECT_LT(r.true_pose().x, x);
}

TEST(Sim, DockingResetsOdometryOnlyAtTheStation)
{
    SimParams p = exact();
    p.odometry.scale_error_left = 0.02;
    SimulatedRobot r(open_room(), p);
    r.command(0.3, 0);
    for (int i = 0; i < 100; ++i) {
        r.advance(0.02);
    }
    EXPECT_FALSE(r.dock());  // 0.5+ m from home
    r.command(-0.3, 0);
    for (int i = 0; i < 100; ++i) {
        r.advance(0.02);
    }
    r.brake();
    ASSERT_LT(distance(r.true_pose().position(), {0, 0}), p.dock_capture_radius);
    EXPECT_NE(r.sense().odometry.theta, 0.0);
    EXPECT_TRUE(r.dock());
    EXPECT_EQ(r.sense().odometry.x, 0.0);
    EXPECT_EQ(r.sense().odometry.theta, 0.0);
    EXPECT_EQ(r.true_pose().x, 0.0);
}

TEST(Sim, TheVacuumCollectsOnlyWhenOn)
{
    World w = open_room();
    w.pellets = {{0.5, 0.0}, {1.0, 0.15}, {1.5, 0.3}};  // the last is outside the 0.4 m nozzle
    SimulatedRobot r(w, exact());
    r.command(0.3, 0);
    for (int i = 0; i < 100; ++i) {  // past the first pellet with the vacuum off
        r.advance(0.02);
    }
    EXPECT_EQ(r.pellets_left(), 3u);
    r.set_vacuum(true);
    for (int i = 0; i < 300; ++i) {
        r.advance(0.02);
    }
    EXPECT_EQ(r.pellets_left(), 2u);
    EXPECT_DOUBLE_EQ(r.collected_mass(), kPelletMassKg);
}

}  // namespace
}  // namespace pbi::robot
