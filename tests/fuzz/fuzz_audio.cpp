// Audio (common/speech): WAV and raw 16-bit PCM through PcmReader (the first byte picks
// auto/wav/raw), then the samples through the energy voice-activity detector.
#include "harness.hpp"

#include <sstream>

#include "speech/audio.hpp"
#include "speech/recognizer.hpp"
#include "speech/stream.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const pbi::speech::AudioFormat formats[] = {pbi::speech::AudioFormat::kAuto, pbi::speech::AudioFormat::kWav,
                                                pbi::speech::AudioFormat::kRaw};
    std::istringstream in(pbi::fuzz::text(data + 1, size - 1));
    try {
        pbi::speech::PcmReader reader(in, "fuzz.wav", formats[data[0] % 3]);
        pbi::speech::EnergyVad vad(pbi::speech::VadConfig{});
        std::vector<int16_t> buf(pbi::speech::kSamplesPerFrame * 4);
        std::size_t got = 0;
        while ((got = reader.read(buf.data(), buf.size())) > 0) {
            for (std::size_t i = 0; i + pbi::speech::kSamplesPerFrame <= got; i += pbi::speech::kSamplesPerFrame) {
                (void)vad.frame(buf.data() + i);
            }
        }
    } catch (const pbi::speech::SpeechError&) {
    }
    return 0;
}

std::string wav(int channels, int rate, int bits, const std::vector<int16_t>& samples) {
    auto u32 = [](uint32_t v) { return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)}; };
    auto u16 = [](uint16_t v) { return std::string{char(v), char(v >> 8)}; };
    std::string d;
    for (int16_t s : samples) d += u16(static_cast<uint16_t>(s));
    std::string fmt = u16(1) + u16(uint16_t(channels)) + u32(uint32_t(rate)) +
                      u32(uint32_t(rate * channels * bits / 8)) + u16(uint16_t(channels * bits / 8)) + u16(uint16_t(bits));
    std::string body = "WAVE" + std::string("fmt ") + u32(uint32_t(fmt.size())) + fmt + "data" + u32(uint32_t(d.size())) + d;
    return "RIFF" + u32(uint32_t(body.size())) + body;
}

std::vector<std::string> seeds() {
    std::vector<int16_t> tone(800);
    for (std::size_t i = 0; i < tone.size(); ++i) tone[i] = static_cast<int16_t>((i % 40) * 800 - 16000);
    std::string raw;
    for (int16_t s : tone) raw += std::string{char(s), char(static_cast<uint16_t>(s) >> 8)};
    return {pbi::fuzz::prefixed(0, wav(1, 16000, 16, tone)), pbi::fuzz::prefixed(1, wav(2, 16000, 16, tone)),
            pbi::fuzz::prefixed(2, raw), pbi::fuzz::prefixed(0, wav(1, 8000, 16, tone))};
}

}  // namespace

PBI_FUZZ_TARGET(audio, run, seeds)
