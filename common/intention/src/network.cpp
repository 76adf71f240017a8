#include "intention/network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pbi::intention {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kLn2 = std::numbers::ln2;
constexpr double kLogFourierMax = 1.0986122886681098;  // ln 3 >= ln(1 + 2 (h1 + h2 + h3))
}  // namespace

Network::FlatArc Network::flatten(const Arc& a)
{
    FlatArc f{};
    f.mx = a.position.mean().x();
    f.my = a.position.mean().y();
    f.i00 = a.position.inv00();
    f.i01 = a.position.inv01();
    f.i11 = a.position.inv11();
    f.psi = a.psi;
    if (a.cone) {
        const GoalCone& c = *a.cone;
        f.kind = kCone;
        f.cone = static_cast<uint32_t>(cones_.size());
        f.log_scale = std::log(a.a) - 0.5 * std::log(kTwoPi);
        // The wrapped normal's peak is below twice its k = 0 term's.
        const double peak = std::max(1 / kTwoPi, (1 - c.turning) * 2 / std::sqrt(kTwoPi * c.drive.sigma2()) + c.turning / kTwoPi);
        cones_.push_back({c, std::log(peak)});
        return f;
    }
    const double s2 = a.heading.sigma2();
    f.mu = a.heading.mu();
    const double base = std::log(a.a) + a.position.log_norm();
    if (s2 > kPi) {
        f.kind = kFourier;
        f.log_scale = base - std::log(kTwoPi);
        f.h1 = std::exp(-0.5 * s2);
        f.h2 = std::exp(-2 * s2);
        f.h3 = std::exp(-4.5 * s2);
    } else {
        f.kind = s2 <= 1.0 ? kNarrow : kMedium;
        f.log_scale = base - 0.5 * std::log(kTwoPi * s2);
        f.h1 = 1 / (2 * s2);
    }
    return f;
}

double Network::arc_value(const FlatArc& a, double r2, double theta, double log_token, double log_floor)
{
    // theta and mu both lie in (-pi, pi]: one correction folds the difference.
    double d = theta - a.mu;
    if (d > kPi) {
        d -= kTwoPi;
    } else if (d <= -kPi) {
        d += kTwoPi;
    }
    const double g = log_token + a.log_scale - 0.5 * r2;
    if (a.kind == kFourier) {
        if (g + kLogFourierMax < log_floor) {
            return 0;
        }
        const double c1 = std::cos(d);
        const double c2 = 2 * c1 * c1 - 1;
        const double c3 = c1 * (2 * c2 - 1);
        return std::exp(g) * (1 + 2 * (a.h1 * c1 + a.h2 * c2 + a.h3 * c3));
    }
    const double x0 = g - d * d * a.h1;
    if (x0 + kLn2 < log_floor && a.kind == kNarrow) {
        // The k = 0 term is the larger of the two kept ones (|d| <= pi <= |e1|).
        return 0;
    }
    const double e1 = d > 0 ? d - kTwoPi : d + kTwoPi;
    double v = std::exp(x0) + std::exp(g - e1 * e1 * a.h1);
    if (a.kind == kMedium) {
        const double e2 = d > 0 ? d + kTwoPi : d - kTwoPi;
        const double e3 = d > 0 ? d - 2 * kTwoPi : d + 2 * kTwoPi;
        v += std::exp(g - e2 * e2 * a.h1) + std::exp(g - e3 * e3 * a.h1);
    }
    return v;
}

double Network::cone_value(const FlatArc& a, const Observation& o, double r2, double log_token,
                           double log_floor) const
{
    const FlatCone& fc = cones_[a.cone];
    const GoalCone& c = fc.cone;
    const double g = log_token + a.log_scale - 0.5 * r2;
    if (g - std::log(c.min_sigma) + fc.log_heading_max < log_floor) {
        return 0;  // the across term's normaliser is at most 1 / min_sigma
    }
    return std::exp(g - 0.5 * std::log(c.across_variance(c.along(o.x, o.y)))) * c.heading_density(o.x, o.y, o.theta);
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
    const double programs = static_cast<double>(names_.size());
    if (options_.garbage == Garbage::kThesis) {
        stay_ = enter_ = 1 / (programs + 1);
    } else {
        stay_ = programs > 0 ? 1 - options_.alpha : 1;
        enter_ = programs > 0 ? options_.alpha / programs : 0;
    }
    reset();
}

double Network::max_log_arc(const Observation& o) const
{
    double theta = std::remainder(o.theta, kTwoPi);
    if (theta <= -kPi) {
        theta += kTwoPi;
    }
    double best = -std::numeric_limits<double>::infinity();
    const auto value = [&](const FlatArc& a) {
        const double r2 = distance2(a, o);
        // Only arcs that may beat the best so far are evaluated (exp(-745) is the smallest
        // double).
        if (a.kind != kCone && a.log_scale + kLogFourierMax + kLn2 - 0.5 * r2 < best) {
            return;
        }
        const double v = a.kind == kCone ? cone_value(a, o, r2, 0.0, std::max(best, -745.0))
                                         : arc_value(a, r2, theta, 0.0, -745.0);
        if (v > 0) {
            best = std::max(best, std::log(v));
        }
    };
    for (std::size_t i = 1; i < state_count(); ++i) {
        value(self_[i]);
        if (has_next_[i]) {
            value(next_[i]);
        }
    }
    return best;
}

void Network::set_garbage_level(std::optional<double> log_level)
{
    log_level_ = log_level;
    level_ = log_level ? std::exp(*log_level) : 0.0;
}

void Network::reset()
{
    tokens_.assign(state_count(), 0.0);
    tokens_[0] = 1.0;
    log_tokens_.assign(state_count(), -std::numeric_limits<double>::infinity());
    log_tokens_[0] = 0.0;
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
    double theta = std::remainder(o.theta, kTwoPi);
    if (theta <= -kPi) {
        theta += kTwoPi;
    }
    const double log_eps = std::log(eps);
    // Token times a_ij b_ij(o), computed from ln(token) so that nothing passes through
    // subnormal numbers: a product below epsilon (in particular one that underflows)
    // becomes epsilon.
    auto pass = [&](const FlatArc& a, double token, double log_token, double& into) {
        const double r2 = distance2(a, o);
        if (r2 < best_r2) {
            best_r2 = r2;
            psi = a.kind == kCone ? cones_[a.cone].cone.psi(o.x, o.y) : a.psi;
        }
        if (token <= 0) {
            return;
        }
        double v = a.kind == kCone ? cone_value(a, o, r2, log_token, log_eps) : arc_value(a, r2, theta, log_token, log_eps);
        if (!(v >= eps)) {
            v = eps;
        }
        into = std::max(into, v);
    };
    for (std::size_t i = 1; i < n; ++i) {
        const double tok = tokens_[i];
        const double lt = log_tokens_[i];
        pass(self_[i], tok, lt, scratch_[i]);
        if (has_next_[i]) {
            pass(next_[i], tok, lt, scratch_[i + 1]);
        }
    }
    if (n > 1) {
        if (log_level_) {
            psi = level_;
        }
        const auto floored = [&](double g) { return g >= eps || tokens_[0] <= 0 ? g : eps; };
        scratch_[0] = std::max(scratch_[0], floored(tokens_[0] * psi * stay_));
        const double v = floored(tokens_[0] * psi * enter_);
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
        log_tokens_[i] = v > 0 ? std::log(v) : -std::numeric_limits<double>::infinity();
        if (v > best_v) {
            best_v = v;
            best_ = i;
        }
    }
    tokens_.swap(scratch_);
    ++steps_;
}

}  // namespace pbi::intention
