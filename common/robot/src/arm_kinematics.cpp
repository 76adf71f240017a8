#include "robot/arm_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <Eigen/Dense>

namespace pbi::robot {

namespace {

Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

}  // namespace

double ArmGeometry::min_reach() const
{
    const double longest = *std::max_element(links.begin(), links.end());
    return std::max(0.0, 2 * longest - reach());
}

bool ArmGeometry::within_limits(const Joints& q, double slack) const
{
    for (std::size_t i = 0; i < 3; ++i) {
        if (q[i] < min[i] - slack || q[i] > max[i] + slack) {
            return false;
        }
    }
    return true;
}

std::array<Vec2, 3> joint_positions(const ArmGeometry& g, const Joints& q)
{
    const double a1 = g.base.theta + q[0], a2 = a1 + q[1], a3 = a2 + q[2];
    const Vec2 elbow = g.base.position() + unit(a1) * g.links[0];
    const Vec2 wrist = elbow + unit(a2) * g.links[1];
    return {elbow, wrist, wrist + unit(a3) * g.links[2]};
}

Pose forward_kinematics(const ArmGeometry& g, const Joints& q)
{
    const Vec2 tool = joint_positions(g, q)[2];
    return {tool.x, tool.y, wrap_angle(g.base.theta + q[0] + q[1] + q[2])};
}

std::optional<Joints> inverse_kinematics(const ArmGeometry& g, Vec2 p, double phi, bool elbow_up)
{
    const double l1 = g.links[0], l2 = g.links[1], l3 = g.links[2];
    // The wrist point, in the shoulder's frame.
    const Vec2 w = g.base.inverse_transform(p - unit(phi) * l3);
    const double r2 = w.dot(w);
    const double c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    if (c2 > 1 + 1e-12 || c2 < -1 - 1e-12) {
        return std::nullopt;
    }
    const double q2 = (elbow_up ? -1 : 1) * std::acos(std::clamp(c2, -1.0, 1.0));
    const double q1 = std::atan2(w.y, w.x) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
    const double q3 = phi - g.base.theta - q1 - q2;
    return Joints{wrap_angle(q1), wrap_angle(q2), wrap_angle(q3)};
}

IkResult solve_position(const ArmGeometry& g, Vec2 p, const Joints& current)
{
    const double d = distance(p, g.base.position());
    if (d > g.reach() + 1e-9) {
        return {std::nullopt, to_text(p) + " is " + to_text(d) + " m from the arm's shoulder at " + to_text(g.base.position()) +
                                  "; it reaches at most " + to_text(g.reach()) + " m"};
    }
    if (d < g.min_reach() - 1e-9) {
        return {std::nullopt, to_text(p) + " is " + to_text(d) + " m from the arm's shoulder at " + to_text(g.base.position()) +
                                  "; the tool cannot come nearer than " + to_text(g.min_reach()) + " m"};
    }
    const Vec2 rel = p - g.base.position();
    const double radial = std::atan2(rel.y, rel.x);
    const double step = 0.02;
    const int steps = static_cast<int>(std::ceil(std::numbers::pi / step));
    for (int k = 0; k <= steps; ++k) {
        std::optional<Joints> best;
        double best_cost = 0;
        for (double sign : {1.0, -1.0}) {
            if (k == 0 && sign < 0) {
                continue;
            }
            const double phi = radial + sign * std::min(k * step, std::numbers::pi);
            for (bool up : {false, true}) {
                auto q = inverse_kinematics(g, p, phi, up);
                if (!q || !g.within_limits(*q)) {
                    continue;
                }
                double cost = 0;
                for (std::size_t i = 0; i < 3; ++i) {
                    cost += std::abs((*q)[i] - current[i]);
                }
                if (!best || cost < best_cost) {
                    best = q;
                    best_cost = cost;
                }
            }
        }
        if (best) {
            return {best, ""};
        }
    }
    return {std::nullopt, "no joint configuration within the joint limits puts the tool at " + to_text(p)};
}

std::array<std::array<double, 3>, 3> jacobian(const ArmGeometry& g, const Joints& q)
{
    const double a1 = g.base.theta + q[0], a2 = a1 + q[1], a3 = a2 + q[2];
    const double l1 = g.links[0], l2 = g.links[1], l3 = g.links[2];
    const double s1 = l1 * std::sin(a1), s2 = l2 * std::sin(a2), s3 = l3 * std::sin(a3);
    const double c1 = l1 * std::cos(a1), c2 = l2 * std::cos(a2), c3 = l3 * std::cos(a3);
    return {{{-(s1 + s2 + s3), -(s2 + s3), -s3}, {c1 + c2 + c3, c2 + c3, c3}, {1, 1, 1}}};
}

Joints jog_velocity(const ArmGeometry& g, const Joints& q, double vx, double vy, double omega, double lambda)
{
    const auto j = jacobian(g, q);
    Eigen::Matrix3d J;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            J(r, c) = j[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        }
    }
    const Eigen::Vector3d v(vx, vy, omega);
    const Eigen::Matrix3d A = J * J.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d qd = J.transpose() * A.ldlt().solve(v);
    return {qd(0), qd(1), qd(2)};
}

// ---------------------------------------------------------------- trajectory

QuinticTrajectory::QuinticTrajectory(const Joints& from, const Joints& to, double max_velocity, double max_acceleration)
    : from_(from), to_(to)
{
    for (std::size_t i = 0; i < 3; ++i) {
        const double d = std::abs(to[i] - from[i]);
        duration_ = std::max({duration_, 15.0 / 8.0 * d / max_velocity,
                              std::sqrt(10.0 / std::sqrt(3.0) * d / max_acceleration)});
    }
}

Joints QuinticTrajectory::position(double t) const
{
    if (duration_ <= 0 || t >= duration_) {
        return to_;
    }
    const double s = std::max(0.0, t / duration_);
    const double h = s * s * s * (10 - 15 * s + 6 * s * s);
    Joints q{};
    for (std::size_t i = 0; i < 3; ++i) {
        q[i] = from_[i] + (to_[i] - from_[i]) * h;
    }
    return q;
}

Joints QuinticTrajectory::velocity(double t) const
{
    if (duration_ <= 0 || t <= 0 || t >= duration_) {
        return {0, 0, 0};
    }
    const double s = t / duration_;
    const double dh = 30 * s * s * (1 - s) * (1 - s) / duration_;
    Joints v{};
    for (std::size_t i = 0; i < 3; ++i) {
        v[i] = (to_[i] - from_[i]) * dh;
    }
    return v;
}

Joints QuinticTrajectory::acceleration(double t) const
{
    if (duration_ <= 0 || t <= 0 || t >= duration_) {
        return {0, 0, 0};
    }
    const double s = t / duration_;
    const double ddh = 60 * s * (1 - s) * (1 - 2 * s) / (duration_ * duration_);
    Joints a{};
    for (std::size_t i = 0; i < 3; ++i) {
        a[i] = (to_[i] - from_[i]) * ddh;
    }
    return a;
}

}  // namespace pbi::robot
