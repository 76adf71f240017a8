// The audio sources of pbi-speech chosen by name (select_input, open_audio_source), and the
// file source: a WAV written here byte by byte comes back sample for sample, in 20 ms
// blocks stamped by their sample count, and the shutdown fd ends a read.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/config.hpp"
#include "speech_service/audio_source.hpp"
#include "temp_dir.hpp"
#include "thrown.hpp"

namespace pbi::speech_service {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A 16-bit PCM WAV, written from the format's definition (not by the code under test).
void write_wav(const fs::path& path, const std::vector<int16_t>& samples, uint32_t rate, uint16_t channels)
{
    std::ofstream out(path, std::ios::binary);
    const auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    const auto u16 = [&](uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
    const uint32_t data = static_cast<uint32_t>(samples.size() * 2);
    out << "RIFF";
    u32(36 + data);
    out << "WAVEfmt ";
    u32(16);
    u16(1);  // PCM
    u16(channels);
    u32(rate);
    u32(rate * channels * 2);  // bytes per second
    u16(static_cast<uint16_t>(channels * 2));
    u16(16);
    out << "data";
    u32(data);
    out.write(reinterpret_cast<const char*>(samples.data()), data);
}

// What a source handed over.
struct Recording : AudioSink {
    struct Block {
        std::string source;
        std::vector<int16_t> samples;
        int64_t stamp_ns;
    };
    void begin(const std::string& source, int64_t start_ns) override { begun.emplace_back(source, start_ns); }
    void audio(const AudioBlock& b) override
    {
        blocks.push_back({b.source, std::vector<int16_t>(b.samples.begin(), b.samples.end()), b.stamp_ns});
    }
    void end(const std::string& source) override { ended.push_back(source); }

    std::vector<std::pair<std::string, int64_t>> begun;
    std::vector<Block> blocks;
    std::vector<std::string> ended;
};

class AudioSourceTest : public ::testing::Test {
protected:
    // The message open_audio_source throws for `input`.
    static std::string refusal(const std::string& input)
    {
        SpeechConfig config;
        config.input = input;
        return pbi::testing::thrown<app::ConfigError>([&] { open_audio_source(config, {}); });
    }

    const pbi::testing::TempDir dir_{"speech-source"};
};

std::vector<int16_t> ramp(size_t n)
{
    std::vector<int16_t> s(n);
    for (size_t i = 0; i < n; ++i) s[i] = static_cast<int16_t>(static_cast<int>(i) * 37 % 20000 - 10000);
    return s;
}

TEST_F(AudioSourceTest, EachInputNameChoosesItsSource)
{
    const auto named = [](const std::string& input) {
        const InputChoice c = select_input(input);
        return std::string(c.input->name) + "|" + c.argument;
    };
    EXPECT_EQ(named("-"), "-|-");
    EXPECT_EQ(named("topic"), "topic|");
    EXPECT_EQ(named("pulse"), "pulse|");
    EXPECT_EQ(named("pulse:null.monitor"), "pulse|null.monitor");
    EXPECT_EQ(named("alsa"), "alsa|");
    EXPECT_EQ(named("alsa:plughw:1,0"), "alsa|plughw:1,0");
    const std::string wav = dir_.file("take.wav");
    write_wav(wav, ramp(10), 16000, 1);
    EXPECT_EQ(named(wav), "|" + wav);  // the file source
    // The table lists every source once, the file source last (it takes what is left).
    ASSERT_EQ(audio_inputs().size(), 5u);
    EXPECT_TRUE(audio_inputs().back().name.empty());
}

TEST_F(AudioSourceTest, AnUnknownInputIsRefusedListingTheKnownNames)
{
    EXPECT_EQ(refusal("microphone"),
              "input 'microphone': no such file (or '-', 'topic', 'pulse[:DEVICE]', 'alsa[:DEVICE]')");
    // A source name with a device it does not take is no name but a missing file.
    EXPECT_EQ(refusal("topic:x"), "input 'topic:x': no such file (or '-', 'topic', 'pulse[:DEVICE]', 'alsa[:DEVICE]')");
    EXPECT_EQ(refusal("mic"),
              "'mic': a live microphone is 'pulse[:DEVICE]' (PulseAudio source name) or 'alsa[:DEVICE]' (ALSA PCM)");
    // Known names whose source cannot be opened say why, in one line.
    EXPECT_EQ(refusal("topic"), "input 'topic': pbi/audio needs the bus");
    EXPECT_THAT(refusal("alsa:pbi_no_such_pcm"), HasSubstr("ALSA device 'pbi_no_such_pcm': cannot open for capture"));
}

TEST_F(AudioSourceTest, TheFileSourceDeliversAWavsSamplesIn20msBlocksStampedBySampleCount)
{
    const std::vector<int16_t> samples = ramp(1500);  // 4 blocks of 320 and one of 220
    write_wav(dir_.path() / "take.wav", samples, 16000, 1);
    SpeechConfig config;
    config.input = dir_.file("take.wav");
    const auto source = open_audio_source(config, {});
    EXPECT_EQ(source->fd(), -1) << "a file is pulled";
    EXPECT_TRUE(source->ends());

    Recording got;
    int pumps = 0;
    Pumped next;
    while ((next = source->pump(got)).then == Pumped::Then::kAgain) {
        EXPECT_EQ(next.wait, std::chrono::nanoseconds(0)) << "not real time: no pacing";
        ASSERT_LT(++pumps, 100);
    }
    EXPECT_EQ(next.then, Pumped::Then::kEnded);
    source->close(got);

    ASSERT_EQ(got.begun.size(), 1u);
    EXPECT_EQ(got.begun[0].first, "take.wav") << "the stream is named by the file";
    const int64_t t0 = got.begun[0].second;
    ASSERT_EQ(got.blocks.size(), 5u);
    std::vector<int16_t> all;
    for (size_t i = 0; i < got.blocks.size(); ++i) {
        const auto& b = got.blocks[i];
        EXPECT_EQ(b.source, "take.wav");
        EXPECT_EQ(b.samples.size(), i < 4 ? 320u : 220u) << "block " << i;
        EXPECT_EQ(b.stamp_ns, t0 + static_cast<int64_t>(i) * 20'000'000) << "block " << i;  // 320 / 16 kHz
        all.insert(all.end(), b.samples.begin(), b.samples.end());
    }
    EXPECT_EQ(all, samples);
    EXPECT_EQ(got.ended, std::vector<std::string>{"take.wav"});
    EXPECT_EQ(source->summary(0), "end of input source=take.wav seconds=0.09");
    EXPECT_EQ(source->summary(15), "end of input source=take.wav seconds=0.09 signal=15");
}

TEST_F(AudioSourceTest, TheConfigsSourceIdNamesTheStreamAndStereoIsMixedDown)
{
    std::vector<int16_t> stereo;
    for (int i = 0; i < 400; ++i) {
        stereo.push_back(static_cast<int16_t>(2 * i));
        stereo.push_back(static_cast<int16_t>(-4 * i));
    }
    write_wav(dir_.path() / "two.wav", stereo, 16000, 2);
    SpeechConfig config;
    config.input = dir_.file("two.wav");
    config.source_id = "desk-mic";
    const auto source = open_audio_source(config, {});
    Recording got;
    while (source->pump(got).then == Pumped::Then::kAgain) {
    }
    std::vector<int16_t> mono;
    for (const auto& b : got.blocks) {
        EXPECT_EQ(b.source, "desk-mic");
        mono.insert(mono.end(), b.samples.begin(), b.samples.end());
    }
    ASSERT_EQ(mono.size(), 400u);
    for (int i = 0; i < 400; ++i) EXPECT_EQ(mono[static_cast<size_t>(i)], -i) << i;  // (2i - 4i) / 2
}

TEST_F(AudioSourceTest, AFileThatIsNoWavIsRefusedWhenOpenedNamingIt)
{
    std::ofstream(dir_.path() / "fake.wav") << "RIFF....WAVEjunk";
    SpeechConfig config;
    config.input = dir_.file("fake.wav");
    config.format = "wav";
    EXPECT_THAT(pbi::testing::thrown<app::ConfigError>([&] { open_audio_source(config, {}); }), HasSubstr("fake.wav"));
}

TEST_F(AudioSourceTest, TheShutdownFdEndsAFileReadAsStopped)
{
    write_wav(dir_.path() / "long.wav", ramp(16000), 16000, 1);  // 32 kB: more than one read buffer
    int stop[2];
    ASSERT_EQ(::pipe(stop), 0);
    SpeechConfig config;
    config.input = dir_.file("long.wav");
    const auto source = open_audio_source(config, {.stop_fd = stop[0]});
    Recording got;
    ASSERT_EQ(source->pump(got).then, Pumped::Then::kAgain);
    ASSERT_EQ(::write(stop[1], "x", 1), 1);  // the shutdown signal
    Pumped next;
    int pumps = 1;
    while ((next = source->pump(got)).then == Pumped::Then::kAgain) {
        ++pumps;
    }
    EXPECT_EQ(next.then, Pumped::Then::kStopped);
    // What was already buffered (one 8 kB read) is delivered; the rest of the file is not.
    EXPECT_LT(pumps, 16000 / 320);
    EXPECT_GT(got.blocks.size(), 0u);
    ::close(stop[0]);
    ::close(stop[1]);
}

}  // namespace
}  // namespace pbi::speech_service
