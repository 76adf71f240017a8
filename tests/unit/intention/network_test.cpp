// lambda_net and Figure 16, against a second implementation written here from the
// figure (log domain, arcs enumerated from the models' public accessors).
#include "intention/network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>
#include <array>
#include <random>

#include <pbi_idl/parameters.hpp>

namespace pbi::intention {
namespace {

// A program of straight drives through `points`, one Goto each, sampled every 0.2 s at
// 0.5 m/s with a little noise; `runs` executions.
ProgramModel straight_program(const std::string& name, std::vector<std::array<double, 2>> points, int runs,
                              uint64_t seed, const ModelOptions& options = {})
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 0.03);
    std::vector<msg::PrimitiveCall> calls;
    for (std::size_t i = 1; i < points.size(); ++i) {
        calls.push_back(msg::primitive_call("Goto", {msg::point_parameter("position", points[i][0], points[i][1])}));
    }
    std::vector<Execution> ex;
    for (int r = 0; r < runs; ++r) {
        Execution e;
        double t = 0;
        e.poses.push_back({t, points[0][0], points[0][1], 0});
        for (std::size_t i = 1; i < points.size(); ++i) {
            const double dx = points[i][0] - points[i - 1][0], dy = points[i][1] - points[i - 1][1];
            const double len = std::hypot(dx, dy), th = std::atan2(dy, dx);
            const int steps = std::max(1, static_cast<int>(len / 0.1));
            ActionSpan span{t + 0.1, 0};
            for (int s = 1; s <= steps; ++s) {
                t += 0.2;
                const double f = static_cast<double>(s) / steps;
                e.poses.push_back({t, points[i - 1][0] + f * dx + g(rng), points[i - 1][1] + f * dy + g(rng), th + g(rng)});
            }
            span.end = t;
            e.actions.push_back(span);
            t += 0.2;
            e.poses.push_back({t, points[i][0] + g(rng), points[i][1] + g(rng), th});
        }
        ex.push_back(e);
    }
    return *ProgramModel::build(name, calls, ex, options);
}

ModelOptions with_cones()
{
    ModelOptions o;
    o.goal_arcs = true;
    return o;
}

// Figure 16 again, in logs: delta_j = max over incoming arcs of delta_i + ln a_ij +
// ln b_ij(o); arcs out of s00 use ln(psi of the nearest arc, or the fixed level) plus
// ln(1 / (P + 1)) (the thesis) or ln(1 - alpha) and ln(alpha / P) (fixed mass); normalised
// by log-sum-exp. No epsilon (nothing underflows in logs): compared only where the linear
// tokens are far from underflow.
// Equation 15's distance, for a Goto's cone along and across (model.hpp).
double distance2(const Arc& arc, const Observation& o)
{
    return arc.cone ? arc.cone->mahalanobis2(o.x, o.y) : arc.position.mahalanobis2(o.x, o.y);
}

struct Reference {
    std::vector<const ProgramModel*> models;
    NetworkOptions options;
    std::optional<double> level;
    std::vector<double> logd;  // network order: s00, then each program's states
    explicit Reference(std::vector<const ProgramModel*> m, NetworkOptions o = {}, std::optional<double> l = {})
        : models(std::move(m)), options(o), level(l)
    {
        std::size_t n = 1;
        for (auto* p : models) {
            n += p->state_count();
        }
        logd.assign(n, -std::numeric_limits<double>::infinity());
        logd[0] = 0;
    }
    void step(const Observation& o)
    {
        const double ninf = -std::numeric_limits<double>::infinity();
        std::vector<double> next(logd.size(), ninf);
        double best_r2 = std::numeric_limits<double>::infinity(), psi = 0;
        std::size_t off = 1;
        for (auto* p : models) {
            for (std::size_t k = 0; k < p->state_count(); ++k) {
                const std::size_t i = off + k;
                auto consider = [&](const Arc& arc, std::size_t j) {
                    const double r2 = distance2(arc, o);
                    if (r2 < best_r2) {
                        best_r2 = r2;
                        psi = arc.psi_at(o.x, o.y);
                    }
                    const double v = logd[i] + std::log(arc.a) + arc.log_density(o.x, o.y, o.theta);
                    next[j] = std::max(next[j], v);
                };
                consider(p->self_arc(k), i);
                if (k + 1 < p->state_count()) {
                    consider(p->next_arc(k), i + 1);
                }
            }
            off += p->state_count();
        }
        const double e = level ? *level : std::log(psi);
        const double P = static_cast<double>(models.size());
        const bool thesis = options.garbage == Garbage::kThesis;
        next[0] = std::max(next[0], logd[0] + e + std::log(thesis ? 1 / (P + 1) : 1 - options.alpha));
        const double g = logd[0] + e + std::log(thesis ? 1 / (P + 1) : options.alpha / P);
        off = 1;
        for (auto* p : models) {
            next[off] = std::max(next[off], g);
            off += p->state_count();
        }
        double mx = ninf;
        for (double v : next) {
            mx = std::max(mx, v);
        }
        double sum = 0;
        for (double v : next) {
            sum += std::exp(v - mx);
        }
        for (auto& v : next) {
            v -= mx + std::log(sum);
        }
        logd = next;
    }
};

class IntentionNetworkTest : public ::testing::Test {
protected:
    ProgramModel a = straight_program("a", {{0, 0}, {3, 0}, {3, 2}}, 3, 1);
    ProgramModel b = straight_program("b", {{0, 0}, {0, -3}, {-2, -3}}, 3, 2);
    // The same with each Goto's arc a cone to its goal (ModelOptions::goal_arcs).
    ProgramModel a_cone = straight_program("a", {{0, 0}, {3, 0}, {3, 2}}, 3, 1, with_cones());
    ProgramModel b_cone = straight_program("b", {{0, 0}, {0, -3}, {-2, -3}}, 3, 2, with_cones());
};

TEST_F(IntentionNetworkTest, LabelsAndLayout)
{
    Network net({&a, &b});
    ASSERT_EQ(net.state_count(), 1u + 4 + 4);
    EXPECT_EQ(net.labels()[0], "s00");
    EXPECT_EQ(net.labels()[1], "a/0");
    EXPECT_EQ(net.labels()[4], "a/3");
    EXPECT_EQ(net.labels()[5], "b/0");
    EXPECT_EQ(net.program_of(0), -1);
    EXPECT_EQ(net.program_of(6), 1);
    EXPECT_EQ(net.index_in_program(6), 1u);
    EXPECT_EQ(net.program_offset(1), 5u);
    EXPECT_EQ(net.best(), 0u);
    EXPECT_EQ(net.tokens()[0], 1.0);
}

class IntentionNetworkForms : public IntentionNetworkTest,
                              public ::testing::WithParamInterface<std::tuple<Garbage, bool, bool>> {};

TEST_P(IntentionNetworkForms, AgreesWithALogDomainReimplementation)
{
    NetworkOptions options;
    options.garbage = std::get<0>(GetParam());
    options.alpha = 0.05;
    const std::optional<double> level = std::get<1>(GetParam()) ? std::optional<double>(-1.5) : std::nullopt;
    const bool cones = std::get<2>(GetParam());
    const std::vector<const ProgramModel*> models = cones ? std::vector<const ProgramModel*>{&a_cone, &b_cone}
                                                          : std::vector<const ProgramModel*>{&a, &b};
    ASSERT_EQ(models[0]->self_arc(1).cone.has_value(), cones);
    Network net(models, options);
    net.set_garbage_level(level);
    Reference ref(models, options, level);
    // Drive program a's path, then wander, then program b's.
    std::vector<Observation> obs;
    for (double x = 0; x <= 3; x += 0.1) {
        obs.push_back({0, x, 0.02, 0.0});
    }
    for (double y = 0; y <= 2; y += 0.1) {
        obs.push_back({0, 3.0, y, 1.57});
    }
    for (int i = 0; i < 10; ++i) {
        obs.push_back({0, 2.0 - 0.2 * i, 1.0 - 0.1 * i, 3.5});
    }
    for (const auto& o : obs) {
        net.step(o);
        ref.step(o);
        double sum = 0;
        std::size_t ref_best = 0;
        for (std::size_t i = 0; i < net.state_count(); ++i) {
            sum += net.tokens()[i];
            if (ref.logd[i] > -500) {
                EXPECT_NEAR(std::log(net.tokens()[i]), ref.logd[i], 1e-6 * std::max(1.0, std::abs(ref.logd[i])));
            } else if (!std::isfinite(ref.logd[i])) {
                EXPECT_EQ(net.tokens()[i], 0.0) << "unreached state " << i;
            }
            if (ref.logd[i] > ref.logd[ref_best]) {
                ref_best = i;
            }
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
        EXPECT_EQ(net.best(), ref_best);
    }
}

INSTANTIATE_TEST_SUITE_P(GarbageForms, IntentionNetworkForms,
                         ::testing::Combine(::testing::Values(Garbage::kThesis, Garbage::kFixedMass), ::testing::Bool(),
                                            ::testing::Bool()));

TEST_F(IntentionNetworkTest, MaxLogArcIsTheBestArcOfAll)
{
    for (const bool cones : {false, true}) {
        const std::vector<const ProgramModel*> models = cones ? std::vector<const ProgramModel*>{&a_cone, &b_cone}
                                                              : std::vector<const ProgramModel*>{&a, &b};
        Network net(models);
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> ux(-1, 4), uy(-4, 3), ut(-3.14, 3.14);
        for (int i = 0; i < 200; ++i) {
            const Observation o{0, ux(rng), uy(rng), ut(rng)};
            double best = -std::numeric_limits<double>::infinity();
            for (const ProgramModel* m : models) {
                for (std::size_t k = 0; k < m->state_count(); ++k) {
                    for (const Arc* arc : {&m->self_arc(k), k + 1 < m->state_count() ? &m->next_arc(k) : nullptr}) {
                        if (arc) {
                            best = std::max(best, std::log(arc->a) + arc->log_density(o.x, o.y, o.theta));
                        }
                    }
                }
            }
            if (best > -700) {
                EXPECT_NEAR(net.max_log_arc(o), best, 1e-9 * std::max(1.0, std::abs(best)))
                    << (cones ? "cones " : "") << o.x << " " << o.y << " " << o.theta;
            }
        }
    }
    EXPECT_EQ(Network().max_log_arc({0, 1, 1, 0}), -std::numeric_limits<double>::infinity());
}

TEST_F(IntentionNetworkTest, FixedMassKeepsGarbageAsStrongWhateverTheLibrary)
{
    // Far from every arc, s00's share after a step does not depend on how many programs
    // there are with the fixed mass; with the thesis's 1 / (P + 1) it is the same as each
    // start state's.
    NetworkOptions fixed;
    fixed.alpha = 0.02;
    NetworkOptions thesis;
    thesis.garbage = Garbage::kThesis;
    for (const auto& [options, expect] : {std::pair{fixed, 0.98 / (0.98 + 0.02)}, std::pair{thesis, 1.0 / 3}}) {
        Network net({&a, &b}, options);
        net.step({0, 50, 50, 0});
        EXPECT_NEAR(net.tokens()[0], expect, 1e-12);
        EXPECT_NEAR(net.tokens()[1] + net.tokens()[5], 1 - expect, 1e-12);
    }
}

TEST_F(IntentionNetworkTest, FollowsProgramsAndFallsBackToGarbage)
{
    Network net({&a, &b});
    auto program_after = [&](std::vector<Observation> obs) {
        net.reset();
        for (const auto& o : obs) {
            net.step(o);
        }
        const int p = net.program_of(net.best());
        return p < 0 ? std::string("s00") : net.program_name(static_cast<std::size_t>(p));
    };
    std::vector<Observation> along_a, along_b, far;
    for (double x = 0; x <= 2; x += 0.1) {
        along_a.push_back({0, x, 0.0, 0.0});
        along_b.push_back({0, 0.0, -1.5 * x, -1.5708});
        far.push_back({0, 10 + x, 10, 0.0});
    }
    EXPECT_EQ(program_after(along_a), "a");
    EXPECT_EQ(net.index_in_program(net.best()), 1u);
    EXPECT_EQ(program_after(along_b), "b");
    EXPECT_EQ(program_after(far), "s00");
    // Along a's path but against its heading: the heading density rejects it.
    std::vector<Observation> backwards;
    for (double x = 2; x >= 0.5; x -= 0.1) {
        backwards.push_back({0, x, 0.0, 3.14159});
    }
    EXPECT_EQ(program_after(backwards), "s00");
}

TEST_F(IntentionNetworkTest, GarbageUsesThePsiOfTheNearestArc)
{
    NetworkOptions thesis;
    thesis.garbage = Garbage::kThesis;
    Network net({&a, &b}, thesis);
    const Observation o{0, 3.0, 1.0, 1.57};
    net.step(o);
    double best = std::numeric_limits<double>::infinity(), psi = 0;
    for (const ProgramModel* m : {&a, &b}) {
        for (std::size_t k = 0; k < m->state_count(); ++k) {
            for (const Arc* arc : {&m->self_arc(k), k + 1 < m->state_count() ? &m->next_arc(k) : nullptr}) {
                if (arc && distance2(*arc, o) < best) {
                    best = distance2(*arc, o);
                    psi = arc->psi_at(o.x, o.y);
                }
            }
        }
    }
    EXPECT_DOUBLE_EQ(net.garbage_psi(), psi);
    EXPECT_NEAR(net.nearest_distance(), std::sqrt(best), 1e-12);
    // s00's token after one step from (1, 0, ...): psi / 3 before normalisation, the
    // same value entering both start states.
    EXPECT_DOUBLE_EQ(net.tokens()[1], net.tokens()[0]);
    EXPECT_DOUBLE_EQ(net.tokens()[5], net.tokens()[0]);
}

TEST_F(IntentionNetworkTest, UnderflowBecomesEpsilon)
{
    Network net({&a});
    for (double x = 0; x <= 2; x += 0.1) {
        net.step({0, x, 0.0, 0.0});
    }
    net.step({0, 1e4, 1e4, 0.0});  // every b underflows to 0
    for (std::size_t i = 1; i < net.state_count(); ++i) {
        EXPECT_GT(net.tokens()[i], 0.0) << i;
    }
    EXPECT_EQ(net.best(), 0u);
}

TEST(IntentionNetwork, EmptyNetworkIsAlwaysGarbage)
{
    Network net;
    net.step({0, 1, 2, 3});
    EXPECT_EQ(net.state_count(), 1u);
    EXPECT_EQ(net.best(), 0u);
    EXPECT_EQ(net.tokens()[0], 1.0);
}

}  // namespace
}  // namespace pbi::intention
