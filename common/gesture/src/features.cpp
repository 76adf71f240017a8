#include "gesture/features.hpp"

#include <algorithm>

namespace pbi::gesture {

namespace {
constexpr double kNorm = 2.0 * (1 * 1 + 2 * 2);
}

Eigen::MatrixXd features(const std::vector<hand::Angles>& frames, double rate_hz)
{
    const int t_count = static_cast<int>(frames.size());
    Eigen::MatrixXd out(kFeatureDim, t_count);
    for (int t = 0; t < t_count; ++t) {
        for (int j = 0; j < hand::kNumJoints; ++j) {
            double d = 0;
            for (int k = 1; k <= kDeltaWindow; ++k) {
                const int a = std::min(t + k, t_count - 1), b = std::max(t - k, 0);
                d += k * (frames[static_cast<size_t>(a)][j] - frames[static_cast<size_t>(b)][j]);
            }
            out(j, t) = frames[static_cast<size_t>(t)][j];
            out(hand::kNumJoints + j, t) = d / kNorm * rate_hz;
        }
    }
    return out;
}

Eigen::VectorXd FeatureStream::at(int c) const
{
    const int n = static_cast<int>(window_.size());
    Eigen::VectorXd v(kFeatureDim);
    for (int j = 0; j < hand::kNumJoints; ++j) {
        double d = 0;
        for (int k = 1; k <= kDeltaWindow; ++k) {
            const int a = std::min(c + k, n - 1), b = std::max(c - k, 0);
            d += k * (window_[static_cast<size_t>(a)][j] - window_[static_cast<size_t>(b)][j]);
        }
        v(j) = window_[static_cast<size_t>(c)][j];
        v(hand::kNumJoints + j) = d / kNorm * rate_;
    }
    return v;
}

std::optional<Eigen::VectorXd> FeatureStream::push(const hand::Angles& frame)
{
    if (window_.empty()) {
        // The first frame repeats before the start, as in the batch version.
        for (int k = 0; k < kDeltaWindow; ++k) window_.push_back(frame);
    }
    window_.push_back(frame);
    ++pushed_;
    while (static_cast<int>(window_.size()) > 2 * kDeltaWindow + 1) window_.pop_front();
    if (pushed_ <= kDeltaWindow) return std::nullopt;
    ++emitted_;
    return at(kDeltaWindow);
}

std::vector<Eigen::VectorXd> FeatureStream::flush()
{
    std::vector<Eigen::VectorXd> out;
    if (window_.empty()) return out;
    while (emitted_ < pushed_) {
        window_.push_back(window_.back());
        if (static_cast<int>(window_.size()) > 2 * kDeltaWindow + 1) window_.pop_front();
        ++emitted_;
        out.push_back(at(kDeltaWindow));
    }
    reset();
    return out;
}

}  // namespace pbi::gesture
