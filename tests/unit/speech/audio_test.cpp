// PcmReader: WAV headers built here byte by byte, raw, mixing down, and the refusals.
#include "speech/audio.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace pbi::speech {
namespace {

void put16(std::string& s, uint16_t v)
{
    s += static_cast<char>(v & 0xff);
    s += static_cast<char>(v >> 8);
}
void put32(std::string& s, uint32_t v)
{
    put16(s, static_cast<uint16_t>(v & 0xffff));
    put16(s, static_cast<uint16_t>(v >> 16));
}

std::string wav(uint32_t rate, uint16_t channels, uint16_t bits, const std::vector<int16_t>& samples,
                uint16_t tag = 1, bool extra_chunk = false)
{
    std::string data;
    for (int16_t v : samples) {
        put16(data, static_cast<uint16_t>(v));
    }
    std::string s = "RIFF";
    put32(s, 0);  // size, not checked (streamed WAVs lie)
    s += "WAVE";
    if (extra_chunk) {
        s += "LIST";
        put32(s, 3);
        s += std::string("abc\0", 4);  // odd size, padded
    }
    s += "fmt ";
    put32(s, 16);
    put16(s, tag);
    put16(s, channels);
    put32(s, rate);
    put32(s, rate * channels * bits / 8);
    put16(s, static_cast<uint16_t>(channels * bits / 8));
    put16(s, bits);
    s += "data";
    put32(s, static_cast<uint32_t>(data.size()));
    return s + data;
}

std::vector<int16_t> read_all(const std::string& bytes, AudioFormat f = AudioFormat::kAuto)
{
    std::istringstream in(bytes);
    PcmReader r(in, "x.wav", f);
    std::vector<int16_t> out;
    int16_t buf[3];  // small on purpose: many reads
    while (size_t n = r.read(buf, 3)) {
        out.insert(out.end(), buf, buf + n);
    }
    return out;
}

std::string error_of(const std::string& bytes)
{
    try {
        read_all(bytes);
    } catch (const SpeechError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(AudioTest, MonoWavSamplesComeBackExactly)
{
    const std::vector<int16_t> s = {0, 1, -1, 32767, -32768, 1234, -4321};
    EXPECT_EQ(read_all(wav(16000, 1, 16, s)), s);
    EXPECT_EQ(read_all(wav(16000, 1, 16, s, 1, true)), s);
}

TEST(AudioTest, StereoIsMixedDownByAveraging)
{
    // Interleaved L R: (100, 300) -> 200, (-5, -6) -> -5 (integer division toward zero).
    EXPECT_EQ(read_all(wav(16000, 2, 16, {100, 300, -5, -6})), (std::vector<int16_t>{200, -5}));
}

TEST(AudioTest, BytesAfterTheDataChunkAreNotSamples)
{
    std::string bytes = wav(16000, 1, 16, {7, 8});
    bytes += "JUNKJUNK";
    EXPECT_EQ(read_all(bytes), (std::vector<int16_t>{7, 8}));
}

TEST(AudioTest, RawIsLittleEndian16BitMono)
{
    const std::string raw = std::string("\x01\x00\xff\xff\x00\x80", 6);
    EXPECT_EQ(read_all(raw, AudioFormat::kRaw), (std::vector<int16_t>{1, -1, -32768}));
    EXPECT_EQ(read_all(raw, AudioFormat::kAuto), (std::vector<int16_t>{1, -1, -32768}));
}

TEST(AudioTest, RefusalsNameTheFileAndTheValue)
{
    EXPECT_EQ(error_of(wav(8000, 1, 16, {1})),
              "x.wav: sample rate 8000 Hz; 16000 Hz needed (sox in.wav -r 16000 out.wav)");
    EXPECT_EQ(error_of(wav(16000, 1, 8, {1})), "x.wav: WAV has 8 bits per sample; 16 needed (sox in.wav -b 16 out.wav)");
    EXPECT_EQ(error_of(wav(16000, 1, 16, {1}, 3)), "x.wav: WAV format tag 3 is not PCM (1)");
    EXPECT_EQ(error_of(wav(16000, 1, 16, {1}).substr(0, 30)), "x.wav: WAV \"fmt \" chunk is truncated");
    EXPECT_EQ(error_of(wav(16000, 1, 16, {1}).substr(0, 36)), "x.wav: WAV file ends before its \"data\" chunk");
    std::istringstream in("RIFF1234WAVX");
    EXPECT_THROW(PcmReader(in, "y.wav", AudioFormat::kWav), SpeechError);
    EXPECT_THROW(parse_audio_format("mp3"), SpeechError);
    EXPECT_THROW(read_audio_file("/nonexistent.wav"), SpeechError);
}

}  // namespace
}  // namespace pbi::speech
