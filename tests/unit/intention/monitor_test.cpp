// intention::Monitor as pbi-interpret uses it: programs executed in the simulated lab
// build their models, then the user drives the first part of one by hand and gets it
// suggested; declines, running programs, downsampling and bad input.
#include "intention/monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <utility>
#include <stdexcept>

#include "intention/simulate.hpp"
#include "seam_feed.hpp"

namespace pbi::intention {
namespace {

using namespace seam_feed;

struct Feed {
    std::size_t ticks = 0;
    std::vector<Suggestion> suggestions;
    std::vector<std::size_t> at;  // tick of each suggestion
    std::vector<std::string> best;
};

Feed feed(Monitor& m, const std::vector<Observation>& poses)
{
    Feed f;
    for (const auto& o : poses) {
        if (auto t = m.observe(o)) {
            ++f.ticks;
            f.best.push_back(t->trellis.best_label);
            EXPECT_EQ(t->trellis.log_scores.size(), t->trellis.labels->size());
            if (t->suggestion) {
                f.suggestions.push_back(*t->suggestion);
                f.at.push_back(f.ticks);
            }
        }
    }
    return f;
}

class IntentionMonitorTest : public ::testing::Test {
protected:
    MonitorConfig config;  // set before the first use of mon()
    std::unique_ptr<Monitor> owned;
    Monitor& mon()
    {
        if (!owned) {
            owned = std::make_unique<Monitor>(config);
        }
        return *owned;
    }
    double clock = 0;

    // The user runs `name` as a program: start, poses, end with the spans only (the
    // monitor uses the poses it saw).
    Feed execute(const std::string& name, const std::vector<msg::PrimitiveCall>& calls, uint64_t seed)
    {
        const Execution e = run50(calls, seed, clock);
        EXPECT_TRUE(mon().program_started(name, clock));
        Feed f = feed(mon(), e.poses);
        Execution spans;
        spans.actions = e.actions;
        auto r = mon().program_ended(name, spans);
        EXPECT_TRUE(r) << (r ? "" : r.error().message());
        clock = e.poses.back().t + 1;
        return f;
    }

    void train()
    {
        mon().set_library({{"tour", tour()}, {"corner", corner()}});
        for (uint64_t s = 1; s <= 2; ++s) {
            for (const auto& x : execute("tour", tour(), s).suggestions) {
                std::printf("while tour ran: %s state %u confidence %.2f\n", x.program.c_str(), x.state, x.confidence);
            }
            for (const auto& x : execute("corner", corner(), 10 + s).suggestions) {
                std::printf("while corner ran: %s state %u confidence %.2f\n", x.program.c_str(), x.state, x.confidence);
            }
        }
    }

    // The user drives by hand (no program started).
    Feed drive(const std::vector<msg::PrimitiveCall>& calls, uint64_t seed)
    {
        const Execution e = run50(calls, seed, clock);
        Feed f = feed(mon(), e.poses);
        clock = e.poses.back().t + 1;
        return f;
    }
};

TEST_F(IntentionMonitorTest, BuildsModelsFromExecutionsAndDownsamplesTo5Hz)
{
    mon().set_library({{"tour", tour()}, {"corner", corner()}});
    EXPECT_EQ(mon().network().state_count(), 1u);
    const Execution e = run50(tour(), 1, 0);
    ASSERT_TRUE(mon().program_started("tour", 0));
    EXPECT_TRUE(mon().running("tour"));
    const Feed f = feed(mon(), e.poses);
    const double seconds = e.poses.back().t - e.poses.front().t;
    EXPECT_NEAR(static_cast<double>(f.ticks), seconds * 5, 2);
    EXPECT_TRUE(f.suggestions.empty());
    Execution spans;
    spans.actions = e.actions;
    ASSERT_TRUE(mon().program_ended("tour", spans));
    EXPECT_FALSE(mon().running("tour"));
    ASSERT_NE(mon().model("tour"), nullptr);
    EXPECT_EQ(mon().model("tour")->state_count(), 5u);
    EXPECT_EQ(mon().model("corner"), nullptr);
    EXPECT_EQ(mon().network().labels(),
              (std::vector<std::string>{"s00", "tour/0", "tour/1", "tour/2", "tour/3", "tour/4"}));
    // Its Goto(T1) arc holds about the 5 Hz samples of that primitive, not the 50 Hz ones.
    const double on = mon().model("tour")->stats(1).on;
    EXPECT_NEAR(on, (e.actions[0].end - e.actions[0].start) * 5, 3);
    // A second execution updates the model.
    (void)mon().program_started("tour", 1000);
    (void)mon().program_ended("tour", run50(tour(), 2, 1000));
    EXPECT_EQ(mon().model("tour")->executions(), 2u);
}

TEST_F(IntentionMonitorTest, SuggestsTheProgramTheUserStartsByHand)
{
    train();
    // Driving the first two Gotos of "tour" by hand.
    const Feed f = drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 77);
    ASSERT_FALSE(f.suggestions.empty());
    const Suggestion& s = f.suggestions.front();
    EXPECT_EQ(s.program, "tour");
    EXPECT_EQ(s.id.rfind("tour#", 0), 0u);
    EXPECT_GE(s.state, 1u);  // min_state: not before the first primitive is done
    EXPECT_GE(s.confidence, 0.5);
    EXPECT_LE(s.confidence, 1.0);
    ASSERT_EQ(s.remaining.size(), 3u - s.state);
    EXPECT_EQ(s.remaining.back(), tour().back());
    // Issued again with the same id only as the matched primitive advances (a pause in
    // s00 longer than min_steps, as at T1 where the robot turns on the spot, starts a new
    // episode with a new id).
    for (std::size_t i = 1; i < f.suggestions.size(); ++i) {
        if (f.suggestions[i].id == f.suggestions[i - 1].id) {
            EXPECT_GT(f.suggestions[i].state, f.suggestions[i - 1].state);
        } else {
            EXPECT_GE(f.at[i] - f.at[i - 1], 10u);
        }
    }
    // On Goto(T2) by the end, or already on Goto(T3), whose path starts where the robot stops.
    EXPECT_GE(f.suggestions.back().state, 1u);
    std::printf("first suggestion after %zu ticks (%.1f s)\n", f.at.front(), f.at.front() * 0.2);
    std::string line;
    for (std::size_t i = 0; i < f.best.size(); ++i) {
        line += f.best[i] + " ";
        for (std::size_t k = 0; k < f.at.size(); ++k) {
            if (f.at[k] == i + 1) {
                line += "[" + f.suggestions[k].id + "] ";
            }
        }
    }
    std::printf("best states: %s\n", line.c_str());
    for (const auto& x : f.suggestions) {
        EXPECT_NE(x.program, "corner");
    }
}

TEST_F(IntentionMonitorTest, MinStateZeroSuggestsEarlierAndResetForgets)
{
    config.min_state = 0;
    train();
    Feed f = drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 77);
    ASSERT_FALSE(f.suggestions.empty());
    EXPECT_EQ(f.suggestions.front().program, "tour");
    EXPECT_EQ(f.suggestions.front().state, 0u);
    EXPECT_EQ(f.suggestions.front().remaining.size(), 3u);
    // After reset_recognition the tokens are back at s00.
    mon().reset_recognition();
    auto t = mon().observe({clock + 1, 0, 0, 0});
    ASSERT_TRUE(t);
    EXPECT_FALSE(t->suggestion);
    EXPECT_EQ(mon().network().steps(), 1u);
}

TEST_F(IntentionMonitorTest, NoSuggestionOfTheProgramThatRuns)
{
    train();
    const Feed f = execute("tour", tour(), 5);
    for (const auto& s : f.suggestions) {
        EXPECT_NE(s.program, "tour");
    }
}

TEST_F(IntentionMonitorTest, DeclineSuppressesUntilTheUserDoesSomethingElse)
{
    train();
    const Execution e = run50({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 78, clock);
    std::size_t i = 0;
    std::optional<Suggestion> first;
    for (; i < e.poses.size() && !first; ++i) {
        if (auto t = mon().observe(e.poses[i])) {
            first = t->suggestion;
        }
    }
    ASSERT_TRUE(first);
    mon().decline(first->id);
    // The rest of the drive: no suggestion of "tour" although it stays the most likely.
    std::vector<Observation> rest(e.poses.begin() + static_cast<long>(i), e.poses.end());
    Feed f = feed(mon(), rest);
    EXPECT_TRUE(f.suggestions.empty());
    EXPECT_EQ(f.best.back().rfind("tour/", 0), 0u);
    // The user does something else: the next drive along it is suggested again, new id.
    mon().user_activity();
    clock = e.poses.back().t + 1;
    f = drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 79);
    ASSERT_FALSE(f.suggestions.empty());
    EXPECT_EQ(f.suggestions.front().program, "tour");
    EXPECT_NE(f.suggestions.front().id, first->id);
}

TEST_F(IntentionMonitorTest, NothingIsOfferedWhileAProgramIsTaught)
{
    train();
    mon().set_teaching(true);
    EXPECT_TRUE(drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 77).suggestions.empty());
    mon().set_teaching(false);
    mon().reset_recognition();
    EXPECT_FALSE(drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 77).suggestions.empty());
}

TEST_F(IntentionMonitorTest, DeclinesRaiseAProgramsThresholdWithinItsBound)
{
    train();
    EXPECT_DOUBLE_EQ(mon().threshold("tour"), 0.8);
    const auto first_offer = [&](uint64_t seed) {
        mon().reset_recognition();
        const Feed f = drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, seed);
        return f.suggestions.empty() ? std::optional<std::pair<std::string, std::size_t>>()
                                     : std::make_pair(f.suggestions.front().id, f.at.front());
    };
    const auto before = first_offer(77);
    ASSERT_TRUE(before);
    mon().decline(before->first);
    // Hand-computed: logistic(logit(0.8) + 0.7).
    EXPECT_NEAR(mon().threshold("tour"), 0.8895639090016371, 1e-12);
    EXPECT_EQ(mon().hold_ticks("tour"), 15);  // 10 * (1 + 0.5)
    EXPECT_EQ(mon().answers().at("tour").declines, 1u);
    for (int i = 0; i < 4; ++i) {
        mon().user_activity();
        if (const auto again = first_offer(77)) {
            mon().decline(again->first);
        }
    }
    // Each later drive is declined while it is still offered (it may stop being offered).
    const uint32_t d = mon().answers().at("tour").declines;
    ASSERT_GE(d, 2u);
    const double logit = std::log(0.8 / 0.2) + std::min(0.7 * d, 2.8);
    EXPECT_NEAR(mon().threshold("tour"), 1 / (1 + std::exp(-logit)), 1e-12);
    EXPECT_EQ(mon().hold_ticks("tour"), static_cast<int>(std::lround(10 * (1 + 0.5 * std::min(0.7 * d, 2.8) / 0.7))));
    mon().user_activity();
    const auto after = first_offer(77);
    // The same drive is offered later, or not at all.
    EXPECT_TRUE(!after || after->second > before->second) << before->second << " then " << (after ? after->second : 0);
    // Accepts lower it again: the log-odds go back by 0.7 each.
    if (after) {
        mon().accept(after->first, "tour");
        EXPECT_EQ(mon().answers().at("tour").accepts, 1u);
        EXPECT_LT(mon().threshold("tour"), 0.9850251398889842);
    }
    Answers restored{2, 9, 100};  // an offset beyond the bound is clamped
    mon().restore_answers("corner", restored);
    EXPECT_NEAR(mon().threshold("corner"), 0.9850251398889842, 1e-12);
}

TEST_F(IntentionMonitorTest, TwoProgramsOnOnePathAreOfferedAsCandidates)
{
    // "tour" and "again" are the same primitives, trained on the same runs: nothing can
    // tell them apart, so the offer names both and the person picks.
    mon().set_library({{"tour", tour()}, {"again", tour()}});
    for (uint64_t s = 1; s <= 2; ++s) {
        for (const char* name : {"tour", "again"}) {
            const Execution e = run50(tour(), s, clock);
            ASSERT_TRUE(mon().program_started(name, clock));
            feed(mon(), e.poses);
            Execution spans;
            spans.actions = e.actions;
            ASSERT_TRUE(mon().program_ended(name, spans));
            clock = e.poses.back().t + 1;
        }
    }
    const Feed f = drive({goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}, 77);
    ASSERT_FALSE(f.suggestions.empty());
    const Suggestion& s = f.suggestions.front();
    ASSERT_EQ(s.candidates.size(), 2u);
    EXPECT_NE(s.candidates[0].program, s.candidates[1].program);
    EXPECT_GE(s.candidates[0].confidence, s.candidates[1].confidence);
    EXPECT_GT(s.candidates[1].confidence, 0.1);  // a real contender, not a remainder
    EXPECT_EQ(s.program, s.candidates[0].program);
    for (const auto& c : s.candidates) {
        ASSERT_FALSE(c.remaining.empty());
        EXPECT_EQ(c.remaining.back(), tour().back());
    }
    mon().accept(s.id, "again");
    EXPECT_EQ(mon().answers().at("again").accepts, 1u);
    EXPECT_EQ(mon().answers().count("tour"), 0u);
}

TEST_F(IntentionMonitorTest, TheGarbageLevelIsTheQuantileOfTheBestArcOverTheProgramsArea)
{
    train();
    const auto level = mon().network().garbage_level();
    ASSERT_TRUE(level);
    // Independently: uniform random poses over the same area; the share whose best arc
    // beats the level is 1 - garbage_quantile.
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (const auto* m : mon().models()) {
        for (std::size_t k = 0; k < m->state_count(); ++k) {
            x0 = std::min(x0, m->self_arc(k).position.mean().x());
            x1 = std::max(x1, m->self_arc(k).position.mean().x());
            y0 = std::min(y0, m->self_arc(k).position.mean().y());
            y1 = std::max(y1, m->self_arc(k).position.mean().y());
        }
    }
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ux(x0 - 0.5, x1 + 0.5), uy(y0 - 0.5, y1 + 0.5), ut(-M_PI, M_PI);
    int above = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        above += mon().network().max_log_arc({0, ux(rng), uy(rng), ut(rng)}) > *level ? 1 : 0;
    }
    EXPECT_NEAR(static_cast<double>(above) / n, 1 - config.garbage_quantile, 0.05);
    // Turned off: psi of the nearest arc, as in Figure 16.
    MonitorConfig off;
    off.garbage_quantile = 0;
    Monitor plain(off);
    plain.set_library({{"tour", tour()}});
    (void)plain.program_started("tour", 0);
    (void)plain.program_ended("tour", run50(tour(), 1, 0));
    EXPECT_FALSE(plain.network().garbage_level());
}

TEST_F(IntentionMonitorTest, SpansFromPrimitiveNotifications)
{
    mon().set_library({{"tour", tour()}});
    const Execution e = run50(tour(), 3, 0);
    ASSERT_TRUE(mon().program_started("tour", 0));
    std::size_t next = 0;
    bool on = false;
    for (const auto& o : e.poses) {
        // Tell the monitor what the arbiter's PrimitiveStatus would.
        if (next < e.actions.size() && !on && o.t >= e.actions[next].start) {
            ASSERT_TRUE(mon().primitive_started("tour", next, o.t));
            on = true;
        }
        if (next < e.actions.size() && on && o.t >= e.actions[next].end) {
            ASSERT_TRUE(mon().primitive_ended("tour", next, o.t));
            on = false;
            ++next;
        }
        mon().observe(o);
    }
    ASSERT_TRUE(mon().program_ended("tour", {}));
    ASSERT_NE(mon().model("tour"), nullptr);
    // The same model as from the true spans, within a sample or so per primitive.
    Monitor ref;
    ref.set_library({{"tour", tour()}});
    (void)ref.program_started("tour", 0);
    feed(ref, e.poses);
    Execution spans;
    spans.actions = e.actions;
    ASSERT_TRUE(ref.program_ended("tour", spans));
    for (std::size_t k = 1; k <= 3; ++k) {
        EXPECT_NEAR(mon().model("tour")->stats(k).on, ref.model("tour")->stats(k).on, 2) << k;
        EXPECT_NEAR(mon().model("tour")->self_arc(k).position.mean().x(), ref.model("tour")->self_arc(k).position.mean().x(),
                    0.1);
    }
    // Notifications for a program that does not run, or a primitive it does not have.
    auto r = mon().primitive_started("tour", 0, 1);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "primitive 0 of program 'tour' started, but that program is not running");
    (void)mon().program_started("tour", 100);
    r = mon().primitive_ended("tour", 7, 101);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "primitive 7 of program 'tour' ended, but it has 3 primitives");
    // An aborted run teaches nothing.
    mon().program_aborted("tour");
    EXPECT_FALSE(mon().running("tour"));
    EXPECT_EQ(mon().model("tour")->executions(), 1u);
}

TEST_F(IntentionMonitorTest, BadInputIsRefusedAndChangesNothing)
{
    train();
    auto r = mon().program_started("nope", 0);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'nope' started, but it is not in the library");
    const std::size_t before = mon().model("tour")->executions();
    Execution bad;
    bad.poses = {{clock, 0, 0, 0}};
    bad.actions = {{clock, clock + 1}};  // one span for three primitives
    (void)mon().program_started("tour", clock);
    r = mon().program_ended("tour", bad);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'tour': execution 2: 1 action spans for a program of 3 primitives");
    EXPECT_EQ(mon().model("tour")->executions(), before);
    EXPECT_FALSE(mon().running("tour"));
    // Non-finite and backwards poses are ignored.
    EXPECT_FALSE(mon().observe({std::nan(""), 0, 0, 0}));
    EXPECT_TRUE(mon().observe({clock + 10, 0, 0, 0}));
    EXPECT_FALSE(mon().observe({clock + 5, 0, 0, 0}));
    // A changed program drops its model; a removed one leaves the network.
    mon().set_program("tour", corner());
    EXPECT_EQ(mon().model("tour"), nullptr);
    mon().remove_program("corner");
    EXPECT_EQ(mon().network().state_count(), 1u);
}

}  // namespace
}  // namespace pbi::intention
