// A live microphone through ALSA: 16 kHz mono signed 16-bit little-endian, 100 ms of
// buffer. DEVICE is an ALSA PCM name ("default", "plughw:1,0", "sysdefault:CARD=USB", or
// a PCM of ~/.asoundrc); a "plug" PCM converts from what the card delivers, a bare "hw:"
// one must support 16 kHz mono itself. Overruns are recovered (snd_pcm_recover) and the
// read goes on; a device that goes away throws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "microphone.hpp"

namespace pbi::speech_service {

class AlsaSource : public Microphone {
public:
    // Opens the capture PCM and sets its parameters; throws speech::SpeechError naming the
    // device and ALSA's reason.
    explicit AlsaSource(const std::string& device);
    ~AlsaSource() override;
    AlsaSource(const AlsaSource&) = delete;
    AlsaSource& operator=(const AlsaSource&) = delete;
    void read(int16_t* out, size_t count) override;
    int64_t latency_ns() override;

private:
    std::string device_;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace pbi::speech_service
