// Kinematics of a planar 3R arm working over a table (a SCARA-like arm whose three
// revolute joints turn about vertical axes): forward kinematics, the analytic inverse
// for a chosen tool angle, the 3x3 Jacobian of (x, y, phi), and a quintic joint-space
// trajectory under velocity and acceleration limits. Units SI, angles in radians,
// counter-clockwise; the world frame is the table's (z up), as the pointing gestures'.
//
//   shoulder at base (x, y) turned by base.theta;  phi = base.theta + q1 + q2 + q3
//   tool = base + l1 u(base.theta + q1) + l2 u(base.theta + q1 + q2) + l3 u(phi)
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "robot/geometry.hpp"

namespace pbi::robot {

using Joints = std::array<double, 3>;

struct ArmGeometry {
    Pose base{};                          // the shoulder in the world frame
    std::array<double, 3> links{0.8, 0.6, 0.25};  // m
    Joints min{-2.8, -2.6, -2.6};         // rad, each joint's lower limit (>= -pi)
    Joints max{2.8, 2.6, 2.6};            // rad, upper limit (<= pi)

    double reach() const { return links[0] + links[1] + links[2]; }
    // The smallest distance from the shoulder the tool can be at (ignoring limits).
    double min_reach() const;
    bool within_limits(const Joints& q, double slack = 1e-9) const;
};

// The tool pose (x, y, phi) for joints q.
Pose forward_kinematics(const ArmGeometry& g, const Joints& q);
// The elbow's and the wrist's positions (the ends of links 1 and 2), for displays and tests.
std::array<Vec2, 3> joint_positions(const ArmGeometry& g, const Joints& q);

// The joints that put the tool at `p` with tool angle `phi`, elbow_up choosing the sign
// of q2 (true: q2 <= 0); nullopt when the wrist point is out of the two links' reach.
// Joint limits are not checked; angles are wrapped into (-pi, pi].
std::optional<Joints> inverse_kinematics(const ArmGeometry& g, Vec2 p, double phi, bool elbow_up);

// An IK solution for `p` within the joint limits, the tool angle chosen freely: tool
// angles from the radial direction (shoulder to p) outwards, both elbows, the solution
// nearest to `current` (joint space) among those with the smallest deviation from
// radial wins. The error says why there is none: beyond reach, too near the shoulder,
// or the joint limits.
struct IkResult {
    std::optional<Joints> q;
    std::string error;
};
IkResult solve_position(const ArmGeometry& g, Vec2 p, const Joints& current);

// d(x, y, phi)/dq, row-major.
std::array<std::array<double, 3>, 3> jacobian(const ArmGeometry& g, const Joints& q);
// Joint velocities giving tool velocity (vx, vy, omega) by damped least squares,
// qdot = J^T (J J^T + lambda^2 I)^-1 v (Eigen).
Joints jog_velocity(const ArmGeometry& g, const Joints& q, double vx, double vy, double omega, double lambda = 0.02);

// A rest-to-rest quintic in joint space, q(s) = q0 + (q1 - q0)(10 s^3 - 15 s^4 + 6 s^5),
// s = t / T, every joint reaching its goal together. T is the shortest duration for which
// no joint exceeds max_velocity (peak 15/8 |dq|/T) or max_acceleration (peak
// 10/sqrt(3) |dq|/T^2).
class QuinticTrajectory {
public:
    QuinticTrajectory(const Joints& from, const Joints& to, double max_velocity, double max_acceleration);
    double duration() const { return duration_; }
    Joints position(double t) const;
    Joints velocity(double t) const;
    Joints acceleration(double t) const;
    const Joints& goal() const { return to_; }

private:
    Joints from_, to_;
    double duration_ = 0;
};

}  // namespace pbi::robot
