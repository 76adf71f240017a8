// lambda_p: the left-right CDHMM of one stored program (thesis 6.1.1, Figure 14).
//
// States: 0 is the start state s_p0, 1..N one per primitive (action) of the program,
// N + 1 the end state s_pe. Every state k <= N has a recurrent arc (k, k) and a
// transition arc (k, k + 1); the end state has only its recurrent arc (a = 1: it holds
// the robot's final pose). Observations o_t = (x, y, theta) are emitted on arcs:
// b_ij = N(mu_ij, Sigma_ij) . WN(mu_theta_ij, S_theta_ij) (equation 1).
//
// Which observation belongs to which arc (Figure 14, tau^{p,aON} / tau^{p,aOFF}):
//   before the first primitive starts            arc (0, 0)         (the start pose)
//   while primitive k runs                         arc (k, k)         (ON of action k)
//   after primitive k ends, before k + 1 starts    arc (k, k + 1)     (OFF of action k)
//   after the last primitive ends                  arc (N, N + 1) and the end state's
//                                                  arc (N + 1, N + 1) (the last pose
//                                                  when there is no such sample)
// A primitive that ran between two samples (Vacuum) gets the sample nearest its start,
// so every action has at least one observation per execution. A transition arc with
// fewer than two OFF samples takes the statistics of the next state's recurrent arc
// instead (the ON samples of the next action; for (N, N + 1) the end state's, the final
// pose) -- the robot is where the next action starts.
// Equation 10 with one pseudo-count: a_kk = |ON| / (|ON| + |OFF| + e), a_k,k+1 the rest,
// e = number of executions (each execution passes the transition once, even when no
// sample fell between the two primitives).
//
// Thread-compatible value type.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "intention/stats.hpp"
#include "robot/expected.hpp"

namespace pbi::intention {

using robot::Error;
using robot::Expected;

// One observation: the robot's pose at time t (seconds on any clock the caller keeps
// consistent; the world frame, metres and radians).
struct Observation {
    double t = 0;
    double x = 0;
    double y = 0;
    double theta = 0;
};

// When primitive k of the program ran: [start, end] on the observations' clock.
struct ActionSpan {
    double start = 0;
    double end = 0;
};

// One execution of a program: its observations (any rate; they are used as given,
// Monitor downsamples to 5 Hz first) and one span per primitive, in program order.
struct Execution {
    std::vector<Observation> poses;
    std::vector<ActionSpan> actions;
};

struct ModelOptions {
    double min_sigma = 0.08;        // m: floor of each positional standard deviation
    double min_sigma_theta = 0.15;  // rad: floor of the heading's sigma
    // A Goto's recurrent arc as the robot drives it, a GoalCone (turn toward the goal,
    // then straight at it), instead of one ellipse along the segment, and the start
    // state as where the robot was left (start_offset, any heading); false: the thesis's
    // ellipse on every arc. Off by default: a robot standing still inside a cone, facing
    // its goal, is taken for driving it (the intention README). The goal statistics are
    // kept either way.
    bool goal_arcs = false;
    double start_offset = 0.2;       // m: how far off its start a drive may begin
    double goal_radius = 0.5;        // m: nearer the goal, direction and bearing say nothing
    double turn_limit = 0.6;         // rad: a heading further off the bearing is turning
    double max_cone_spread = 0.15;   // rad: runs spread wider seen from the goal (a detour): the ellipse
};

// The ON samples of a Goto seen from its goal g, those at least goal_radius from g:
// the direction from g to the robot, the heading's offset from the bearing to g while
// driving (within turn_limit), and how many samples turned instead. Empty for other
// primitives.
struct GoalStats {
    HeadingStats direction;
    HeadingStats drive;
    double turning = 0;
};

GoalStats merge(const GoalStats& a, const GoalStats& b);
// As merge_decaying(ArcStats): the old samples weigh as many as the new ones.
GoalStats merge_decaying(const GoalStats& old, const GoalStats& add);

// Per-state, per-execution counts and statistics before densities are made.
struct StateStats {
    ArcStats self;    // recurrent arc (k, k)
    ArcStats next;    // transition arc (k, k + 1) (OFF samples); unused for the end state
    double on = 0;    // |tau ON| summed over executions
    double off = 0;   // |tau OFF| + 1 per execution
    GoalStats goal;   // a Goto's ON samples seen from its goal
};

// A Goto's recurrent arc: the robot turns toward its goal g, then drives straight at it,
// from wherever it started. Coordinates along the axis from g toward the start (the mean
// direction of the samples seen from g) and across it:
//   along: uniform over [0, length] per metre (1 / 1 m whatever the length, so that a long
//          Goto is not out-scored by a chain of short ones lying on it), falling off as
//          N(0, start_offset^2) beyond either end;
//   across: N(0, min_sigma^2 + sigma_bearing^2 along^2), a cone with its apex at g, as
//          wide in angle as the starts were (a start off by d at L from g is d / L off
//          all the way), at least start_offset / length;
//   heading, measured from the bearing to g: (1 - w) WN(drive, widened by (min_sigma /
//          distance to g)^2, how well the bearing of a goal known to min_sigma is known)
//          + w / 2 pi; w is the share of turning samples within `radius` of the start,
//          0.01 further on.
struct GoalCone {
    Eigen::Vector2d goal = Eigen::Vector2d::Zero();
    Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // unit, from g toward the start
    double length = 1;                                // m, g to where the samples start
    double start_offset = 0.2, min_sigma = 0.08, sigma_bearing = 0.1;
    double radius = 0.5;
    double turning = 0;  // w
    WrappedNormal drive;

    double along(double x, double y) const;            // m from g along the axis
    double across_variance(double along_axis) const;  // of the across term at that along
    // Squared distances beyond the ends and across, each in its own sigma.
    double mahalanobis2(double x, double y) const;
    double log_position(double x, double y) const;
    double heading_density(double x, double y, double theta) const;
    // Equation 14 for the cone: its positional density 3 sigma across at (x, y)'s along.
    double psi(double x, double y) const;
};

// The arc densities ready for scoring.
struct Arc {
    Gaussian2 position;
    WrappedNormal heading;
    std::optional<GoalCone> cone;  // a Goto's recurrent arc (ModelOptions::goal_arcs)
    double a = 0;     // transition probability
    double psi = 0;   // equation 14 of the positional density (a cone's depends on the pose)
    double psi_at(double x, double y) const { return cone ? cone->psi(x, y) : psi; }
    double log_density(double x, double y, double theta) const
    {
        if (cone) {
            return cone->log_position(x, y) + std::log(cone->heading_density(x, y, theta));
        }
        return position.log_density(x, y) + std::log(heading.density(theta));
    }
};

// What a person answered to a program's offers, and the threshold it moved.
struct Answers {
    uint32_t accepts = 0, declines = 0;
    double offset = 0;            // log-odds added to min_posterior's
};

class ProgramModel {
public:
    // Builds lambda_p from executions of `primitives`, pooling all their statistics
    // exactly. Errors (one line, naming the execution, the sample or span and the value):
    // no primitives, no executions, a span count that differs from the primitive count,
    // a span that ends before it starts or before the previous one, a non-finite pose or
    // time, poses out of time order, an execution with no poses.
    static Expected<ProgramModel> build(const std::string& name, std::vector<msg::PrimitiveCall> primitives,
                                        const std::vector<Execution>& executions, const ModelOptions& options = {});

    // A model from stored statistics (store.hpp). Errors: a state count other than
    // primitives + 2, a non-finite or negative count or statistic (naming the state).
    static Expected<ProgramModel> from_stats(const std::string& name, std::vector<msg::PrimitiveCall> primitives,
                                             std::vector<StateStats> stats, std::size_t executions,
                                             const ModelOptions& options);

    // The same statistics with other density options (errors as for from_stats).
    Expected<ProgramModel> with_options(const ModelOptions& options) const
    {
        return from_stats(name_, primitives_, stats_, executions_, options);
    }

    // The online update of section 6.1.2: the statistics of `execution` are merged into
    // the model's with equations 11-13, n_old = n_new (older executions decay). On error
    // the model is unchanged.
    Expected<bool> update(const Execution& execution);

    const std::string& name() const { return name_; }
    const std::vector<msg::PrimitiveCall>& primitives() const { return primitives_; }
    std::size_t state_count() const { return stats_.size(); }   // N + 2
    std::size_t executions() const { return executions_; }
    const StateStats& stats(std::size_t state) const { return stats_[state]; }
    // Arc (k, k) and, for k <= N, arc (k, k + 1).
    const Arc& self_arc(std::size_t k) const { return self_[k]; }
    const Arc& next_arc(std::size_t k) const { return next_[k]; }
    const ModelOptions& options() const { return options_; }

    // The per-state statistics of one execution alone (what build pools and update
    // merges); errors as for build.
    static Expected<std::vector<StateStats>> execution_stats(const Execution& execution,
                                                             const std::vector<msg::PrimitiveCall>& primitives,
                                                             const ModelOptions& options, std::size_t index = 0);

private:
    void make_densities();
    std::optional<GoalCone> cone(std::size_t state) const;

    std::string name_;
    std::vector<msg::PrimitiveCall> primitives_;
    ModelOptions options_;
    std::vector<StateStats> stats_;
    std::vector<Arc> self_, next_;
    std::size_t executions_ = 0;
};

}  // namespace pbi::intention
