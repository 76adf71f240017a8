// The sources behind audio_source.hpp's table (private to the library), and what they share:
// the block size, the clock they stamp with, the name of their stream.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "speech_service/audio_source.hpp"

namespace pbi::speech_service::detail {

inline constexpr size_t kBlock = 320;  // samples read at a time: 20 ms at 16 kHz

inline int64_t system_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// The config's source_id, else the source's own name for its stream.
inline std::string stream_name(const SpeechConfig& config, const std::string& own)
{
    return config.source_id.empty() ? own : config.source_id;
}

// A file path, or "-" for standard input (file_source.cpp).
std::unique_ptr<AudioSource> open_file(const SpeechConfig& config, const std::string& path,
                                       const SourceContext& context);
// pbi/audio (topic_source.cpp).
std::unique_ptr<AudioSource> open_topic(const SpeechConfig& config, const std::string& unused,
                                        const SourceContext& context);
// A PulseAudio or ALSA microphone, DEVICE possibly empty (microphone_source.cpp).
std::unique_ptr<AudioSource> open_pulse(const SpeechConfig& config, const std::string& device,
                                        const SourceContext& context);
std::unique_ptr<AudioSource> open_alsa(const SpeechConfig& config, const std::string& device,
                                       const SourceContext& context);

}  // namespace pbi::speech_service::detail
