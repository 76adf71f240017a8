// The planar 3R arm's kinematics: IK against hand-computed joint angles and against
// forward kinematics, the reasons for unreachable points, the Jacobian against finite
// differences, and the quintic trajectory's limits and smoothness.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "robot/arm_kinematics.hpp"

namespace pbi::robot {
namespace {

constexpr double kPi = std::numbers::pi;

ArmGeometry unit_arm()
{
    ArmGeometry g;
    g.links = {1.0, 1.0, 0.5};
    g.min = {-kPi, -kPi, -kPi};
    g.max = {kPi, kPi, kPi};
    return g;
}

TEST(ArmKinematics, ForwardKinematicsByHand)
{
    ArmGeometry g = unit_arm();
    // Straight out along x: 1 + 1 + 0.5.
    Pose t = forward_kinematics(g, {0, 0, 0});
    EXPECT_NEAR(t.x, 2.5, 1e-12);
    EXPECT_NEAR(t.y, 0, 1e-12);
    EXPECT_NEAR(t.theta, 0, 1e-12);
    // Up, then right, then right: (0, 1) -> (1, 1) -> (1.5, 1).
    t = forward_kinematics(g, {kPi / 2, -kPi / 2, 0});
    EXPECT_NEAR(t.x, 1.5, 1e-12);
    EXPECT_NEAR(t.y, 1.0, 1e-12);
    EXPECT_NEAR(t.theta, 0, 1e-12);
    // A shoulder at (1, 2) turned a quarter: the straight arm points along +y.
    g.base = {1, 2, kPi / 2};
    t = forward_kinematics(g, {0, 0, 0});
    EXPECT_NEAR(t.x, 1.0, 1e-12);
    EXPECT_NEAR(t.y, 4.5, 1e-12);
    EXPECT_NEAR(t.theta, kPi / 2, 1e-12);
}

TEST(ArmKinematics, InverseKinematicsByHand)
{
    // Tool at (1.5, 1) pointing along x: wrist at (1, 1), |w|^2 = 2, cos q2 = (2 - 1 - 1) / 2 = 0.
    // Elbow down: q2 = +pi/2, q1 = atan2(1, 1) - atan2(1, 1) = 0, q3 = 0 - 0 - pi/2.
    // Elbow up: q2 = -pi/2, q1 = pi/4 + pi/4 = pi/2, q3 = 0 - pi/2 + pi/2 = 0.
    const ArmGeometry g = unit_arm();
    auto down = inverse_kinematics(g, {1.5, 1.0}, 0, false);
    ASSERT_TRUE(down);
    EXPECT_NEAR((*down)[0], 0, 1e-12);
    EXPECT_NEAR((*down)[1], kPi / 2, 1e-12);
    EXPECT_NEAR((*down)[2], -kPi / 2, 1e-12);
    auto up = inverse_kinematics(g, {1.5, 1.0}, 0, true);
    ASSERT_TRUE(up);
    EXPECT_NEAR((*up)[0], kPi / 2, 1e-12);
    EXPECT_NEAR((*up)[1], -kPi / 2, 1e-12);
    EXPECT_NEAR((*up)[2], 0, 1e-12);
    // The wrist point (2.5 - 0.5 = 2 along x) exactly at the two links' reach: q = 0.
    auto straight = inverse_kinematics(g, {2.5, 0}, 0, false);
    ASSERT_TRUE(straight);
    for (double q : *straight) EXPECT_NEAR(q, 0, 1e-6);
    // Wrist beyond the two links: none.
    EXPECT_FALSE(inverse_kinematics(g, {2.6, 0}, 0, false));
}

TEST(ArmKinematics, SolvedPositionsMatchForwardKinematicsWithinLimits)
{
    ArmGeometry g;  // the defaults: links 0.8 0.6 0.25, limits +-2.8, +-2.6, +-2.6
    g.base = {0.3, -0.2, 0.4};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> r(g.min_reach() + 0.01, g.reach() - 0.01), a(-kPi, kPi);
    Joints current{0, 0.5, 0.5};
    int solved = 0;
    std::vector<Vec2> unsolved;
    for (int i = 0; i < 2000; ++i) {
        const double d = r(rng), b = a(rng);
        const Vec2 p = g.base.position() + Vec2{std::cos(b), std::sin(b)} * d;
        const IkResult ik = solve_position(g, p, current);
        if (!ik.q) {
            EXPECT_NE(ik.error.find("joint limits"), std::string::npos) << ik.error;
            unsolved.push_back(p);
            continue;
        }
        ++solved;
        EXPECT_TRUE(g.within_limits(*ik.q));
        const Pose t = forward_kinematics(g, *ik.q);
        EXPECT_NEAR(t.x, p.x, 1e-9);
        EXPECT_NEAR(t.y, p.y, 1e-9);
        current = *ik.q;
    }
    // Behind the shoulder the joint limits leave a gap; most of the annulus is reached.
    EXPECT_GT(solved, 1700);
    // Independently, by brute force over a joint grid: no unsolved point is reached by a
    // configuration well inside the limits (every joint 0.05 rad clear of them) within 3 mm.
    int checked = 0;
    for (std::size_t k = 0; k < unsolved.size(); k += 8, ++checked) {
        const Vec2 p = unsolved[k];
        bool reached = false;
        for (double q1 = g.min[0] + 0.05; q1 <= g.max[0] - 0.05 && !reached; q1 += 0.01) {
            for (double q2 = g.min[1] + 0.05; q2 <= g.max[1] - 0.05 && !reached; q2 += 0.01) {
                const Vec2 wrist = joint_positions(g, {q1, q2, 0})[1];
                const Vec2 d = p - wrist;
                if (std::abs(d.norm() - g.links[2]) > 0.003) continue;
                const double q3 = wrap_angle(std::atan2(d.y, d.x) - g.base.theta - q1 - q2);
                reached = q3 > g.min[2] + 0.05 && q3 < g.max[2] - 0.05;
            }
        }
        EXPECT_FALSE(reached) << "brute force reaches (" << p.x << ", " << p.y << ")";
    }
    EXPECT_GT(checked, 10);
}

TEST(ArmKinematics, UnreachablePointsSayWhy)
{
    ArmGeometry g = unit_arm();
    IkResult r = solve_position(g, {3.0, 0}, {0, 0, 0});
    EXPECT_FALSE(r.q);
    EXPECT_NE(r.error.find("is 3 m from the arm's shoulder"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("reaches at most 2.5 m"), std::string::npos) << r.error;

    ArmGeometry shortie = unit_arm();
    shortie.links = {1.0, 0.3, 0.2};  // the tool comes no nearer than 1 - 0.3 - 0.2 = 0.5 m
    EXPECT_NEAR(shortie.min_reach(), 0.5, 1e-12);
    r = solve_position(shortie, {0.2, 0.1}, {0, 0, 0});
    EXPECT_FALSE(r.q);
    EXPECT_NE(r.error.find("cannot come nearer than 0.5 m"), std::string::npos) << r.error;

    ArmGeometry stiff = unit_arm();
    stiff.min[0] = -0.1;  // the shoulder turns only +-0.1 rad: nothing behind it
    stiff.max[0] = 0.1;
    r = solve_position(stiff, {-1.5, 0}, {0, 0, 0});
    EXPECT_FALSE(r.q);
    EXPECT_NE(r.error.find("within the joint limits"), std::string::npos) << r.error;
    // In front it still reaches.
    EXPECT_TRUE(solve_position(stiff, {1.5, 0.2}, {0, 0, 0}).q);
}

TEST(ArmKinematics, JacobianMatchesFiniteDifferences)
{
    ArmGeometry g;
    g.base = {0.1, 0.2, -0.3};
    const Joints q{0.4, -1.1, 0.7};
    const auto j = jacobian(g, q);
    const double h = 1e-6;
    for (std::size_t c = 0; c < 3; ++c) {
        Joints qp = q, qm = q;
        qp[c] += h;
        qm[c] -= h;
        const Pose a = forward_kinematics(g, qp), b = forward_kinematics(g, qm);
        EXPECT_NEAR(j[0][c], (a.x - b.x) / (2 * h), 1e-6);
        EXPECT_NEAR(j[1][c], (a.y - b.y) / (2 * h), 1e-6);
        EXPECT_NEAR(j[2][c], wrap_angle(a.theta - b.theta) / (2 * h), 1e-6);
    }
    // Damped least squares away from a singularity: J qdot is the asked tool velocity.
    const Joints qd = jog_velocity(g, q, 0.1, -0.05, 0.2, 1e-4);
    for (std::size_t r = 0; r < 3; ++r) {
        const double v = j[r][0] * qd[0] + j[r][1] * qd[1] + j[r][2] * qd[2];
        EXPECT_NEAR(v, r == 0 ? 0.1 : r == 1 ? -0.05 : 0.2, 1e-6);
    }
    // At the straight-arm singularity it stays finite.
    const Joints qs = jog_velocity(g, {0, 0, 0}, 0.1, 0, 0);
    for (double v : qs) EXPECT_TRUE(std::isfinite(v));
}

TEST(ArmKinematics, QuinticTrajectoryRespectsTheLimitsAndIsSmooth)
{
    const double vmax = 1.2, amax = 3.0;
    for (const auto& [from, to] : std::vector<std::pair<Joints, Joints>>{
             {{0, 1.8, 1.2}, {0.5, -1.0, 0.3}},   // long: the velocity limit binds
             {{0, 0, 0}, {0.05, -0.02, 0.01}},    // short: the acceleration limit binds
         }) {
        const QuinticTrajectory tr(from, to, vmax, amax);
        const double T = tr.duration();
        ASSERT_GT(T, 0);
        double peak_v = 0, peak_a = 0;
        const double dt = 1e-4;
        Joints prev = tr.position(0);
        for (double t = dt; t <= T; t += dt) {
            const Joints q = tr.position(t), v = tr.velocity(t), a = tr.acceleration(t);
            for (std::size_t i = 0; i < 3; ++i) {
                peak_v = std::max(peak_v, std::abs(v[i]));
                peak_a = std::max(peak_a, std::abs(a[i]));
                // The velocity is the position's derivative.
                EXPECT_NEAR((q[i] - prev[i]) / dt, tr.velocity(t - dt / 2)[i], 1e-4);
            }
            prev = q;
        }
        EXPECT_LE(peak_v, vmax * (1 + 1e-9));
        EXPECT_LE(peak_a, amax * (1 + 1e-6));
        // The shortest such duration: one of the limits is reached.
        EXPECT_TRUE(std::abs(peak_v - vmax) < 1e-3 || std::abs(peak_a - amax) < 1e-2) << peak_v << " " << peak_a;
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_DOUBLE_EQ(tr.position(0)[i], from[i]);
            EXPECT_DOUBLE_EQ(tr.position(T)[i], to[i]);
            EXPECT_NEAR(tr.velocity(1e-6)[i], 0, 1e-6);
            EXPECT_NEAR(tr.velocity(T - 1e-6)[i], 0, 1e-6);
            EXPECT_NEAR(tr.acceleration(1e-9)[i], 0, 1e-6);
        }
    }
    // Hand computation: one joint 1 rad at 1 rad/s, 100 rad/s^2: T = 15/8 s.
    EXPECT_NEAR(QuinticTrajectory({0, 0, 0}, {1, 0, 0}, 1, 100).duration(), 1.875, 1e-12);
    // 1 rad at 100 rad/s, 1 rad/s^2: T = sqrt(10 / sqrt(3)) s.
    EXPECT_NEAR(QuinticTrajectory({0, 0, 0}, {1, 0, 0}, 100, 1).duration(), std::sqrt(10 / std::sqrt(3.0)), 1e-12);
}

}  // namespace
}  // namespace pbi::robot
