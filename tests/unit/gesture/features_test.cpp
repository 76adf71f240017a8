#include <gtest/gtest.h>

#include <random>

#include "gesture/features.hpp"

namespace pbi::gesture {
namespace {

using namespace hand;  // the joint angles the features are made of

std::vector<Angles> random_frames(int n, std::mt19937_64& rng)
{
    std::normal_distribution<double> z(0.0, 1.0);
    std::vector<Angles> f(static_cast<size_t>(n));
    for (Angles& a : f)
        for (double& v : a) v = z(rng);
    return f;
}

TEST(Features, DeltaOfARampIsItsSlopeInRadiansPerSecond)
{
    std::vector<Angles> f(20);
    for (int t = 0; t < 20; ++t) f[t][kIndexMcp] = 0.01 * t;
    const Eigen::MatrixXd x = features(f, 60.0);
    ASSERT_EQ(x.rows(), kFeatureDim);
    // Interior: sum_k k * (2 k c) / 10 = c per frame, 0.6 rad/s at 60 Hz.
    for (int t = 2; t < 18; ++t) EXPECT_NEAR(x(kNumJoints + kIndexMcp, t), 0.6, 1e-12);
    // First frame, edges repeated: (1 * 0.01 + 2 * 0.02) / 10 * 60.
    EXPECT_NEAR(x(kNumJoints + kIndexMcp, 0), 0.3, 1e-12);
    EXPECT_NEAR(x(kIndexMcp, 5), 0.05, 1e-15);
}

TEST(Features, StreamingEqualsBatchForAnyLength)
{
    std::mt19937_64 rng(9);
    for (int n : {1, 2, 3, 4, 5, 6, 40}) {
        const auto frames = random_frames(n, rng);
        const Eigen::MatrixXd batch = features(frames);
        FeatureStream s;
        std::vector<Eigen::VectorXd> got;
        for (const Angles& a : frames)
            if (auto v = s.push(a)) got.push_back(*v);
        EXPECT_EQ(static_cast<int>(got.size()), std::max(0, n - kDeltaWindow));
        for (auto& v : s.flush()) got.push_back(v);
        ASSERT_EQ(static_cast<int>(got.size()), n);
        for (int t = 0; t < n; ++t) EXPECT_LT((got[t] - batch.col(t)).norm(), 1e-12) << "n " << n << " t " << t;
    }
}

}  // namespace
}  // namespace pbi::gesture
