// One glove sample as the hand library sees it (pbi/glove's GloveSample without DDS), and
// the checks every sample passes before anything uses it.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "hand/joints.hpp"
#include "hand/kinematics.hpp"

namespace pbi::hand {

struct HandSample {
    Side side = Side::kRight;
    std::string user_id;
    std::int64_t stamp_ns = 0;  // when it was measured, ns since the Unix epoch
    std::uint32_t seq = 0;      // per hand, +1 per sample
    Angles angles{};            // calibrated, rad (joints.hpp)
    Eigen::Isometry3d wrist = Eigen::Isometry3d::Identity();  // palm frame in the world
};

// Drops samples that must not reach a recognizer or a robot: a NaN or infinite value, an
// angle outside joint_range(), a non-unit wrist orientation, or a stale time stamp (older
// than max_age before `now`, more than max_future after it, or not after the previous
// sample of the same hand). Counts what it dropped, per reason. Not thread-safe.
class SampleValidator {
public:
    struct Options {
        std::int64_t max_age_ns = 500'000'000;     // 0.5 s
        std::int64_t max_future_ns = 200'000'000;  // clocks of two hosts may differ a little
    };
    SampleValidator() : SampleValidator(Options{}) {}
    explicit SampleValidator(const Options& options) : options_(options) {}

    // Empty if the sample is fine, else one line saying which field and value, e.g.
    // "right hand seq 12: joint index_pip = 3.1 rad outside [-0.8, 2.4]".
    std::string check(const HandSample& sample, std::int64_t now_ns);

    struct Counters {
        long accepted = 0, non_finite = 0, out_of_range = 0, stale = 0;
        long dropped() const { return non_finite + out_of_range + stale; }
    };
    const Counters& counters() const { return counters_; }

private:
    const Options options_;
    Counters counters_;
    std::int64_t last_stamp_[2] = {INT64_MIN, INT64_MIN};
};

const char* side_name(Side side);  // "left" / "right"

}  // namespace pbi::hand
