#include "hand/kinematics.hpp"

#include <cmath>

namespace pbi::hand {

HandGeometry HandGeometry::scaled(double s) const
{
    HandGeometry g = *this;
    g.index_mcp *= s;
    g.index_proximal *= s;
    g.index_middle *= s;
    g.index_distal *= s;
    return g;
}

Ray index_ray_in_palm(const Angles& a, Side side, const HandGeometry& g)
{
    const double lateral = side == Side::kRight ? 1.0 : -1.0;  // y sign of the thumb side
    // The dorsal normal: +z on a right hand, -z on a left (see the header).
    const Eigen::Vector3d dorsal(0, 0, lateral);
    const double abd = g.index_splay + a[kMiddleIndexAbduction];
    const Eigen::Vector3d along(std::cos(abd), std::sin(abd), 0.0);  // y is towards the thumb
    const Eigen::Vector3d mcp = g.index_mcp;  // y > 0: on the thumb side, on either hand
    auto dir = [&](double phi) -> Eigen::Vector3d { return std::cos(phi) * along - std::sin(phi) * dorsal; };
    const double p1 = a[kIndexMcp];
    const double p2 = p1 + a[kIndexPip];
    const double p3 = p2 + a[kIndexDip];
    const Eigen::Vector3d tip = mcp + g.index_proximal * dir(p1) + g.index_middle * dir(p2) + g.index_distal * dir(p3);
    return Ray{tip, (tip - mcp).normalized()};
}

Ray index_ray(const Angles& angles, Side side, const Eigen::Isometry3d& palm_in_world, const HandGeometry& geometry)
{
    const Ray r = index_ray_in_palm(angles, side, geometry);
    return Ray{palm_in_world * r.origin, (palm_in_world.linear() * r.direction).normalized()};
}

std::optional<Eigen::Vector3d> floor_hit(const Ray& ray, double max_range)
{
    if (!(ray.direction.z() < -1e-6) || !ray.origin.allFinite()) {
        return std::nullopt;
    }
    const double s = -ray.origin.z() / ray.direction.z();
    if (s < 0 || s > max_range) {
        return std::nullopt;
    }
    Eigen::Vector3d p = ray.origin + s * ray.direction;
    p.z() = 0.0;
    return p;
}

Eigen::Isometry3d aim_palm(const Ray& palm_ray, Side side, const Eigen::Vector3d& wrist, const Eigen::Vector3d& target,
                           double roll)
{
    const Eigen::Vector3d dorsal_palm(0, 0, side == Side::kRight ? 1.0 : -1.0);
    const Eigen::Vector3d up(0, 0, 1);
    // Palm-frame basis: a along the ray, b the dorsal normal made orthogonal to it.
    const Eigen::Vector3d a = palm_ray.direction.normalized();
    Eigen::Vector3d b = dorsal_palm - dorsal_palm.dot(a) * a;
    if (b.norm() < 1e-9) {
        b = Eigen::Vector3d(0, 1, 0) - a.y() * a;
    }
    b.normalize();
    Eigen::Matrix3d palm_basis;
    palm_basis << a, b, a.cross(b);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = wrist;
    Eigen::Vector3d last_origin = Eigen::Vector3d::Constant(1e300);
    for (int it = 0; it < 100; ++it) {
        const Eigen::Vector3d origin = pose * palm_ray.origin;
        // The fingertip moves less each time (it is centimetres from the wrist, the target
        // metres): stop when it no longer does.
        if ((origin - last_origin).norm() < 1e-12) break;
        last_origin = origin;
        const Eigen::Vector3d f = (target - origin).normalized();
        Eigen::Vector3d B = up - up.dot(f) * f;
        if (B.norm() < 1e-9) {
            B = Eigen::Vector3d(1, 0, 0) - f.x() * f;
        }
        B.normalize();
        // Roll about the pointing direction.
        B = Eigen::AngleAxisd(roll, f) * B;
        Eigen::Matrix3d world_basis;
        world_basis << f, B, f.cross(B);
        pose.linear() = world_basis * palm_basis.transpose();
    }
    return pose;
}

}  // namespace pbi::hand
