#include "hand/calibration.hpp"

#include <cmath>
#include <sstream>

namespace pbi::hand {

Angles GloveCalibration::ones()
{
    Angles a;
    a.fill(1.0);
    return a;
}

Angles GloveCalibration::apply(const Angles& raw) const
{
    Angles out;
    for (int j = 0; j < kNumJoints; ++j) {
        out[j] = (raw[j] - offset[j]) / gain[j];
    }
    return out;
}

std::string calibrate_flat(const std::vector<Angles>& flat, GloveCalibration& out, double max_std)
{
    if (flat.empty()) {
        return "calibration: no readings of the flat hand";
    }
    const double n = static_cast<double>(flat.size());
    for (int j = 0; j < kNumJoints; ++j) {
        double sum = 0, sq = 0;
        for (const Angles& a : flat) {
            sum += a[j];
        }
        const double mean = sum / n;
        for (const Angles& a : flat) {
            sq += (a[j] - mean) * (a[j] - mean);
        }
        const double sd = std::sqrt(sq / n);
        if (!std::isfinite(mean) || sd > max_std) {
            std::ostringstream m;
            m << "calibration: sensor " << joint_name(j) << " moved while the hand lay flat (std " << sd
              << " rad > " << max_std << "): keep the hand still on the table and calibrate again";
            return m.str();
        }
        out.offset[j] = mean;
    }
    return {};
}

Eigen::Isometry3d TransmitterMount::transmitter_in_world() const
{
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = position;
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
}

Eigen::Isometry3d TransmitterMount::to_world(const Eigen::Isometry3d& in_transmitter) const
{
    return transmitter_in_world() * in_transmitter;
}

Eigen::Isometry3d TransmitterMount::to_transmitter(const Eigen::Isometry3d& in_world) const
{
    return transmitter_in_world().inverse() * in_world;
}

}  // namespace pbi::hand
