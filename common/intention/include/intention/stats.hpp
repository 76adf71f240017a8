// Sample statistics and observation densities of the program CDHMMs (thesis 6.1.1,
// equations 2-9, 11-14; appendix C).
//
// Covariance convention: one, everywhere. The thesis's equation 3 divides by T while its
// merge (equations 11-13, appendix C) divides by n - 1; mixing the two makes repeated
// merges drift. PositionStats::cov is always the unbiased sample covariance
// (divide by n - 1), for which appendix C's merge is exact, and it is what the density
// N(mu, Sigma) uses (with a variance floor applied only when the density is made, so the
// stored statistics stay mergeable).
//
// Headings are circular (Mardia 1972): HeadingStats keeps the mean resultant vector
// (mean cos, mean sin), whose merge is exact by weighted averaging. Equation 6 with its
// squares restored: S = 1 - R, R = |(sum cos, sum sin)| / T; equation 7: sigma^2 =
// -2 ln(1 - S) = -2 ln R. Equation 8 is centred on the mean: WN(theta) = sum_k
// exp(-(theta - mu + 2 pi k)^2 / 2 sigma^2) / sqrt(2 pi sigma^2). Equation 9's two
// branches: for sigma^2 <= pi that sum over k = -3..3 (theta - mu folded into (-pi, pi]),
// for sigma^2 > pi the Fourier form (1 + 2 sum_{p=1..3} rho^(p^2) cos p(theta - mu)) / 2 pi,
// rho = exp(-sigma^2 / 2). Both integrate to 1 over a turn and meet at sigma^2 = pi to
// about 1e-10 (tests/unit/intention/stats_test.cpp).
//
// Value types; thread-compatible.
#pragma once

#include <span>

#include <Eigen/Core>

namespace pbi::intention {

// n, mean and unbiased covariance of 2-D positions (equations 2, 3 with n - 1).
struct PositionStats {
    double n = 0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();  // sum (x - mean)(x - mean)^T / (n - 1); 0 when n < 2

    static PositionStats of(std::span<const Eigen::Vector2d> samples);
};

// Equations 11-13 (appendix C): the statistics of the union of two sample sets, from
// their statistics alone. Exact: merge(of(X), of(Y)) == of(X u Y).
PositionStats merge(const PositionStats& a, const PositionStats& b);

// Circular statistics of headings (equations 5-7).
struct HeadingStats {
    double n = 0;
    double mean_cos = 0;  // (1/n) sum cos theta
    double mean_sin = 0;  // (1/n) sum sin theta

    static HeadingStats of(std::span<const double> thetas);
    double mean() const;                // equation 5 (atan2), radians
    double resultant_length() const;    // R in [0, 1]
    double circular_variance() const;   // equation 6: S = 1 - R
    double sigma2() const;              // equation 7: -2 ln R (a large value when R ~ 0)
};

HeadingStats merge(const HeadingStats& a, const HeadingStats& b);

// The statistics of one arc of a program model: positions and headings of the
// observations associated with it.
struct ArcStats {
    PositionStats position;
    HeadingStats heading;
};

ArcStats merge(const ArcStats& a, const ArcStats& b);
// The online update of section 6.1.2 with n_old = n_new: the old statistics enter
// equations 11-13 with the weight of the new batch (n_old := n_add), so that every
// update halves the weight of all earlier evidence and old executions decay. When `old`
// is empty the result is `add`.
ArcStats merge_decaying(const ArcStats& old, const ArcStats& add);

// N(mu, Sigma) of equation 4, with Sigma's eigenvalues floored at min_sigma^2.
class Gaussian2 {
public:
    Gaussian2() = default;
    Gaussian2(const PositionStats& stats, double min_sigma);

    // Squared Mahalanobis distance of equation 15.
    double mahalanobis2(double x, double y) const
    {
        const double dx = x - mean_.x(), dy = y - mean_.y();
        return inv00_ * dx * dx + 2 * inv01_ * dx * dy + inv11_ * dy * dy;
    }
    double density(double x, double y) const;
    double log_density(double x, double y) const { return log_norm_ - 0.5 * mahalanobis2(x, y); }
    // Equation 14: the density at Mahalanobis distance 3, exp(-4.5) / (2 pi sqrt|Sigma|).
    double psi() const;
    const Eigen::Vector2d& mean() const { return mean_; }
    const Eigen::Matrix2d& covariance() const { return cov_; }
    double log_norm() const { return log_norm_; }  // -ln(2 pi sqrt|Sigma|)
    double inv00() const { return inv00_; }
    double inv01() const { return inv01_; }
    double inv11() const { return inv11_; }

private:
    Eigen::Vector2d mean_ = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov_ = Eigen::Matrix2d::Identity();
    double inv00_ = 1, inv01_ = 0, inv11_ = 1;
    double log_norm_ = 0;
};

// WN(mu, sigma^2) of equations 8 and 9.
class WrappedNormal {
public:
    WrappedNormal() = default;
    WrappedNormal(double mu, double sigma2);
    // From circular statistics, sigma^2 floored at min_sigma^2.
    WrappedNormal(const HeadingStats& stats, double min_sigma);

    // Equation 9: the branch chosen by sigma^2 (<= pi: wrapped sum, > pi: Fourier).
    double density(double theta) const;
    // The two branches themselves, for any sigma^2 (tests compare them at the seam).
    double wrapped_sum(double theta) const;
    double fourier(double theta) const;
    double mu() const { return mu_; }
    double sigma2() const { return sigma2_; }

private:
    double mu_ = 0;
    double sigma2_ = 1;
    double coef_ = 0;      // 1 / sqrt(2 pi sigma^2)
    double inv2s2_ = 0;    // 1 / (2 sigma^2)
};

}  // namespace pbi::intention
