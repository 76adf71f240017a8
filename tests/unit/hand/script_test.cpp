#include <gtest/gtest.h>

#include "hand/script.hpp"

namespace pbi::hand {
namespace {

TEST(Script, ParsesEveryForm)
{
    auto a = parse_step("right PTI at 2.0 1.5 hold 1.0");
    ASSERT_TRUE(a.ok()) << a.error().message();
    EXPECT_EQ(a->symbol, "PTI");
    EXPECT_FALSE(a->left);
    EXPECT_TRUE(a->right);
    ASSERT_EQ(a->targets.size(), 1u);
    EXPECT_DOUBLE_EQ(a->targets[0].x(), 2.0);
    EXPECT_DOUBLE_EQ(a->hold, 1.0);
    auto b = parse_step("both PTI at 1 1 and 3 2");
    ASSERT_TRUE(b.ok());
    EXPECT_TRUE(b->left && b->right);
    EXPECT_EQ(b->targets.size(), 2u);
    auto c = parse_step("WVF for 2.2");
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->cycles, 4);  // 2.2 s at 0.55 s a cycle
    auto d = parse_step("pause 1.5");
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d->kind, ScriptStep::Kind::kPause);
    auto e = parse_step("left garbage 2");
    ASSERT_TRUE(e.ok());
    EXPECT_EQ(e->kind, ScriptStep::Kind::kRandom);
    EXPECT_TRUE(e->left && !e->right);
}

TEST(Script, ErrorsQuoteTheStepAndSayWhatWasExpected)
{
    auto msg = [](const std::string& s) { return parse_step(s).error().message(); };
    EXPECT_EQ(msg("right PTZ"), "script step 'right PTZ': unknown gesture 'PTZ' (expected one of PTI PTL PTX GPW GPC WVF WVB TNI TNO OPN, garbage or pause)");
    EXPECT_EQ(msg("PTI at 2"), "script step 'PTI at 2': expected two numbers (x y in metres) after 'at'");
    EXPECT_EQ(msg("WVF at 1 1"), "script step 'WVF at 1 1': 'at' needs a pointing gesture (PTI PTL PTX)");
    EXPECT_EQ(msg("both PTI at 1 1"), "script step 'both PTI at 1 1': both hands point: give a target for each ('at X Y and X Y')");
    EXPECT_EQ(msg("pause x"), "script step 'pause x': expected the seconds after 'pause' (0 < S <= 3600)");
    EXPECT_EQ(msg("TNO cycles 1.5"), "script step 'TNO cycles 1.5': expected a whole number after 'cycles' (1 to 100)");
    EXPECT_EQ(parse_script({"pause 1", "GPW hold -1"}).error().message(),
              "step 2: script step 'GPW hold -1': expected seconds after 'hold' (0 to 60)");
    EXPECT_EQ(parse_script({}).error().message(), "the script has no steps");
}

TEST(Script, PerformedScriptKeepsBothHandsInStepAndTheTruth)
{
    auto steps = parse_script({"right PTI at 2 1 hold 0.5", "both GPW hold 0.5", "left WVB cycles 2"});
    ASSERT_TRUE(steps.ok());
    const ScriptRun run = perform_script(UserProfile::random("u", 3), *steps, SimulatedWorld{}, 1);
    EXPECT_EQ(run.readings[0].size(), run.readings[1].size());
    auto symbols = [](const std::vector<TruthWord>& t) {
        std::vector<std::string> s;
        for (const TruthWord& w : t)
            if (w.symbol != "GBG") s.push_back(w.symbol);
        return s;
    };
    EXPECT_EQ(symbols(run.truth[1]), (std::vector<std::string>{"PTI", "GPW"}));
    EXPECT_EQ(symbols(run.truth[0]), (std::vector<std::string>{"GPW", "WVB", "WVB"}));
    ASSERT_TRUE(run.truth[1][1].target.has_value());
    EXPECT_DOUBLE_EQ(run.truth[1][1].target->x(), 2.0);
}

}  // namespace
}  // namespace pbi::hand
