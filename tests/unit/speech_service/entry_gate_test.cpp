// pbi-speech's entry gate on pbi/audio (absurd_chunk): each absurd field is named with its
// value, sane chunks pass, and what passes converts (ChunkConverter) without surprise.
#include <gtest/gtest.h>

#include "speech_service/entry_gate.hpp"

namespace pbi::speech_service {
namespace {

msg::AudioChunk chunk(uint32_t rate, uint16_t channels, size_t n, int64_t stamp = 1)
{
    msg::AudioChunk c;
    c.source_id("mic");
    c.stamp(stamp);
    c.sample_rate_hz(rate);
    c.channels(channels);
    c.samples(std::vector<int16_t>(n, 7));
    return c;
}

std::string why(const msg::AudioChunk& c) { return absurd_chunk(c).value_or("(passed)"); }

TEST(SpeechGate, AbsurdFieldsAreNamedWithTheirValues)
{
    EXPECT_EQ(why(chunk(0, 1, 320)), "sample_rate_hz 0 (outside 8000..192000 Hz)");
    EXPECT_EQ(why(chunk(1'000'000'000, 1, 320)), "sample_rate_hz 1000000000 (outside 8000..192000 Hz)");
    EXPECT_EQ(why(chunk(7999, 1, 320)), "sample_rate_hz 7999 (outside 8000..192000 Hz)");
    EXPECT_EQ(why(chunk(192001, 1, 320)), "sample_rate_hz 192001 (outside 8000..192000 Hz)");
    EXPECT_EQ(why(chunk(16000, 0, 320)), "channels 0 (outside 1..32)");
    EXPECT_EQ(why(chunk(16000, 65535, 320)), "channels 65535 (outside 1..32)");
    EXPECT_EQ(why(chunk(16000, 1, 0)), "samples empty (0 samples)");
    EXPECT_EQ(why(chunk(16000, 2, 321)), "samples 321 (not a multiple of channels 2)");
    // 10 s is the most per chunk: 8000 Hz x 1 channel x 11 s is too much, 10 s is not.
    EXPECT_EQ(why(chunk(8000, 1, 88000)), "samples 88000 (11.0 s at 8000 Hz x 1 channels; at most 10 s per chunk)");
    EXPECT_EQ(why(chunk(8000, 1, 80000)), "(passed)");
    EXPECT_EQ(why(chunk(48000, 2, 48000 * 2 * 11)),
              "samples 1056000 (11.0 s at 48000 Hz x 2 channels; at most 10 s per chunk)");
    EXPECT_EQ(why(chunk(16000, 1, 320, -5)), "stamp -5 (negative)");
}

TEST(SpeechGate, SaneChunksPassAndConvert)
{
    for (const auto& c : {chunk(16000, 1, 320), chunk(8000, 1, 1), chunk(192000, 32, 32 * 10), chunk(44100, 2, 882, 0)}) {
        EXPECT_EQ(why(c), "(passed)") << c.sample_rate_hz() << " Hz x " << c.channels();
        ChunkConverter conv(true);
        std::vector<int16_t> out;
        int64_t stamp = -1;
        std::string error;
        EXPECT_TRUE(conv.convert(c, out, stamp, error)) << error;
        EXPECT_LE(stamp, c.stamp());
    }
    // 16 kHz stereo mixes down to mono, sample for sample.
    ChunkConverter conv(true);
    msg::AudioChunk c = chunk(16000, 2, 4);
    c.samples({100, 300, -50, -150});
    std::vector<int16_t> out;
    int64_t stamp = 0;
    std::string error;
    ASSERT_TRUE(conv.convert(c, out, stamp, error));
    EXPECT_EQ(out, (std::vector<int16_t>{200, -100}));
    EXPECT_EQ(stamp, 1);
}

}  // namespace
}  // namespace pbi::speech_service
