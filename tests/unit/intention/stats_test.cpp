// Equations 2-9 and 11-14 against hand computations and independent formulas.
#include "intention/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace pbi::intention {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Eigen::Vector2d> random_points(std::size_t n, uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<Eigen::Vector2d> v;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = g(rng), b = g(rng);
        v.emplace_back(3 + 2 * a, -1 + 0.5 * a + 0.3 * b);
    }
    return v;
}

// The textbook one-pass formula, (sum x x^T - n m m^T) / (n - 1), written here without
// the library.
void one_pass(const std::vector<Eigen::Vector2d>& v, double m[2], double c[3])
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : v) {
        sx += p.x();
        sy += p.y();
        sxx += p.x() * p.x();
        sxy += p.x() * p.y();
        syy += p.y() * p.y();
    }
    const double n = static_cast<double>(v.size());
    m[0] = sx / n;
    m[1] = sy / n;
    c[0] = (sxx - n * m[0] * m[0]) / (n - 1);
    c[1] = (sxy - n * m[0] * m[1]) / (n - 1);
    c[2] = (syy - n * m[1] * m[1]) / (n - 1);
}

TEST(IntentionPositionStats, HandComputedThreePoints)
{
    const std::vector<Eigen::Vector2d> v = {{0, 0}, {2, 0}, {1, 3}};
    const auto s = PositionStats::of(v);
    EXPECT_EQ(s.n, 3);
    EXPECT_DOUBLE_EQ(s.mean.x(), 1);
    EXPECT_DOUBLE_EQ(s.mean.y(), 1);
    // deviations (-1,-1), (1,-1), (0,2): sums xx 2, xy 0, yy 6, over n - 1 = 2
    EXPECT_DOUBLE_EQ(s.cov(0, 0), 1);
    EXPECT_DOUBLE_EQ(s.cov(0, 1), 0);
    EXPECT_DOUBLE_EQ(s.cov(1, 1), 3);
}

TEST(IntentionPositionStats, MergingTwoHalvesEqualsTheWhole)
{
    const auto v = random_points(101, 3);
    for (std::size_t split : {1u, 2u, 40u, 50u, 100u}) {
        const std::vector<Eigen::Vector2d> a(v.begin(), v.begin() + split), b(v.begin() + split, v.end());
        const auto z = merge(PositionStats::of(a), PositionStats::of(b));
        double m[2], c[3];
        one_pass(v, m, c);
        EXPECT_EQ(z.n, 101);
        EXPECT_NEAR(z.mean.x(), m[0], 1e-12);
        EXPECT_NEAR(z.mean.y(), m[1], 1e-12);
        EXPECT_NEAR(z.cov(0, 0), c[0], 1e-10) << split;
        EXPECT_NEAR(z.cov(0, 1), c[1], 1e-10);
        EXPECT_NEAR(z.cov(1, 0), c[1], 1e-10);
        EXPECT_NEAR(z.cov(1, 1), c[2], 1e-10);
    }
}

TEST(IntentionPositionStats, ManyMergesDoNotDrift)
{
    // Merging 1-sample sets one by one (the worst case for a convention mismatch).
    const auto v = random_points(500, 9);
    PositionStats acc;
    for (const auto& p : v) {
        acc = merge(acc, PositionStats::of(std::vector<Eigen::Vector2d>{p}));
    }
    double m[2], c[3];
    one_pass(v, m, c);
    EXPECT_NEAR(acc.cov(0, 0), c[0], 1e-9);
    EXPECT_NEAR(acc.cov(0, 1), c[1], 1e-9);
    EXPECT_NEAR(acc.cov(1, 1), c[2], 1e-9);
}

TEST(IntentionArcStats, DecayingMergeWeighsOldLikeNew)
{
    ArcStats old, add;
    old.position = PositionStats::of(random_points(200, 1));
    std::vector<Eigen::Vector2d> b = random_points(20, 2);
    for (auto& p : b) {
        p += Eigen::Vector2d(10, 0);
    }
    add.position = PositionStats::of(b);
    old.heading = HeadingStats::of(std::vector<double>(200, 0.0));
    add.heading = HeadingStats::of(std::vector<double>(20, kPi / 2));
    const auto z = merge_decaying(old, add);
    // n_old := n_new = 20: the mean is the midpoint of the two means.
    EXPECT_NEAR(z.position.mean.x(), 0.5 * (old.position.mean.x() + add.position.mean.x()), 1e-12);
    EXPECT_EQ(z.position.n, 40);
    EXPECT_NEAR(z.heading.mean(), kPi / 4, 1e-12);
    // Equation 13 with n_old = n_add = 20, by hand.
    const Eigen::Vector2d mn = z.position.mean;
    const Eigen::Vector2d da = add.position.mean - mn, dold = old.position.mean - mn;
    const Eigen::Matrix2d expect = (19 * add.position.cov + 20 * da * da.transpose() + 19 * old.position.cov +
                                    20 * dold * dold.transpose()) / 39;
    EXPECT_NEAR((z.position.cov - expect).norm(), 0, 1e-10);
    // An empty old set: the new statistics as they are.
    const auto first = merge_decaying(ArcStats{}, add);
    EXPECT_EQ(first.position.n, 20);
    EXPECT_NEAR(first.position.mean.x(), add.position.mean.x(), 1e-12);
}

TEST(IntentionHeadingStats, CircularMeanAndVarianceByHand)
{
    // Equation 6 with its squares: {0, pi/2}: R = sqrt(0.5^2 + 0.5^2) = 0.7071, S = 0.2929,
    // sigma^2 = -2 ln R = ln 2.
    const auto s = HeadingStats::of(std::vector<double>{0, kPi / 2});
    EXPECT_NEAR(s.mean(), kPi / 4, 1e-12);
    EXPECT_NEAR(s.circular_variance(), 1 - std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(s.sigma2(), std::log(2.0), 1e-12);
    // Across the seam: 3.1 and -3.1 average to pi, not 0.
    const auto w = HeadingStats::of(std::vector<double>{3.1, -3.1});
    EXPECT_NEAR(std::abs(w.mean()), kPi, 1e-12);
    // Merging is exact.
    const std::vector<double> all = {0.1, 0.5, -0.3, 2.0, 3.0, -2.9};
    const auto z = merge(HeadingStats::of(std::vector<double>(all.begin(), all.begin() + 2)),
                         HeadingStats::of(std::vector<double>(all.begin() + 2, all.end())));
    const auto whole = HeadingStats::of(all);
    EXPECT_NEAR(z.mean(), whole.mean(), 1e-12);
    EXPECT_NEAR(z.sigma2(), whole.sigma2(), 1e-12);
}

double integrate(const auto& f)
{
    const int n = 20000;
    double s = 0;
    for (int i = 0; i < n; ++i) {
        s += f(-kPi + (i + 0.5) * 2 * kPi / n);
    }
    return s * 2 * kPi / n;
}

// Equation 8 summed over k = -60..60, written here independently.
double wrapped_normal_exact(double theta, double mu, double s2)
{
    double s = 0;
    for (int k = -60; k <= 60; ++k) {
        const double e = theta - mu + 2 * kPi * k;
        s += std::exp(-e * e / (2 * s2));
    }
    return s / std::sqrt(2 * kPi * s2);
}

TEST(IntentionWrappedNormal, BothBranchesIntegrateToOneOverATurn)
{
    for (double s2 : {0.01, 0.2, 1.0, kPi - 1e-9, kPi + 1e-9, 4.0, 10.0, 100.0}) {
        const WrappedNormal wn(0.7, s2);
        EXPECT_NEAR(integrate([&](double t) { return wn.density(t); }), 1.0, 1e-9) << s2;
        // Each branch on its own side of the seam (and a little beyond): the k = -3..3
        // sum is not meant for wide densities, three Fourier terms integrate to 1 always.
        if (s2 <= 4.0) {
            EXPECT_NEAR(integrate([&](double t) { return wn.wrapped_sum(t); }), 1.0, 1e-9) << s2;
        }
        EXPECT_NEAR(integrate([&](double t) { return wn.fourier(t); }), 1.0, 1e-9) << s2;
    }
}

TEST(IntentionWrappedNormal, BranchesAgreeWhereTheyMeetAndMatchEquation8)
{
    const WrappedNormal at(2.5, kPi);
    for (double t = -kPi; t <= kPi; t += 0.01) {
        EXPECT_NEAR(at.wrapped_sum(t), at.fourier(t), 1e-10) << t;
        EXPECT_NEAR(at.density(t), wrapped_normal_exact(t, 2.5, kPi), 1e-10) << t;
    }
    // Continuity of the chosen branch across sigma^2 = pi.
    const WrappedNormal below(2.5, kPi - 1e-12), above(2.5, kPi + 1e-12);
    for (double t = -kPi; t <= kPi; t += 0.1) {
        EXPECT_NEAR(below.density(t), above.density(t), 1e-10);
    }
    for (double s2 : {0.05, 0.5, 2.0, 5.0, 20.0}) {
        const WrappedNormal wn(-1.0, s2);
        for (double t = -kPi; t <= kPi; t += 0.05) {
            EXPECT_NEAR(wn.density(t), wrapped_normal_exact(t, -1.0, s2), 1e-8 * std::max(1.0, wn.density(t)))
                << s2 << " " << t;
        }
    }
}

TEST(IntentionWrappedNormal, FromStatisticsWithAFloor)
{
    const auto s = HeadingStats::of(std::vector<double>(10, 1.0));  // R = 1, sigma^2 = 0
    const WrappedNormal wn(s, 0.15);
    EXPECT_NEAR(wn.sigma2(), 0.15 * 0.15, 1e-12);
    EXPECT_NEAR(wn.mu(), 1.0, 1e-12);
    const auto uniform = HeadingStats::of(std::vector<double>{0, kPi / 2, kPi, -kPi / 2});
    const WrappedNormal u(uniform, 0.15);
    EXPECT_NEAR(u.density(0.3), 1 / (2 * kPi), 1e-9);
}

TEST(IntentionGaussian2, DensityAndPsiByHand)
{
    PositionStats s;
    s.n = 10;
    s.mean = {1, 2};
    s.cov << 0.04, 0, 0, 0.25;  // sigma 0.2 and 0.5
    const Gaussian2 g(s, 0.01);
    EXPECT_NEAR(g.density(1, 2), 1 / (2 * kPi * 0.2 * 0.5), 1e-9);
    // 3 sigma along x: Mahalanobis distance 3, where equation 14 puts psi.
    EXPECT_NEAR(g.mahalanobis2(1.6, 2), 9, 1e-9);
    EXPECT_NEAR(g.density(1.6, 2), g.psi(), 1e-12);
    EXPECT_NEAR(g.psi(), std::exp(-4.5) / (2 * kPi * 0.1), 1e-12);
    // A correlated covariance against its inverse by hand.
    s.cov << 2, 1, 1, 2;  // inverse (1/3) [2 -1; -1 2], det 3
    const Gaussian2 c(s, 0.01);
    EXPECT_NEAR(c.mahalanobis2(2, 2), 2.0 / 3, 1e-12);
    EXPECT_NEAR(c.density(1, 2), 1 / (2 * kPi * std::sqrt(3.0)), 1e-12);
}

TEST(IntentionGaussian2, VarianceFloorForTooFewSamples)
{
    PositionStats one = PositionStats::of(std::vector<Eigen::Vector2d>{{1, 1}});
    const Gaussian2 g(one, 0.1);
    EXPECT_NEAR(g.covariance()(0, 0), 0.01, 1e-12);
    EXPECT_NEAR(g.covariance()(1, 1), 0.01, 1e-12);
    EXPECT_NEAR(g.density(1, 1), 1 / (2 * kPi * 0.01), 1e-9);
}

}  // namespace
}  // namespace pbi::intention
