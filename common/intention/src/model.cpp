#include "intention/model.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace pbi::intention {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kTurningOnTheWay = 0.01;  // GoalCone: a heading off the goal mid-way

std::string fmt(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

struct Samples {
    std::vector<Eigen::Vector2d> pos;
    std::vector<double> theta;
    void add(const Observation& o)
    {
        pos.emplace_back(o.x, o.y);
        theta.push_back(o.theta);
    }
    ArcStats stats() const { return {PositionStats::of(pos), HeadingStats::of(theta)}; }
};

const Observation& nearest(const std::vector<Observation>& poses, double t)
{
    const Observation* best = &poses.front();
    for (const auto& o : poses) {
        if (std::abs(o.t - t) < std::abs(best->t - t)) {
            best = &o;
        }
    }
    return *best;
}

// The goal of a Goto (its point parameter "position"); none for other primitives.
std::optional<Eigen::Vector2d> goal_of(const msg::PrimitiveCall& call)
{
    if (call.primitive() != "Goto") {
        return std::nullopt;
    }
    for (const auto& p : call.parameters()) {
        if (p.name() == "position" && p.kind() == msg::PARAMETER_POINT && p.points().size() == 1) {
            return Eigen::Vector2d(p.points()[0].x(), p.points()[0].y());
        }
    }
    return std::nullopt;
}

GoalStats goal_stats(const Samples& s, const Eigen::Vector2d& g, const ModelOptions& o)
{
    std::vector<double> direction, drive;
    double turning = 0;
    for (std::size_t i = 0; i < s.pos.size(); ++i) {
        const Eigen::Vector2d u = s.pos[i] - g;
        if (u.norm() < o.goal_radius) {
            continue;
        }
        direction.push_back(std::atan2(u.y(), u.x()));
        const double off = std::remainder(s.theta[i] - std::atan2(-u.y(), -u.x()), kTwoPi);
        if (std::abs(off) <= o.turn_limit) {
            drive.push_back(off);
        } else {
            turning += 1;
        }
    }
    return {HeadingStats::of(direction), HeadingStats::of(drive), turning};
}

}  // namespace

GoalStats merge(const GoalStats& a, const GoalStats& b)
{
    return {merge(a.direction, b.direction), merge(a.drive, b.drive), a.turning + b.turning};
}

GoalStats merge_decaying(const GoalStats& old, const GoalStats& add)
{
    const double old_n = old.drive.n + old.turning, add_n = add.drive.n + add.turning;
    if (add_n <= 0) {
        return old;
    }
    GoalStats weighted = old;
    weighted.direction.n = std::min(old.direction.n, add.direction.n);
    const double f = old_n > add_n ? add_n / old_n : 1.0;
    weighted.drive.n *= f;
    weighted.turning *= f;
    return merge(weighted, add);
}

double GoalCone::along(double x, double y) const { return axis.x() * (x - goal.x()) + axis.y() * (y - goal.y()); }

double GoalCone::across_variance(double along_axis) const
{
    return min_sigma * min_sigma + sigma_bearing * sigma_bearing * along_axis * along_axis;
}

double GoalCone::mahalanobis2(double x, double y) const
{
    const double a = along(x, y), across = axis.x() * (y - goal.y()) - axis.y() * (x - goal.x());
    const double beyond = (a < 0 ? -a : std::max(0.0, a - length)) / start_offset;
    return beyond * beyond + across * across / across_variance(a);
}

double GoalCone::log_position(double x, double y) const
{
    return -0.5 * std::log(kTwoPi * across_variance(along(x, y))) - 0.5 * mahalanobis2(x, y);
}

double GoalCone::psi(double x, double y) const { return std::exp(-4.5) / std::sqrt(kTwoPi * across_variance(along(x, y))); }

double GoalCone::heading_density(double x, double y, double theta) const
{
    const double ux = x - goal.x(), uy = y - goal.y();
    const double rho = std::max(std::hypot(ux, uy), 1e-3);
    // Where the goal is known to min_sigma, its bearing is known to about min_sigma / rho.
    const double s = min_sigma / rho;
    const WrappedNormal wn(drive.mu(), drive.sigma2() + s * s);
    // The robot turns on the spot where the Goto starts, not on the way.
    const double w = along(x, y) > length - radius ? turning : kTurningOnTheWay;
    return (1 - w) * wn.density(theta - std::atan2(-uy, -ux)) + w / kTwoPi;
}

Expected<std::vector<StateStats>> ProgramModel::execution_stats(const Execution& e,
                                                                const std::vector<msg::PrimitiveCall>& primitives,
                                                                const ModelOptions& options, std::size_t index)
{
    const std::string where = "execution " + std::to_string(index);
    const std::size_t n = primitives.size();
    if (e.actions.size() != n) {
        return Error{where + ": " + std::to_string(e.actions.size()) + " action spans for a program of " +
                     std::to_string(n) + " primitives"};
    }
    if (e.poses.empty()) {
        return Error{where + ": no observations"};
    }
    for (std::size_t k = 0; k < n; ++k) {
        const auto& s = e.actions[k];
        if (!std::isfinite(s.start) || !std::isfinite(s.end)) {
            return Error{where + ": action " + std::to_string(k) + " has a non-finite time"};
        }
        if (s.end < s.start) {
            return Error{where + ": action " + std::to_string(k) + " ends at " + fmt(s.end) + " s before it starts at " +
                         fmt(s.start) + " s"};
        }
        if (k > 0 && s.start < e.actions[k - 1].end) {
            return Error{where + ": action " + std::to_string(k) + " starts at " + fmt(s.start) +
                         " s before action " + std::to_string(k - 1) + " ends at " + fmt(e.actions[k - 1].end) + " s"};
        }
    }
    std::vector<Samples> on(n + 1), off(n + 1);
    double last_t = -std::numeric_limits<double>::infinity();
    std::size_t k = 0;  // first action whose end is >= t
    for (std::size_t i = 0; i < e.poses.size(); ++i) {
        const auto& o = e.poses[i];
        if (!std::isfinite(o.t) || !std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.theta)) {
            return Error{where + ": observation " + std::to_string(i) + " is not finite (t " + fmt(o.t) + ", x " +
                         fmt(o.x) + ", y " + fmt(o.y) + ", theta " + fmt(o.theta) + ")"};
        }
        if (o.t < last_t) {
            return Error{where + ": observation " + std::to_string(i) + " at " + fmt(o.t) +
                         " s comes after one at " + fmt(last_t) + " s"};
        }
        last_t = o.t;
        while (k < n && o.t > e.actions[k].end) {
            ++k;
        }
        if (k == n) {
            off[n].add(o);  // after the last action
        } else if (o.t >= e.actions[k].start) {
            on[k + 1].add(o);
        } else if (k == 0) {
            on[0].add(o);  // before the first action
        } else {
            off[k].add(o);  // between action k - 1 and action k: OFF of state k
        }
    }
    for (std::size_t s = 0; s <= n; ++s) {
        if (on[s].pos.empty()) {
            on[s].add(nearest(e.poses, s == 0 ? e.actions[0].start : e.actions[s - 1].start));
        }
    }
    std::vector<StateStats> out(n + 2);
    for (std::size_t s = 0; s <= n; ++s) {
        out[s].self = on[s].stats();
        out[s].next = off[s].stats();
        out[s].on = static_cast<double>(on[s].pos.size());
        out[s].off = static_cast<double>(off[s].pos.size()) + 1;
        if (s > 0) {
            if (auto g = goal_of(primitives[s - 1])) {
                out[s].goal = goal_stats(on[s], *g, options);
            }
        }
    }
    Samples end = off[n];
    if (end.pos.empty()) {
        end.add(e.poses.back());
    }
    out[n + 1].self = end.stats();
    out[n + 1].on = static_cast<double>(end.pos.size());
    out[n + 1].off = 0;
    return out;
}

Expected<ProgramModel> ProgramModel::build(const std::string& name, std::vector<msg::PrimitiveCall> primitives,
                                           const std::vector<Execution>& executions, const ModelOptions& options)
{
    if (primitives.empty()) {
        return Error{"program '" + name + "': no primitives to model"};
    }
    if (executions.empty()) {
        return Error{"program '" + name + "': no executions to build its model from"};
    }
    ProgramModel m;
    m.name_ = name;
    m.options_ = options;
    for (std::size_t i = 0; i < executions.size(); ++i) {
        auto s = execution_stats(executions[i], primitives, options, i);
        if (!s) {
            return Error{"program '" + name + "': " + s.error().message()};
        }
        if (m.stats_.empty()) {
            m.stats_ = std::move(*s);
            continue;
        }
        for (std::size_t k = 0; k < m.stats_.size(); ++k) {
            auto& a = m.stats_[k];
            const auto& b = (*s)[k];
            a.self = merge(a.self, b.self);
            a.next = merge(a.next, b.next);
            a.on += b.on;
            a.off += b.off;
            a.goal = merge(a.goal, b.goal);
        }
    }
    m.primitives_ = std::move(primitives);
    m.executions_ = executions.size();
    m.make_densities();
    return m;
}

Expected<ProgramModel> ProgramModel::from_stats(const std::string& name, std::vector<msg::PrimitiveCall> primitives,
                                                std::vector<StateStats> stats, std::size_t executions,
                                                const ModelOptions& options)
{
    if (primitives.empty()) {
        return Error{"program '" + name + "': no primitives to model"};
    }
    if (stats.size() != primitives.size() + 2) {
        return Error{"program '" + name + "': " + std::to_string(stats.size()) + " states for " +
                     std::to_string(primitives.size()) + " primitives (expected " +
                     std::to_string(primitives.size() + 2) + ")"};
    }
    const auto bad_heading = [](const HeadingStats& h) {
        return !(h.n >= 0) || !std::isfinite(h.mean_cos) || !std::isfinite(h.mean_sin) ||
               std::hypot(h.mean_cos, h.mean_sin) > 1 + 1e-9;
    };
    const auto bad_arc = [&](const ArcStats& a) {
        const auto& p = a.position;
        return !(p.n >= 0) || !p.mean.allFinite() || !p.cov.allFinite() || bad_heading(a.heading);
    };
    for (std::size_t k = 0; k < stats.size(); ++k) {
        const auto& st = stats[k];
        const bool last = k + 1 == stats.size();
        const std::string where = "program '" + name + "' state " + std::to_string(k) + ": ";
        if (!(st.on >= 0) || !(st.off >= 0) || !std::isfinite(st.on) || !std::isfinite(st.off) ||
            (!last && !(st.on + st.off > 0))) {
            return Error{where + "counts on " + fmt(st.on) + ", off " + fmt(st.off) + " are not usable"};
        }
        if (bad_arc(st.self) || (!last && bad_arc(st.next))) {
            return Error{where + "statistics are not finite or out of range"};
        }
        const auto& g = st.goal;
        if (bad_heading(g.direction) || bad_heading(g.drive) || !(g.turning >= 0) || !std::isfinite(g.turning)) {
            return Error{where + "goal statistics are not finite or out of range"};
        }
        if (st.self.position.n < 1) {
            return Error{where + "its recurrent arc has no samples (n " + fmt(st.self.position.n) + ")"};
        }
    }
    ProgramModel m;
    m.name_ = name;
    m.options_ = options;
    m.primitives_ = std::move(primitives);
    m.stats_ = std::move(stats);
    m.executions_ = executions;
    m.make_densities();
    return m;
}

Expected<bool> ProgramModel::update(const Execution& execution)
{
    auto s = execution_stats(execution, primitives_, options_, executions_);
    if (!s) {
        return Error{"program '" + name_ + "': " + s.error().message()};
    }
    for (std::size_t k = 0; k < stats_.size(); ++k) {
        auto& a = stats_[k];
        const auto& b = (*s)[k];
        a.self = merge_decaying(a.self, b.self);
        a.next = merge_decaying(a.next, b.next);
        // The counts of equation 10 decay the same way: the old ones weigh as much as
        // the new execution's.
        const double old_total = a.on + a.off, add_total = b.on + b.off;
        const double f = old_total > add_total && old_total > 0 ? add_total / old_total : 1.0;
        a.on = a.on * f + b.on;
        a.off = a.off * f + b.off;
        a.goal = merge_decaying(a.goal, b.goal);
    }
    ++executions_;
    make_densities();
    return true;
}

std::optional<GoalCone> ProgramModel::cone(std::size_t k) const
{
    const auto goal = goal_of(primitives_[k - 1]);
    const StateStats& st = stats_[k];
    const GoalStats& gs = st.goal;
    if (!options_.goal_arcs || !goal || gs.direction.n < 2 || gs.direction.resultant_length() < 1e-9) {
        return std::nullopt;  // not a Goto, or it started within goal_radius: the ellipse
    }
    if (gs.direction.sigma2() > options_.max_cone_spread * options_.max_cone_spread) {
        return std::nullopt;  // its runs went around something: not a line, the ellipse
    }
    GoalCone c;
    c.goal = *goal;
    const double dir = gs.direction.mean();
    c.axis = {std::cos(dir), std::sin(dir)};
    const PositionStats& p = st.self.position;
    c.min_sigma = options_.min_sigma;
    c.start_offset = options_.start_offset;
    // The uniform's upper end: mean + sqrt(3) sigma of the samples along the axis.
    const double var_along = p.n >= 2 ? c.axis.dot(p.cov * c.axis) : 0.0;
    c.length = std::max(c.axis.dot(p.mean - c.goal) + std::sqrt(3 * var_along), options_.goal_radius);
    c.sigma_bearing = std::sqrt(std::max(gs.direction.sigma2(), std::pow(c.start_offset / c.length, 2)));
    c.radius = options_.goal_radius;
    // One pseudo-sample each way: a run that never turned does not make turning impossible.
    c.turning = (gs.turning + 1) / (gs.turning + gs.drive.n + 2);
    c.drive = WrappedNormal(gs.drive, options_.min_sigma_theta);
    return c;
}

void ProgramModel::make_densities()
{
    const std::size_t states = stats_.size();
    self_.assign(states, {});
    next_.assign(states, {});
    auto arc = [&](const ArcStats& st, double a) {
        Arc r;
        r.position = Gaussian2(st.position, options_.min_sigma);
        r.heading = WrappedNormal(st.heading, options_.min_sigma_theta);
        r.a = a;
        r.psi = r.position.psi();
        return r;
    };
    for (std::size_t k = 0; k + 1 < states; ++k) {
        const auto& st = stats_[k];
        const double total = st.on + st.off;
        self_[k] = arc(st.self, st.on / total);
        if (k > 0) {
            self_[k].cone = cone(k);
        } else if (options_.goal_arcs) {
            // Where the person left the robot: a few runs do not say how far off home it
            // may be, nor which way it faces.
            self_[0].position = Gaussian2(st.self.position, std::max(options_.min_sigma, options_.start_offset));
            self_[0].heading = WrappedNormal(0, 1e6);
            self_[0].psi = self_[0].position.psi();
        }
        const bool borrowed = st.next.position.n < 2;
        next_[k] = arc(borrowed ? stats_[k + 1].self : st.next, st.off / total);
        if (borrowed && k + 2 < states) {
            next_[k].cone = cone(k + 1);  // the next action's arc, as it starts
        }
    }
    self_[states - 1] = arc(stats_[states - 1].self, 1.0);
}

}  // namespace pbi::intention
