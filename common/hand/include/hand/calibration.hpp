// Calibration of the glove and of the wrist tracker's transmitter (thesis 4.2.5).
//
// Glove: each sensor reads raw = gain * angle + offset. The user lays the hand flat on the
// table, where every angle is zero by definition (joints.hpp), so the mean raw reading of
// that pose is the offset; removing it is what the thesis's calibration does. Gains stay
// nominal (1) unless a calibration file says otherwise; a user's gain error is left to
// model adaptation.
//
// Tracker: the transmitter sits at a measured offset from the world origin (the robot's
// home), possibly turned about z; receiver poses come in the transmitter's frame and are
// moved into the world by that offset. An error in the measured offset shifts every hand
// position, and so every pointing target, by the same amount.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hand/joints.hpp"

namespace pbi::hand {

struct GloveCalibration {
    Angles offset{};  // raw units at the flat hand
    Angles gain = ones();

    // angle = (raw - offset) / gain
    Angles apply(const Angles& raw) const;
    static Angles ones();
};

// Offsets from raw readings of the flat hand (at least one). Returns an error message
// (empty on success) naming the sensor when the readings are not steady (a hand that moved
// during calibration: standard deviation above max_std rad).
std::string calibrate_flat(const std::vector<Angles>& flat_readings, GloveCalibration& out, double max_std = 0.05);

struct TransmitterMount {
    Eigen::Vector3d position{0, 0, 0};  // m, the transmitter in the world frame
    double yaw = 0.0;                   // rad, its x axis from the world's, about z

    Eigen::Isometry3d transmitter_in_world() const;
    // A receiver pose in the transmitter frame, in the world frame.
    Eigen::Isometry3d to_world(const Eigen::Isometry3d& in_transmitter) const;
    Eigen::Isometry3d to_transmitter(const Eigen::Isometry3d& in_world) const;
};

}  // namespace pbi::hand
