// lambda_p from executions: which observation goes to which arc, equation 10, the
// online update, and the errors for bad executions.
#include "intention/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <pbi_idl/parameters.hpp>

namespace pbi::intention {
namespace {

std::vector<msg::PrimitiveCall> two_gotos()
{
    return {msg::primitive_call("Goto", {msg::point_parameter("position", 4, 0)}),
            msg::primitive_call("Goto", {msg::point_parameter("position", 4, 3)})};
}

// Samples at t = 0..9 s; action 0 runs over [1, 4], action 1 over [6, 8].
Execution hand_execution(double dx = 0)
{
    Execution e;
    for (int t = 0; t <= 9; ++t) {
        double x = 0, y = 0;
        if (t >= 1 && t <= 4) {
            x = t;  // driving along x
        } else if (t == 5) {
            x = 4;
        } else if (t >= 6) {
            x = 4;
            y = std::min(t - 5, 3);
        }
        e.poses.push_back({static_cast<double>(t), x + dx, y, t >= 6 ? 1.5707963 : 0.0});
    }
    e.actions = {{1, 4}, {6, 8}};
    return e;
}

TEST(IntentionProgramModel, ObservationsGoToTheirArcsAndEquation10)
{
    auto m = ProgramModel::build("p", two_gotos(), {hand_execution()});
    ASSERT_TRUE(m) << m.error().message();
    ASSERT_EQ(m->state_count(), 4u);
    // state 0: t = 0 (before the first action); state 1: t = 1..4 ON, t = 5 OFF;
    // state 2: t = 6..8 ON, t = 9 OFF (after the last action, also the end state's).
    EXPECT_EQ(m->stats(0).on, 1);
    EXPECT_EQ(m->stats(0).off, 1);  // no OFF sample + one transition
    EXPECT_EQ(m->stats(1).on, 4);
    EXPECT_EQ(m->stats(1).off, 2);
    EXPECT_EQ(m->stats(2).on, 3);
    EXPECT_EQ(m->stats(2).off, 2);
    EXPECT_EQ(m->stats(3).on, 1);
    EXPECT_DOUBLE_EQ(m->self_arc(1).a, 4.0 / 6);
    EXPECT_DOUBLE_EQ(m->next_arc(1).a, 2.0 / 6);
    EXPECT_DOUBLE_EQ(m->self_arc(2).a, 3.0 / 5);
    EXPECT_DOUBLE_EQ(m->self_arc(0).a, 0.5);
    EXPECT_DOUBLE_EQ(m->self_arc(3).a, 1.0);
    // Action 0's arc: x = 1..4 at y = 0: mean 2.5, variance 5/3 (n - 1).
    EXPECT_DOUBLE_EQ(m->stats(1).self.position.mean.x(), 2.5);
    EXPECT_NEAR(m->stats(1).self.position.cov(0, 0), 5.0 / 3, 1e-12);
    EXPECT_NEAR(m->self_arc(1).position.covariance()(0, 0), 5.0 / 3, 1e-12);
    // Its transition arc has one OFF sample: it takes action 1's observations.
    EXPECT_EQ(m->stats(1).next.position.n, 1);
    EXPECT_NEAR(m->next_arc(1).position.mean().y(), 2.0, 1e-12);
    // Headings: action 1 points along +y.
    EXPECT_NEAR(m->self_arc(2).heading.mu(), 1.5707963, 1e-6);
}

TEST(IntentionProgramModel, BuildPoolsExecutionsExactly)
{
    auto one = ProgramModel::execution_stats(hand_execution(0), two_gotos(), {});
    auto two = ProgramModel::execution_stats(hand_execution(1), two_gotos(), {});
    ASSERT_TRUE(one && two);
    auto m = ProgramModel::build("p", two_gotos(), {hand_execution(0), hand_execution(1)});
    ASSERT_TRUE(m);
    // Action 0 of both: x = 1..4 and 2..5, y = 0: mean 3, variance of {1,2,3,4,2,3,4,5} = 12/7.
    EXPECT_DOUBLE_EQ(m->stats(1).self.position.mean.x(), 3);
    EXPECT_NEAR(m->stats(1).self.position.cov(0, 0), 12.0 / 7, 1e-12);
    EXPECT_EQ(m->stats(1).on, 8);
    EXPECT_EQ(m->executions(), 2u);
}

// Goto 0 of hand_execution drives x = 1..4 along y = 0 at heading 0 to its goal (4, 0).
TEST(IntentionProgramModel, AGotoIsAConeToItsGoalWorkedByHand)
{
    ModelOptions cones;
    cones.goal_arcs = true;
    auto m = ProgramModel::build("p", two_gotos(), {hand_execution()}, cones);
    ASSERT_TRUE(m) << m.error().message();
    // Seen from the goal, x = 1, 2, 3 (x = 4 is within goal_radius 0.5): all at direction pi,
    // all heading straight at it.
    const GoalStats& g = m->stats(1).goal;
    EXPECT_EQ(g.direction.n, 3);
    EXPECT_NEAR(g.direction.mean_cos, -1, 1e-12);
    EXPECT_EQ(g.drive.n, 3);
    EXPECT_NEAR(g.drive.mean_cos, 1, 1e-12);
    EXPECT_EQ(g.turning, 0);
    EXPECT_EQ(m->stats(0).goal.direction.n, 0);  // the start state has none
    ASSERT_TRUE(m->self_arc(1).cone);
    const GoalCone& c = *m->self_arc(1).cone;
    EXPECT_NEAR(c.axis.x(), -1, 1e-12);
    // Along: mean 1.5 from the goal, variance 5/3: the uniform ends at 1.5 + sqrt(3 * 5/3).
    const double length = 1.5 + std::sqrt(5.0);
    EXPECT_NEAR(c.length, length, 1e-12);
    // No spread in direction: the floor start_offset / length.
    const double sb = 0.2 / length;
    EXPECT_NEAR(c.sigma_bearing, sb, 1e-12);
    EXPECT_NEAR(c.turning, 1.0 / 5, 1e-12);  // (0 + 1) / (0 + 3 + 2)

    // The wrapped normal of the heading's offset, k = -1..1, its variance widened by
    // (0.08 / distance to the goal)^2; w = 0.01 away from the start.
    const auto heading = [](double d, double rho) {
        const double v = 0.0225 + std::pow(0.08 / rho, 2);
        double wn = 0;
        for (int k = -1; k <= 1; ++k) {
            wn += std::exp(-std::pow(d + 2 * M_PI * k, 2) / (2 * v)) / std::sqrt(2 * M_PI * v);
        }
        return 0.99 * wn + 0.01 / (2 * M_PI);
    };
    // At (2, 0.1) heading 0.05: along 2, across -0.1; bearing to the goal atan2(-0.1, 2).
    const double s2 = 0.08 * 0.08 + sb * sb * 4;
    const double log_pos = -0.5 * std::log(2 * M_PI * s2) - 0.5 * 0.01 / s2;
    EXPECT_NEAR(m->self_arc(1).log_density(2, 0.1, 0.05),
                log_pos + std::log(heading(0.05 - std::atan2(-0.1, 2.0), std::hypot(2, 0.1))), 1e-9);
    // 0.3 m beyond the goal, on the axis, facing away from it: the along term falls off
    // with start_offset; the bearing (pi) is known to 0.08 / 0.3 only.
    EXPECT_NEAR(m->self_arc(1).log_density(4.3, 0, 2.0),
                -0.5 * std::log(2 * M_PI * (0.0064 + sb * sb * 0.09)) - 0.5 * (0.3 / 0.2) * (0.3 / 0.2) +
                    std::log(heading(2.0 - M_PI, 0.3)),
                1e-9);
    // Where the Goto starts (within goal_radius of the far end) it may be turning: w = 1/5.
    const double at_start = m->self_arc(1).log_density(0.5, 0, -2.0) - m->self_arc(1).cone->log_position(0.5, 0);
    EXPECT_NEAR(std::exp(at_start), (heading(-2.0, 3.5) - 0.01 / (2 * M_PI)) / 0.99 * 0.8 + 0.2 / (2 * M_PI), 1e-9);
    // The thesis's ellipse when goal arcs are off (the default).
    auto e = ProgramModel::build("p", two_gotos(), {hand_execution()});
    ASSERT_TRUE(e);
    EXPECT_FALSE(e->self_arc(1).cone);
    EXPECT_NEAR(e->self_arc(1).log_density(2, 0.1, 0.05),
                e->self_arc(1).position.log_density(2, 0.1) + std::log(e->self_arc(1).heading.density(0.05)), 1e-12);
}

TEST(IntentionProgramModel, AGotoWhoseRunsCameFromAllOverKeepsItsEllipse)
{
    // A second run reaches (4, 0) from below, x = 4, y = -3..-1: seen from the goal the runs
    // spread over a quarter turn, more than max_cone_spread (0.15 rad).
    Execution below = hand_execution();
    for (auto& o : below.poses) {
        if (o.t >= 1 && o.t <= 4) {
            o.x = 4;
            o.y = o.t - 4;
            o.theta = 1.5707963;
        }
    }
    ModelOptions cones;
    cones.goal_arcs = true;
    auto m = ProgramModel::build("p", two_gotos(), {hand_execution(), below}, cones);
    ASSERT_TRUE(m) << m.error().message();
    EXPECT_GT(std::sqrt(m->stats(1).goal.direction.sigma2()), 0.15);
    EXPECT_FALSE(m->self_arc(1).cone);
    cones.max_cone_spread = 3;
    auto wide = ProgramModel::build("p", two_gotos(), {hand_execution(), below}, cones);
    ASSERT_TRUE(wide);
    EXPECT_TRUE(wide->self_arc(1).cone);
}

TEST(IntentionProgramModel, UpdateMergesWithOldWeighingLikeNew)
{
    auto m = ProgramModel::build("p", two_gotos(), {hand_execution(0), hand_execution(0), hand_execution(0)});
    ASSERT_TRUE(m);
    auto r = m->update(hand_execution(2));
    ASSERT_TRUE(r) << r.error().message();
    // n_old := n_new = 4: the mean of action 0 moves half way, from 2.5 to 3.5.
    EXPECT_NEAR(m->stats(1).self.position.mean.x(), 3.5, 1e-12);
    EXPECT_EQ(m->executions(), 4u);
    // Counts decay too: a_11 stays 4 / 6 since every execution has the same counts.
    EXPECT_NEAR(m->self_arc(1).a, 4.0 / 6, 1e-12);
}

TEST(IntentionProgramModel, ZeroLengthActionGetsTheNearestSample)
{
    Execution e = hand_execution();
    std::vector<msg::PrimitiveCall> calls = two_gotos();
    calls.insert(calls.begin() + 1, msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")}));
    e.actions = {{1, 4}, {4.6, 4.6}, {6, 8}};  // the vacuum switched between samples
    auto m = ProgramModel::build("p", calls, {e});
    ASSERT_TRUE(m) << m.error().message();
    EXPECT_EQ(m->stats(2).on, 1);
    EXPECT_DOUBLE_EQ(m->stats(2).self.position.mean.x(), 4);  // the sample at t = 5
}

TEST(IntentionProgramModel, BadExecutionsAreRefusedWithTheirReason)
{
    auto expect_error = [](const Execution& e, const std::string& text) {
        auto m = ProgramModel::build("p", two_gotos(), {hand_execution(), e});
        ASSERT_FALSE(m);
        EXPECT_EQ(m.error().message(), text);
    };
    Execution e = hand_execution();
    e.actions.pop_back();
    expect_error(e, "program 'p': execution 1: 1 action spans for a program of 2 primitives");
    e = hand_execution();
    e.actions[1] = {8, 6};
    expect_error(e, "program 'p': execution 1: action 1 ends at 6 s before it starts at 8 s");
    e = hand_execution();
    e.actions[1] = {3, 8};
    expect_error(e, "program 'p': execution 1: action 1 starts at 3 s before action 0 ends at 4 s");
    e = hand_execution();
    e.poses[3].x = std::numeric_limits<double>::quiet_NaN();
    expect_error(e, "program 'p': execution 1: observation 3 is not finite (t 3, x nan, y 0, theta 0)");
    e = hand_execution();
    e.poses[5].t = 1;
    expect_error(e, "program 'p': execution 1: observation 5 at 1 s comes after one at 4 s");
    e = hand_execution();
    e.poses.clear();
    expect_error(e, "program 'p': execution 1: no observations");
    EXPECT_EQ(ProgramModel::build("p", {}, {hand_execution()}).error().message(), "program 'p': no primitives to model");
    EXPECT_EQ(ProgramModel::build("p", two_gotos(), {}).error().message(),
              "program 'p': no executions to build its model from");

    // A failed update leaves the model as it was.
    auto m = ProgramModel::build("p", two_gotos(), {hand_execution()});
    ASSERT_TRUE(m);
    const double before = m->stats(1).self.position.mean.x();
    Execution bad = hand_execution(5);
    bad.actions.pop_back();
    EXPECT_FALSE(m->update(bad));
    EXPECT_EQ(m->stats(1).self.position.mean.x(), before);
    EXPECT_EQ(m->executions(), 1u);
}

}  // namespace
}  // namespace pbi::intention
