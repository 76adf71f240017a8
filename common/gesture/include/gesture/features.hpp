// Recognition features (thesis 4.2.4): the 22 joint angles and their deltas, 44 values per
// frame. Deltas are HTK's regression deltas over +-2 frames,
//   d_t = sum_{k=1..2} k (x_{t+k} - x_{t-k}) / (2 (1 + 4)),
// times the frame rate, so in rad/s. At the edges the first and last frames are repeated.
// The streaming extractor therefore gives frame t when frame t+2 has arrived.
#pragma once

#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "hand/joints.hpp"

namespace pbi::gesture {

inline constexpr int kFeatureDim = 2 * hand::kNumJoints;
inline constexpr int kDeltaWindow = 2;  // frames of look-ahead

// Whole sequences: D x T.
Eigen::MatrixXd features(const std::vector<hand::Angles>& frames, double rate_hz = 60.0);

class FeatureStream {
public:
    explicit FeatureStream(double rate_hz = 60.0) : rate_(rate_hz) {}
    // Adds a frame; returns the feature vector of the frame kDeltaWindow before it (none
    // for the first kDeltaWindow frames).
    std::optional<Eigen::VectorXd> push(const hand::Angles& frame);
    // The features of the frames still held back (end of stream: the last frame repeats);
    // then the stream is empty.
    std::vector<Eigen::VectorXd> flush();
    void reset() { window_.clear(); emitted_ = 0; pushed_ = 0; }

private:
    Eigen::VectorXd at(int centre) const;  // centre: index into window_
    const double rate_;
    std::deque<hand::Angles> window_;  // the last 2*kDeltaWindow+1 frames
    long emitted_ = 0, pushed_ = 0;
};

}  // namespace pbi::gesture
