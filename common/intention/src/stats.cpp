#include "intention/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace pbi::intention {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

double fold(double a)
{
    a = std::remainder(a, kTwoPi);
    return a <= -kPi ? a + kTwoPi : a;
}
}  // namespace

PositionStats PositionStats::of(std::span<const Eigen::Vector2d> samples)
{
    PositionStats s;
    s.n = static_cast<double>(samples.size());
    if (samples.empty()) {
        return s;
    }
    for (const auto& x : samples) {
        s.mean += x;
    }
    s.mean /= s.n;
    if (samples.size() >= 2) {
        for (const auto& x : samples) {
            const Eigen::Vector2d d = x - s.mean;
            s.cov += d * d.transpose();
        }
        s.cov /= s.n - 1;
    }
    return s;
}

PositionStats merge(const PositionStats& a, const PositionStats& b)
{
    if (a.n <= 0) {
        return b;
    }
    if (b.n <= 0) {
        return a;
    }
    PositionStats z;
    z.n = a.n + b.n;                                  // (11)
    z.mean = (a.n * a.mean + b.n * b.mean) / z.n;     // (12)
    const Eigen::Vector2d da = a.mean - z.mean, db = b.mean - z.mean;
    // (13): (A + B + C + D) / (n - 1); (n - 1) Sigma is the scatter matrix, 0 for n = 1.
    z.cov = ((a.n - 1) * a.cov + a.n * da * da.transpose() + (b.n - 1) * b.cov + b.n * db * db.transpose()) /
            (z.n - 1);
    return z;
}

HeadingStats HeadingStats::of(std::span<const double> thetas)
{
    HeadingStats s;
    s.n = static_cast<double>(thetas.size());
    for (double t : thetas) {
        s.mean_cos += std::cos(t);
        s.mean_sin += std::sin(t);
    }
    if (s.n > 0) {
        s.mean_cos /= s.n;
        s.mean_sin /= s.n;
    }
    return s;
}

double HeadingStats::mean() const { return std::atan2(mean_sin, mean_cos); }
double HeadingStats::resultant_length() const { return std::min(1.0, std::hypot(mean_cos, mean_sin)); }
double HeadingStats::circular_variance() const { return 1 - resultant_length(); }
double HeadingStats::sigma2() const
{
    const double r = resultant_length();
    return r < 1e-12 ? 1e6 : -2 * std::log(r);
}

HeadingStats merge(const HeadingStats& a, const HeadingStats& b)
{
    if (a.n <= 0) {
        return b;
    }
    if (b.n <= 0) {
        return a;
    }
    HeadingStats z;
    z.n = a.n + b.n;
    z.mean_cos = (a.n * a.mean_cos + b.n * b.mean_cos) / z.n;
    z.mean_sin = (a.n * a.mean_sin + b.n * b.mean_sin) / z.n;
    return z;
}

ArcStats merge(const ArcStats& a, const ArcStats& b) { return {merge(a.position, b.position), merge(a.heading, b.heading)}; }

ArcStats merge_decaying(const ArcStats& old, const ArcStats& add)
{
    if (add.position.n <= 0) {
        return old;
    }
    // n_old := n_new. At least 2 (when the old statistics had a spread) so that the
    // (n_old - 1) Sigma_old term of equation 13 keeps the old covariance.
    ArcStats weighted = old;
    weighted.position.n = std::min(old.position.n, std::max(add.position.n, 2.0));
    weighted.heading.n = std::min(old.heading.n, add.heading.n);
    return merge(weighted, add);
}

Gaussian2::Gaussian2(const PositionStats& stats, double min_sigma)
{
    mean_ = stats.mean;
    const double floor2 = min_sigma * min_sigma;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(stats.n >= 2 ? stats.cov : Eigen::Matrix2d::Zero());
    Eigen::Vector2d ev = es.eigenvalues();
    ev = ev.cwiseMax(floor2);
    cov_ = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    const Eigen::Matrix2d inv = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
    inv00_ = inv(0, 0);
    inv01_ = 0.5 * (inv(0, 1) + inv(1, 0));
    inv11_ = inv(1, 1);
    log_norm_ = -std::log(kTwoPi * std::sqrt(ev(0) * ev(1)));
}

double Gaussian2::density(double x, double y) const { return std::exp(log_density(x, y)); }
double Gaussian2::psi() const { return std::exp(log_norm_ - 4.5); }

WrappedNormal::WrappedNormal(double mu, double sigma2) : mu_(fold(mu)), sigma2_(sigma2)
{
    coef_ = 1 / std::sqrt(kTwoPi * sigma2_);
    inv2s2_ = 1 / (2 * sigma2_);
}

WrappedNormal::WrappedNormal(const HeadingStats& stats, double min_sigma)
    : WrappedNormal(stats.mean(), std::max(stats.sigma2(), min_sigma * min_sigma))
{
}

double WrappedNormal::wrapped_sum(double theta) const
{
    const double d = fold(theta - mu_);
    double s = 0;
    for (int k = -3; k <= 3; ++k) {
        const double e = d + kTwoPi * k;
        s += std::exp(-e * e * inv2s2_);
    }
    return coef_ * s;
}

double WrappedNormal::fourier(double theta) const
{
    const double d = theta - mu_;
    // rho^(p^2), rho = exp(-sigma^2 / 2): made here, so that a wrapped normal made per pose
    // (GoalCone's, in the network's step) costs no exp it does not use.
    double s = 0;
    for (int p = 1; p <= 3; ++p) {
        s += std::exp(-0.5 * sigma2_ * p * p) * std::cos(p * d);
    }
    return (1 + 2 * s) / kTwoPi;
}

double WrappedNormal::density(double theta) const
{
    if (sigma2_ > kPi) {
        return fourier(theta);
    }
    // k = -3..3 with d folded into (-pi, pi]: only k = 0 and the neighbour on d's side
    // matter above 1e-6; the full sum is wrapped_sum.
    const double d = fold(theta - mu_);
    const double e1 = d > 0 ? d - kTwoPi : d + kTwoPi;
    const double e2 = d > 0 ? d + kTwoPi : d - kTwoPi;
    const double e3 = d > 0 ? d - 2 * kTwoPi : d + 2 * kTwoPi;
    return coef_ * (std::exp(-d * d * inv2s2_) + std::exp(-e1 * e1 * inv2s2_) + std::exp(-e2 * e2 * inv2s2_) +
                    std::exp(-e3 * e3 * inv2s2_));
}

}  // namespace pbi::intention
