// Where pbi/audio enters pbi-speech (the topic source, audio_source.hpp): the plausibility
// check of an AudioChunk and its conversion to the decoder's 16 kHz mono. No DDS in here.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "speech/audio.hpp"

namespace pbi::speech_service {

// The field and value of the first absurd one, if any (a rate outside
// kMinInputRate..kMaxInputRate, channels 0 or above kMaxChannels, no samples, samples not a
// whole number of frames, more than kMaxChunkSeconds of audio, a negative stamp). pbi-speech
// refuses such a chunk (app::Refusals, counted per field: one warning line).
inline constexpr int kMaxChannels = 32;
inline constexpr double kMaxChunkSeconds = 10.0;
std::optional<std::string> absurd_chunk(const msg::AudioChunk& c);

// Mono 16 kHz samples of a chunk, or an error naming the source and the rate/channels.
// Other rates are resampled (one Resampler per source, kept across chunks) when
// `resample` is set; `stamp_ns` is then moved back by the resampler's delay.
class ChunkConverter {
public:
    explicit ChunkConverter(bool resample) : resample_(resample) {}
    bool convert(const msg::AudioChunk& c, std::vector<int16_t>& out, int64_t& stamp_ns, std::string& error);

private:
    bool resample_;
    std::vector<int16_t> mono_;
    std::map<std::string, std::unique_ptr<speech::Resampler>> resamplers_;
};

}  // namespace pbi::speech_service
