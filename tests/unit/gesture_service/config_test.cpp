// pbi-gesture's configuration and its entry gate's plausibility check.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "gesture_service/config.hpp"
#include "gesture_service/entry_gate.hpp"
#include "temp_dir.hpp"

namespace pbi::gesture_service {
namespace {

std::string load_error(const std::string& path)
{
    app::ConfigFile f(path);
    try {
        (void)GestureConfig::load(f);
    } catch (const app::ConfigError& e) {
        return e.what();
    }
    return "no error";
}

TEST(GestureConfig, ReadsEveryKeyIntoTheSpotterOptions)
{
    const testing::TempDir dir("gesture-config");
    app::ConfigFile f(dir.write("gesture_all.yaml", "beam: 250\npenalty: -7\nmax_delay: 60\ndecision_margin: 0\n"
                                                     "pair_window: 0.4\nmax_gap: 0.3\nidle_timeout: 2\nmax_age: 0.2\n"
                                                     "user_id: u1\nadapt_online: true\nadapt_chunk: 12\n"));
    const GestureConfig c = GestureConfig::load(f);
    const gesture::SpotterOptions o = c.spotter_options();
    EXPECT_EQ(o.beam, 250);
    EXPECT_EQ(o.word_insertion_penalty, -7);
    EXPECT_EQ(o.max_delay, 60);
    EXPECT_EQ(o.decision_margin, 0);
    EXPECT_EQ(o.pair_window, 0.4);
    EXPECT_EQ(o.max_gap, 0.3);
    EXPECT_EQ(o.idle_timeout, 2);
    EXPECT_EQ(c.max_age, 0.2);
    EXPECT_EQ(c.user_id, "u1");
    EXPECT_TRUE(c.adapt_online);
    EXPECT_EQ(c.adapt_chunk, 12);
}

TEST(GestureConfig, ABadValueNamesFileLineAndKey)
{
    const testing::TempDir dir("gesture-config");
    const std::string path = dir.write("gesture_bad.yaml", "models: m.hmm\nidle_timeout: 0.01\n");
    EXPECT_EQ(load_error(path), path + ":2: key 'idle_timeout': value 0.01 is out of range [0.05, 600]");
    const std::string typed = dir.write("gesture_typed.yaml", "beam: wide\n");
    EXPECT_EQ(load_error(typed).rfind(typed + ":1: key 'beam': expected a number", 0), 0u) << load_error(typed);
}

TEST(GestureConfig, AnUnknownKeyIsRefusedWithItsLine)
{
    const testing::TempDir dir("gesture-config");
    const std::string path = dir.write("gesture_unknown.yaml", "beam: 300\nbeem: 200\n");
    EXPECT_EQ(load_error(path).rfind(path + ":2: unknown key 'beem'", 0), 0u) << load_error(path);
}

msg::GloveSample plausible()
{
    msg::GloveSample s;
    s.hand(msg::HAND_RIGHT);
    s.wrist().qw(1);
    return s;
}

TEST(GestureEntryGate, ValuesNoGloveCanSendAreRefusedWithFieldAndValue)
{
    EXPECT_EQ(absurd(plausible()), std::nullopt);
    msg::GloveSample s = plausible();
    s.hand(msg::HAND_BOTH);
    EXPECT_EQ(absurd(s).value_or(""), "hand = " + std::to_string(static_cast<int>(msg::HAND_BOTH)) +
                                          " is not HAND_LEFT or HAND_RIGHT");
    s = plausible();
    s.joint_angles()[5] = 1e9;
    EXPECT_EQ(absurd(s).value_or(""), "joint_angles[5] = 1e+09 beyond +-6.28319");
    s = plausible();
    s.joint_angles()[5] = -6.28;  // within a full turn: the validator judges the joint's range
    EXPECT_EQ(absurd(s), std::nullopt);
    s = plausible();
    s.wrist().position().y(-2e4);
    EXPECT_EQ(absurd(s).value_or(""), "wrist.position.y = -20000 beyond +-10000");
    s = plausible();
    s.wrist().qz(11);
    EXPECT_EQ(absurd(s).value_or(""), "wrist.qz = 11 beyond +-10");
}

}  // namespace
}  // namespace pbi::gesture_service
