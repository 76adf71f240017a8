#include "hand/sample.hpp"

#include <cmath>
#include <sstream>

namespace pbi::hand {

const char* side_name(Side side) { return side == Side::kLeft ? "left" : "right"; }

std::string SampleValidator::check(const HandSample& s, std::int64_t now_ns)
{
    auto where = [&] {
        std::ostringstream m;
        m << side_name(s.side) << " hand seq " << s.seq << ": ";
        return m.str();
    };
    for (int j = 0; j < kNumJoints; ++j) {
        if (!std::isfinite(s.angles[j])) {
            ++counters_.non_finite;
            return where() + "joint " + std::string(joint_name(j)) + " is " + std::to_string(s.angles[j]);
        }
    }
    const Eigen::Matrix4d m = s.wrist.matrix();
    if (!m.allFinite()) {
        ++counters_.non_finite;
        return where() + "wrist pose is not finite";
    }
    for (int j = 0; j < kNumJoints; ++j) {
        const JointRange r = joint_range(j);
        if (s.angles[j] < r.min || s.angles[j] > r.max) {
            ++counters_.out_of_range;
            std::ostringstream msg;
            msg << where() << "joint " << joint_name(j) << " = " << s.angles[j] << " rad outside [" << r.min << ", "
                << r.max << "]";
            return msg.str();
        }
    }
    const Eigen::Matrix3d r = s.wrist.linear();
    if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-3)) {
        ++counters_.out_of_range;
        return where() + "wrist orientation is not a rotation (quaternion not of unit length)";
    }
    std::int64_t& last = last_stamp_[s.side == Side::kLeft ? 0 : 1];
    if (s.stamp_ns < now_ns - options_.max_age_ns || s.stamp_ns > now_ns + options_.max_future_ns ||
        s.stamp_ns <= last) {
        ++counters_.stale;
        std::ostringstream msg;
        msg << where() << "stale time stamp " << s.stamp_ns << " ns (now " << now_ns << ", previous " << last << ")";
        return msg.str();
    }
    last = s.stamp_ns;
    ++counters_.accepted;
    return {};
}

}  // namespace pbi::hand
