// A live microphone of pbi-speech: 16 kHz mono signed 16-bit samples, read in blocks.
// Two kinds: PulseAudio (pulse.hpp) and ALSA (alsa.hpp). A read that fails because the
// sound server or device went away throws speech::SpeechError; the microphone source
// (microphone_source.cpp) then ends the utterance in progress and opens it again until it
// is back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pbi::speech_service {

class Microphone {
public:
    virtual ~Microphone() = default;
    // Blocks until `count` samples are recorded; throws SpeechError when the source is lost.
    virtual void read(int16_t* out, size_t count) = 0;
    // The recording latency (samples captured but not yet read), ns; 0 if unknown.
    virtual int64_t latency_ns() = 0;
};

}  // namespace pbi::speech_service
