// pbi-glove's library without DDS: the streamer and the configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "glove_service/config.hpp"
#include "glove_service/streamer.hpp"
#include "temp_dir.hpp"

namespace pbi {
namespace {

class FakeSource : public glove::GloveSource {
public:
    std::vector<glove::TimedSample> samples;
    size_t next_ = 0;
    base::Expected<std::optional<glove::TimedSample>> next() override
    {
        if (next_ == samples.size()) return std::optional<glove::TimedSample>();
        return std::optional<glove::TimedSample>(samples[next_++]);
    }
    std::string describe() const override { return "fake"; }
};

TEST(GloveStreamer, PacesStampsAndDropsBadSamples)
{
    FakeSource src;
    for (int i = 0; i < 4; ++i) {
        glove::TimedSample t;
        t.sample.seq = static_cast<std::uint32_t>(i);
        t.offset_ns = i * 16'666'667LL;
        src.samples.push_back(t);
    }
    src.samples[2].sample.angles[hand::kIndexMcp] = std::numeric_limits<double>::quiet_NaN();
    std::int64_t clock = 5'000'000'000;
    std::vector<hand::HandSample> sent;
    std::vector<std::int64_t> waits;
    glove_service::GloveStreamer s(
        src, [&](const hand::HandSample& x) { sent.push_back(x); return std::string(); }, [&] { return clock; }, 0.5);
    // The service loop's part: wait what the tick asks for, tick again.
    while (true) {
        const auto wait = s.tick();
        if (s.ended()) break;
        waits.push_back(wait.count());
        clock += wait.count();
    }
    EXPECT_EQ(s.end(), "end");
    ASSERT_EQ(sent.size(), 3u);
    EXPECT_EQ(sent[1].stamp_ns, 5'000'000'000 + 16'666'667);
    EXPECT_EQ(sent[2].seq, 3u);
    EXPECT_EQ(waits.size(), 3u);  // no wait for the first, due at once
    EXPECT_EQ(s.counters().dropped, 1);
    EXPECT_EQ(s.dropped().non_finite, 1);
}

TEST(GloveStreamer, ATickHandsOnOnlyWhatIsDue)
{
    FakeSource src;
    src.samples.resize(3);
    for (int i = 0; i < 3; ++i) src.samples[static_cast<size_t>(i)].offset_ns = i * 1'000'000LL;
    std::int64_t clock = 1'000'000'000;
    glove_service::GloveStreamer s(src, [](const hand::HandSample&) { return std::string(); }, [&] { return clock; }, 0.5);
    EXPECT_EQ(s.tick(), std::chrono::nanoseconds(1'000'000));  // the first at once, the second in 1 ms
    EXPECT_EQ(s.counters().published, 1);
    clock += 400'000;
    EXPECT_EQ(s.tick(), std::chrono::nanoseconds(600'000));  // woken early: nothing is due yet
    EXPECT_EQ(s.counters().published, 1);
    EXPECT_FALSE(s.ended());
    clock += 2'000'000;  // late: both remaining samples are due
    s.tick();
    EXPECT_EQ(s.counters().published, 3);
    EXPECT_TRUE(s.ended());
}

TEST(GloveStreamer, ASourceErrorEndsItWithTheError)
{
    class Broken : public glove::GloveSource {
    public:
        base::Expected<std::optional<glove::TimedSample>> next() override
        {
            return base::Error("/dev/ttyUSB0: read failed: Input/output error");
        }
        std::string describe() const override { return "broken"; }
    } src;
    glove_service::GloveStreamer s(src, [](const hand::HandSample&) { return std::string(); }, [] { return 0; }, 0.5);
    s.tick();
    EXPECT_TRUE(s.ended());
    EXPECT_EQ(s.end(), "/dev/ttyUSB0: read failed: Input/output error");
}

TEST(GloveConfig, ABadScriptStepNamesFileLineAndStep)
{
    const testing::TempDir dir("glove-config");
    const std::string path = dir.write("glove_bad.yaml", "source: simulated\nscript:\n  - pause 1\n  - right PTQ\n");
    app::ConfigFile f(path);
    try {
        (void)glove_service::GloveConfig::load(f);
        FAIL() << "no error";
    } catch (const app::ConfigError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind(path + ":3: key 'script': step 2: script step 'right PTQ': unknown gesture 'PTQ'", 0), 0u) << m;
    }
}

TEST(GloveConfig, UnknownKeysAndBadSourcesAreRefused)
{
    const testing::TempDir dir("glove-config");
    {
        app::ConfigFile f(dir.write("glove_unknown.yaml", "source: simulated\nspeed: 3\n"));
        EXPECT_THROW((void)glove_service::GloveConfig::load(f), app::ConfigError);
    }
    {
        app::ConfigFile f(dir.write("glove_source.yaml", "source: camera\n"));
        try {
            (void)glove_service::GloveConfig::load(f);
            FAIL();
        } catch (const app::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("expected simulated, recording or serial, got \"camera\""), std::string::npos);
        }
    }
    {
        app::ConfigFile f(dir.write("glove_tx.yaml", "transmitter: [1, 2]\n"));
        EXPECT_THROW((void)glove_service::GloveConfig::load(f), app::ConfigError);
    }
}

std::string load_error(const std::string& path)
{
    app::ConfigFile f(path);
    try {
        (void)glove_service::GloveConfig::load(f);
    } catch (const app::ConfigError& e) {
        return e.what();
    }
    return "no error";
}

TEST(GloveConfig, ABadValueNamesFileLineAndKey)
{
    const testing::TempDir dir("glove-config");
    const std::string path = dir.write("glove_baud.yaml", "source: simulated\nbaud: 300\n");
    EXPECT_EQ(load_error(path), path + ":2: key 'baud': value 300 is out of range [1200, 4e+06]");
    const std::string tx = dir.write("glove_tx3.yaml", "transmitter_error: [0, 0]\n");
    EXPECT_EQ(load_error(tx), tx + ":1: key 'transmitter_error': expected [dx, dy, dz], got 2 numbers");
}

TEST(GloveConfig, StepsFromTheCommandLineReplaceTheScriptOrNameTheBadOne)
{
    glove_service::GloveConfig c;
    c.use_script({"pause 0.5", "right PTI at 1 2 hold 1"});
    EXPECT_EQ(c.script, (std::vector<std::string>{"pause 0.5", "right PTI at 1 2 hold 1"}));
    std::string error;
    try {
        c.use_script({"pause 1", "right PTQ"});
    } catch (const app::ConfigError& e) {
        error = e.what();
    }
    EXPECT_EQ(error.rfind("--step: step 2: script step 'right PTQ': unknown gesture 'PTQ'", 0), 0u) << error;
    EXPECT_EQ(c.script.size(), 2u) << "a bad step leaves the script as it was";
}

}  // namespace
}  // namespace pbi
