// Plane geometry for the mobile robot: points, poses, angles. Units SI, angles in
// radians, counter-clockwise; the world frame's origin is the robot's home.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace pbi::robot {

struct Vec2 {
    double x = 0;
    double y = 0;

    Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
    Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
    Vec2 operator*(double s) const { return {x * s, y * s}; }
    bool operator==(const Vec2&) const = default;
    double dot(Vec2 o) const { return x * o.x + y * o.y; }
    double norm() const { return std::hypot(x, y); }
};

// For messages: "(1.5, -0.5)" and "2.3", three significant digits.
std::string to_text(Vec2 p);
std::string to_text(double v);

inline double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }

// An angle folded into (-pi, pi].
inline double wrap_angle(double a)
{
    a = std::remainder(a, 2 * std::numbers::pi);
    return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

struct Pose {
    double x = 0;
    double y = 0;
    double theta = 0;

    Vec2 position() const { return {x, y}; }
    // A point given in this pose's frame, in the parent frame.
    Vec2 transform(Vec2 local) const
    {
        const double c = std::cos(theta), s = std::sin(theta);
        return {x + c * local.x - s * local.y, y + s * local.x + c * local.y};
    }
    // A parent-frame point in this pose's frame.
    Vec2 inverse_transform(Vec2 p) const
    {
        const double c = std::cos(theta), s = std::sin(theta);
        const Vec2 d{p.x - x, p.y - y};
        return {c * d.x + s * d.y, -s * d.x + c * d.y};
    }
};

// An axis-aligned rectangle, min corner and max corner.
struct Box {
    Vec2 min;
    Vec2 max;

    bool contains(Vec2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
    double area() const { return (max.x - min.x) * (max.y - min.y); }
    // Distance from p to the box (0 inside).
    double distance_to(Vec2 p) const
    {
        const double dx = std::max({min.x - p.x, 0.0, p.x - max.x});
        const double dy = std::max({min.y - p.y, 0.0, p.y - max.y});
        return std::hypot(dx, dy);
    }
    // The box spanned by two opposite corners given in any order.
    static Box spanned(Vec2 a, Vec2 b) { return {{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}}; }
};

}  // namespace pbi::robot
