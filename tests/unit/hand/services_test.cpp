// The cores of pbi-glove and pbi-gesture, without DDS.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "glove_service.hpp"
#include "gesture_service.hpp"
#include "hand/msg.hpp"
#include "hand/script.hpp"

namespace pbi {
namespace {

class FakeSource : public hand::GloveSource {
public:
    std::vector<hand::TimedSample> samples;
    size_t next_ = 0;
    hmm::Expected<std::optional<hand::TimedSample>> next() override
    {
        if (next_ == samples.size()) return std::optional<hand::TimedSample>();
        return std::optional<hand::TimedSample>(samples[next_++]);
    }
    std::string describe() const override { return "fake"; }
};

TEST(GloveStreamer, PacesStampsAndDropsBadSamples)
{
    FakeSource src;
    for (int i = 0; i < 4; ++i) {
        hand::TimedSample t;
        t.sample.seq = static_cast<std::uint32_t>(i);
        t.offset_ns = i * 16'666'667LL;
        src.samples.push_back(t);
    }
    src.samples[2].sample.angles[hand::kIndexMcp] = std::numeric_limits<double>::quiet_NaN();
    std::int64_t clock = 5'000'000'000;
    std::vector<hand::HandSample> sent;
    std::vector<std::int64_t> waits;
    glove::GloveStreamer s(
        src, [&](const hand::HandSample& x) { sent.push_back(x); return std::string(); }, [&] { return clock; },
        [&](std::chrono::nanoseconds d) {
            waits.push_back(d.count());
            clock += d.count();
            return true;
        },
        0.5);
    EXPECT_EQ(s.run(), "end");
    ASSERT_EQ(sent.size(), 3u);
    EXPECT_EQ(sent[1].stamp_ns, 5'000'000'000 + 16'666'667);
    EXPECT_EQ(sent[2].seq, 3u);
    EXPECT_EQ(waits.size(), 3u);  // no wait for the first, due at once
    EXPECT_EQ(s.counters().dropped, 1);
    EXPECT_EQ(s.dropped().non_finite, 1);
}

TEST(GloveStreamer, StopsWhenTheWaitIsInterrupted)
{
    FakeSource src;
    src.samples.resize(3);
    for (int i = 0; i < 3; ++i) src.samples[static_cast<size_t>(i)].offset_ns = i * 1'000'000LL;
    std::int64_t clock = 1'000'000'000;
    glove::GloveStreamer s(src, [](const hand::HandSample&) { return std::string(); }, [&] { return clock; },
                           [](std::chrono::nanoseconds) { return false; }, 0.5);
    EXPECT_EQ(s.run(), "stopped");
    EXPECT_EQ(s.counters().published, 1);
}

std::string write_file(const std::string& name, const std::string& text)
{
    const std::string path = ::testing::TempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

TEST(GloveConfig, ABadScriptStepNamesFileLineAndStep)
{
    const std::string path = write_file("glove_bad.yaml", "source: simulated\nscript:\n  - pause 1\n  - right PTQ\n");
    app::ConfigFile f(path);
    try {
        (void)glove::GloveConfig::load(f);
        FAIL() << "no error";
    } catch (const app::ConfigError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind(path + ":3: key 'script': step 2: script step 'right PTQ': unknown gesture 'PTQ'", 0), 0u) << m;
    }
}

TEST(GloveConfig, UnknownKeysAndBadSourcesAreRefused)
{
    {
        app::ConfigFile f(write_file("glove_unknown.yaml", "source: simulated\nspeed: 3\n"));
        EXPECT_THROW((void)glove::GloveConfig::load(f), app::ConfigError);
    }
    {
        app::ConfigFile f(write_file("glove_source.yaml", "source: camera\n"));
        try {
            (void)glove::GloveConfig::load(f);
            FAIL();
        } catch (const app::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("expected simulated, recording or serial, got \"camera\""), std::string::npos);
        }
    }
    {
        app::ConfigFile f(write_file("glove_tx.yaml", "transmitter: [1, 2]\n"));
        EXPECT_THROW((void)glove::GloveConfig::load(f), app::ConfigError);
    }
}

TEST(GestureService, MissingModelsAreAOneLineConfigurationError)
{
    gesture::GestureConfig c;
    c.models = "/nonexistent/gesture.hmm";
    try {
        (void)gesture::GestureService::create(c);
        FAIL();
    } catch (const app::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/gesture.hmm"), std::string::npos) << e.what();
    }
}

TEST(GestureService, BadSamplesAreDroppedAndCounted)
{
    gesture::GestureConfig c;
    c.models = std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm";
    auto svc = gesture::GestureService::create(c);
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
    gesture::GestureConfig c;
    c.models = std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm";
    c.adapt_online = true;
    c.adapt_chunk = 10;
    auto svc = gesture::GestureService::create(c);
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
}  // namespace pbi
