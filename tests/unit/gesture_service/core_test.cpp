// pbi-gesture's core without DDS: models, dropped samples, online adaptation.
#include <gtest/gtest.h>

#include <limits>

#include "gesture_service/core.hpp"
#include "hand/msg.hpp"
#include "hand/script.hpp"

namespace pbi::gesture_service {
namespace {

TEST(GestureService, MissingModelsAreAOneLineConfigurationError)
{
    GestureConfig c;
    c.models = "/nonexistent/gesture.hmm";
    try {
        (void)GestureCore::create(c);
        FAIL();
    } catch (const app::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/gesture.hmm"), std::string::npos) << e.what();
    }
}

TEST(GestureService, BadSamplesAreDroppedAndCounted)
{
    GestureConfig c;
    c.models = std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm";
    auto svc = GestureCore::create(c);
    const std::int64_t now = 2'000'000'000'000;
    hand::HandSample s;
    s.stamp_ns = now;
    msg::GloveSample m = hand::to_msg(s);
    EXPECT_TRUE(svc->on_sample(m, now).empty());
    auto bad = m.joint_angles();
    bad[3] = std::numeric_limits<double>::infinity();
    m.joint_angles(bad);
    m.stamp(now + 16'000'000);
    EXPECT_TRUE(svc->on_sample(m, now + 16'000'000).empty());
    m.hand(msg::HAND_BOTH);
    EXPECT_TRUE(svc->on_sample(m, now + 32'000'000).empty());
    EXPECT_EQ(svc->counters().samples, 3);
    EXPECT_EQ(svc->counters().dropped, 2);
    EXPECT_TRUE(svc->on_idle(now + 1'000'000'000).empty());
}

TEST(GestureService, OnlineAdaptationSwapsModelsInWhileGesturesKeepComing)
{
    GestureConfig c;
    c.models = std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm";
    c.adapt_online = true;
    c.adapt_chunk = 10;
    auto svc = GestureCore::create(c);
    auto steps = hand::parse_script({"right PTI at 2 1 hold 1", "pause 1", "right GPW hold 1", "pause 1", "right OPN", "pause 1"});
    ASSERT_TRUE(steps.ok());
    std::int64_t t = 3'000'000'000'000;
    std::vector<std::string> symbols;
    for (std::uint64_t rep = 0; rep < 4; ++rep) {
        const hand::ScriptRun run = hand::perform_script(hand::UserProfile::random("u", 5), *steps, hand::SimulatedWorld{}, rep);
        for (int k = 0; k < run.frames(); ++k) {
            hand::HandSample x;
            x.side = hand::Side::kRight;
            x.stamp_ns = t;
            x.angles = run.readings[1][static_cast<size_t>(k)].angles;
            x.wrist = run.readings[1][static_cast<size_t>(k)].wrist;
            for (const auto& e : svc->on_sample(hand::to_msg(x), t)) symbols.push_back(e.symbol());
            t += 16'666'667;
        }
    }
    EXPECT_GE(svc->counters().model_swaps, 1);
    // Gestures keep coming across the swaps (the unadapted models already split one long
    // hold of this user in two, so the count is not checked exactly).
    ASSERT_GE(symbols.size(), 12u) << ::testing::PrintToString(symbols);
    for (const std::string& sym : symbols) EXPECT_TRUE(sym == "PTI" || sym == "GPW" || sym == "OPN") << sym;
    EXPECT_EQ(std::vector<std::string>(symbols.end() - 3, symbols.end()), (std::vector<std::string>{"PTI", "GPW", "OPN"}));
}

}  // namespace
}  // namespace pbi::gesture_service
