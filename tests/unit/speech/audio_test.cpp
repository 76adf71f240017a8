// PcmReader: WAV headers built here byte by byte, raw, mixing down, and the refusals.
#include "speech/audio.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

std::vector<int16_t> read_all(const std::string& bytes, AudioFormat f = AudioFormat::kAuto, bool resample = true,
                              int raw_rate = kSampleRate)
{
    std::istringstream in(bytes);
    PcmReader r(in, "x.wav", f, resample, raw_rate);
    std::vector<int16_t> out;
    int16_t buf[3];  // small on purpose: many reads
    while (size_t n = r.read(buf, 3)) {
        out.insert(out.end(), buf, buf + n);
    }
    return out;
}

std::string error_of(const std::string& bytes, bool resample = true)
{
    try {
        read_all(bytes, AudioFormat::kAuto, resample);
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
    EXPECT_EQ(error_of(wav(8000, 1, 16, {1}), false),
              "x.wav: sample rate 8000 Hz; 16000 Hz needed and resampling is off (resample: true, or sox in.wav -r "
              "16000 out.wav)");
    EXPECT_EQ(error_of(wav(4000, 1, 16, {1})), "x.wav: sample rate 4000 Hz is outside 8000..192000 Hz");
    try {
        read_all("\x01\x00", AudioFormat::kRaw, false, 44100);
        ADD_FAILURE() << "44.1 kHz raw accepted with resampling off";
    } catch (const SpeechError& e) {
        EXPECT_NE(std::string(e.what()).find("x.wav (raw): sample rate 44100 Hz"), std::string::npos) << e.what();
    }
    EXPECT_EQ(error_of(wav(16000, 1, 8, {1})), "x.wav: WAV has 8 bits per sample; 16 needed (sox in.wav -b 16 out.wav)");
    EXPECT_EQ(error_of(wav(16000, 1, 16, {1}, 3)), "x.wav: WAV format tag 3 is not PCM (1)");
    EXPECT_EQ(error_of(wav(16000, 1, 16, {1}).substr(0, 30)), "x.wav: WAV \"fmt \" chunk is truncated");
    EXPECT_EQ(error_of(wav(16000, 1, 16, {1}).substr(0, 36)), "x.wav: WAV file ends before its \"data\" chunk");
    std::istringstream in("RIFF1234WAVX");
    EXPECT_THROW(PcmReader(in, "y.wav", AudioFormat::kWav), SpeechError);
    EXPECT_THROW(parse_audio_format("mp3"), SpeechError);
    EXPECT_THROW(read_audio_file("/nonexistent.wav"), SpeechError);
}

// A sine of `hz` at `rate`, one second, amplitude 10000.
std::vector<int16_t> sine(int rate, double hz, double seconds = 1.0)
{
    std::vector<int16_t> s(static_cast<size_t>(rate * seconds));
    for (size_t i = 0; i < s.size(); ++i) {
        s[i] = static_cast<int16_t>(std::lround(10000 * std::sin(2 * M_PI * hz * static_cast<double>(i) / rate)));
    }
    return s;
}

// Rising zero crossings per second and rms of the middle half of a 16 kHz signal.
std::pair<double, double> crossings_and_rms(const std::vector<int16_t>& s)
{
    const size_t a = s.size() / 4, b = 3 * s.size() / 4;
    int up = 0;
    double sum = 0;
    for (size_t i = a; i < b; ++i) {
        up += s[i - 1] < 0 && s[i] >= 0;
        sum += static_cast<double>(s[i]) * s[i];
    }
    const double seconds = static_cast<double>(b - a) / kSampleRate;
    return {up / seconds, std::sqrt(sum / static_cast<double>(b - a))};
}

TEST(AudioTest, OtherRatesAreResampledTo16kHzKeepingPitchLengthAndLevel)
{
    // Checked against the analytic sine: 1 kHz stays 1 kHz (crossings), one second stays
    // 16000 samples, rms stays 10000/sqrt(2).
    for (int rate : {8000, 22050, 44100, 48000}) {
        const auto out = read_all(wav(static_cast<uint32_t>(rate), 1, 16, sine(rate, 1000)));
        EXPECT_NEAR(static_cast<double>(out.size()), 16000.0, 40) << rate;
        const auto [hz, rms] = crossings_and_rms(out);
        EXPECT_NEAR(hz, 1000.0, 4) << rate;
        EXPECT_NEAR(rms, 10000 / std::sqrt(2.0), 150) << rate;
    }
    // Raw input at a given rate, read in small pieces.
    std::string raw;
    for (int16_t v : sine(48000, 500)) {
        put16(raw, static_cast<uint16_t>(v));
    }
    const auto out = read_all(raw, AudioFormat::kRaw, true, 48000);
    EXPECT_NEAR(static_cast<double>(out.size()), 16000.0, 40);
    EXPECT_NEAR(crossings_and_rms(out).first, 500.0, 4);
}

TEST(AudioTest, ResamplerStreamsLikeOneShot)
{
    // The same 44.1 kHz sine in one piece and in 441-sample pieces gives the same samples
    // (to the 16-bit rounding, which soxr dithers).
    const auto in = sine(44100, 700);
    Resampler one(44100), pieces(44100);
    std::vector<int16_t> a, b;
    one.process(in.data(), in.size(), a);
    one.flush(a);
    for (size_t i = 0; i < in.size(); i += 441) {
        pieces.process(in.data() + i, std::min<size_t>(441, in.size() - i), b);
    }
    pieces.flush(b);
    ASSERT_EQ(a.size(), b.size());
    int worst = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        worst = std::max(worst, std::abs(a[i] - b[i]));
    }
    EXPECT_LE(worst, 3);
    EXPECT_THROW(Resampler(1000), SpeechError);
}

}  // namespace
}  // namespace pbi::speech
