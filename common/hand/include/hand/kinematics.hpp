// Forward kinematics of the hand and the pointing ray (thesis 4.2.5).
//
// Frames. The world frame has its origin at the robot's home, x forward, z up. The palm
// frame is the frame of the wrist tracker's receiver, strapped to the back of the hand:
// origin at the wrist, x along the middle finger's metacarpal (towards the knuckles),
// y across the palm towards the thumb, z = x × y. On a right hand z points out of the back
// of the hand, on a left hand into the palm (the thumb is on the other side).
//
// The index finger is a chain from its knuckle (MCP joint): abduction about the palm
// normal, then the MCP, PIP and DIP flexions towards the palm. The pointing ray starts at
// the fingertip and runs along the knuckle-to-fingertip direction; where it meets the floor
// (z = 0) is the pointing target.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hand/joints.hpp"

namespace pbi::hand {

enum class Side { kLeft, kRight };

// Bone lengths and knuckle positions of one hand, metres. The defaults are an adult's.
struct HandGeometry {
    Eigen::Vector3d index_mcp{0.092, 0.024, 0.0};  // index knuckle in the palm frame (right hand)
    double index_proximal = 0.046;                  // MCP to PIP
    double index_middle = 0.026;                    // PIP to DIP
    double index_distal = 0.021;                    // DIP to the fingertip
    double index_splay = 0.05;                      // rad: index direction off the palm axis at zero abduction

    // Every length multiplied by `s` (a person's size).
    HandGeometry scaled(double s) const;
};

struct Ray {
    Eigen::Vector3d origin;     // m
    Eigen::Vector3d direction;  // unit vector
};

// The index finger's pointing ray in the palm frame.
Ray index_ray_in_palm(const Angles& angles, Side side, const HandGeometry& geometry = {});

// The same ray in the world, given the palm frame's pose in the world (the wrist tracker).
Ray index_ray(const Angles& angles, Side side, const Eigen::Isometry3d& palm_in_world,
              const HandGeometry& geometry = {});

// Where the ray meets the floor z = 0, if it points down and meets it within max_range
// metres of its origin.
std::optional<Eigen::Vector3d> floor_hit(const Ray& ray, double max_range = 20.0);

// The palm orientation that makes a finger whose palm-frame ray is `palm_ray` point from
// `wrist` at `target`, with the back of the hand as close to `up` as the direction allows
// (for a right hand; a left hand's palm normal is flipped, see above). Iterates because the
// fingertip is not at the wrist. Used by the simulated users.
Eigen::Isometry3d aim_palm(const Ray& palm_ray, Side side, const Eigen::Vector3d& wrist,
                           const Eigen::Vector3d& target, double roll = 0.0);

}  // namespace pbi::hand
