#include "intention/network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pbi::intention {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;
}  // namespace

Network::FlatArc Network::flatten(const Arc& a)
{
    FlatArc f{};
    f.mx = a.position.mean().x();
    f.my = a.position.mean().y();
    f.i00 = a.position.inv00();
    f.i01 = a.position.inv01();
    f.i11 = a.position.inv11();
    f.log_scale = std::log(a.a) + a.position.log_norm();
    f.psi = a.psi;
    const double s2 = a.heading.sigma2();
    f.mu = a.heading.mu();
    f.coef = 1 / std::sqrt(kTwoPi * s2);
    f.inv2s2 = 1 / (2 * s2);
    f.rho1 = std::exp(-0.5 * s2);
    f.rho2 = std::exp(-2 * s2);
    f.rho3 = std::exp(-4.5 * s2);
    f.fourier = s2 > kPi;
    return f;
}

double Network::heading_density(const FlatArc& a, double theta)
{
    double d = std::remainder(theta - a.mu, kTwoPi);
    if (a.fourier) {
        const double c1 = std::cos(d);
        const double c2 = 2 * c1 * c1 - 1;
        const double c3 = c1 * (2 * c2 - 1);
        return (1 + 2 * (a.rho1 * c1 + a.rho2 * c2 + a.rho3 * c3)) / kTwoPi;
    }
    if (d <= -kPi) {
        d += kTwoPi;
    }
    // Same terms as WrappedNormal::density: k = 0, both k = +-1, and k = +-2 on d's side.
    const double e1 = d > 0 ? d - kTwoPi : d + kTwoPi;
    const double e2 = d > 0 ? d + kTwoPi : d - kTwoPi;
    const double e3 = d > 0 ? d - 2 * kTwoPi : d + 2 * kTwoPi;
    return a.coef * (std::exp(-d * d * a.inv2s2) + std::exp(-e1 * e1 * a.inv2s2) + std::exp(-e2 * e2 * a.inv2s2) +
                     std::exp(-e3 * e3 * a.inv2s2));
}

Network::Network(const std::vector<const ProgramModel*>& models, NetworkOptions options) : options_(options)
{
    program_of_.push_back(-1);
    index_.push_back(0);
    labels_.push_back("s00");
    self_.push_back({});
    next_.push_back({});
    has_next_.push_back(0);
    for (const ProgramModel* m : models) {
        const int p = static_cast<int>(names_.size());
        names_.push_back(m->name());
        offset_.push_back(program_of_.size());
        count_.push_back(m->state_count());
        for (std::size_t k = 0; k < m->state_count(); ++k) {
            program_of_.push_back(p);
            index_.push_back(static_cast<uint32_t>(k));
            labels_.push_back(m->name() + "/" + std::to_string(k));
            self_.push_back(flatten(m->self_arc(k)));
            const bool last = k + 1 == m->state_count();
            next_.push_back(last ? FlatArc{} : flatten(m->next_arc(k)));
            has_next_.push_back(last ? 0 : 1);
        }
    }
    reset();
}

void Network::reset()
{
    tokens_.assign(state_count(), 0.0);
    tokens_[0] = 1.0;
    scratch_.assign(state_count(), 0.0);
    best_ = 0;
    steps_ = 0;
}

void Network::step(const Observation& o)
{
    const std::size_t n = state_count();
    std::fill(scratch_.begin(), scratch_.end(), 0.0);
    double best_r2 = std::numeric_limits<double>::infinity();
    double psi = 0;
    const double eps = options_.epsilon;
    auto pass = [&](const FlatArc& a, double token, double& into) {
        const double dx = o.x - a.mx, dy = o.y - a.my;
        const double r2 = a.i00 * dx * dx + 2 * a.i01 * dx * dy + a.i11 * dy * dy;
        if (r2 < best_r2) {
            best_r2 = r2;
            psi = a.psi;
        }
        if (token <= 0) {
            return;
        }
        double v = token * std::exp(a.log_scale - 0.5 * r2);
        if (v > 0) {
            v *= heading_density(a, o.theta);
        }
        if (!(v > 0)) {
            v = eps;
        }
        into = std::max(into, v);
    };
    for (std::size_t i = 1; i < n; ++i) {
        const double tok = tokens_[i];
        pass(self_[i], tok, scratch_[i]);
        if (has_next_[i]) {
            pass(next_[i], tok, scratch_[i + 1]);
        }
    }
    if (n > 1) {
        const double g = tokens_[0] * psi / static_cast<double>(names_.size() + 1);
        const double v = g > 0 || tokens_[0] <= 0 ? g : eps;
        scratch_[0] = std::max(scratch_[0], v);
        for (std::size_t p = 0; p < names_.size(); ++p) {
            scratch_[offset_[p]] = std::max(scratch_[offset_[p]], v);
        }
    } else {
        scratch_[0] = tokens_[0];
    }
    garbage_psi_ = psi;
    nearest_r_ = std::sqrt(best_r2);
    double sum = 0;
    for (double v : scratch_) {
        sum += v;
    }
    if (!(sum > 0) || !std::isfinite(sum)) {
        tokens_.swap(scratch_);
        reset();
        ++steps_;
        return;
    }
    const double inv = 1 / sum;
    best_ = 0;
    double best_v = -1;
    for (std::size_t i = 0; i < n; ++i) {
        const double v = scratch_[i] * inv;
        scratch_[i] = v;
        if (v > best_v) {
            best_v = v;
            best_ = i;
        }
    }
    tokens_.swap(scratch_);
    ++steps_;
}

}  // namespace pbi::intention
