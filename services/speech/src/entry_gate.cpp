#include "speech_service/entry_gate.hpp"

#include <cstdio>

namespace pbi::speech_service {

std::optional<std::string> absurd_chunk(const msg::AudioChunk& c)
{
    const uint32_t rate = c.sample_rate_hz();
    if (rate < static_cast<uint32_t>(speech::kMinInputRate) || rate > static_cast<uint32_t>(speech::kMaxInputRate)) {
        return "sample_rate_hz " + std::to_string(rate) + " (outside " + std::to_string(speech::kMinInputRate) + ".." +
               std::to_string(speech::kMaxInputRate) + " Hz)";
    }
    const unsigned ch = c.channels();
    if (ch < 1 || ch > static_cast<unsigned>(kMaxChannels)) {
        return "channels " + std::to_string(ch) + " (outside 1.." + std::to_string(kMaxChannels) + ")";
    }
    const size_t n = c.samples().size();
    if (n == 0) {
        return std::string("samples empty (0 samples)");
    }
    if (n % ch != 0) {
        return "samples " + std::to_string(n) + " (not a multiple of channels " + std::to_string(ch) + ")";
    }
    const double seconds = static_cast<double>(n / ch) / rate;
    if (seconds > kMaxChunkSeconds) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "samples %zu (%.1f s at %u Hz x %u channels; at most %.0f s per chunk)", n,
                      seconds, rate, ch, kMaxChunkSeconds);
        return std::string(buf);
    }
    if (c.stamp() < 0) {
        return "stamp " + std::to_string(c.stamp()) + " (negative)";
    }
    return std::nullopt;
}

bool ChunkConverter::convert(const msg::AudioChunk& c, std::vector<int16_t>& out, int64_t& stamp_ns,
                             std::string& error)
{
    const std::string name = "pbi/audio source '" + c.source_id() + "'";
    const size_t ch = c.channels();
    if (ch < 1 || c.samples().size() % ch != 0) {
        error = name + ": channels " + std::to_string(ch) + " with " + std::to_string(c.samples().size()) + " samples";
        return false;
    }
    const long rate = static_cast<long>(c.sample_rate_hz());
    try {
        speech::check_rate(name, rate, resample_);
    } catch (const speech::SpeechError& e) {
        error = e.what();
        return false;
    }
    std::vector<int16_t>& mono = rate == speech::kSampleRate ? out : mono_;
    mono.resize(c.samples().size() / ch);
    for (size_t i = 0; i < mono.size(); ++i) {
        int sum = 0;
        for (size_t k = 0; k < ch; ++k) {
            sum += c.samples()[i * ch + k];
        }
        mono[i] = static_cast<int16_t>(sum / static_cast<int>(ch));
    }
    stamp_ns = c.stamp();
    if (rate == speech::kSampleRate) {
        return true;
    }
    auto& r = resamplers_[c.source_id()];
    if (!r || r->input_rate() != rate) {
        r = std::make_unique<speech::Resampler>(static_cast<int>(rate));
    }
    // The first output sample of this chunk left the resampler's filter delay() samples
    // after the samples held back from earlier chunks.
    const double held = r->delay();
    out.clear();
    r->process(mono.data(), mono.size(), out);
    stamp_ns -= static_cast<int64_t>(held * 1e9 / speech::kSampleRate);
    return true;
}

}  // namespace pbi::speech_service
