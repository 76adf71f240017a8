// A live microphone through PulseAudio's simple API: 16 kHz mono signed 16-bit
// little-endian, converted by the PulseAudio server from whatever the device delivers.
// The server is PulseAudio's default ($PULSE_SERVER, the user's session) unless one is
// given; the device is a source name (e.g. "alsa_input.pci-0000_00_1f.3.analog-stereo" or
// "null.monitor"; `pactl list short sources`), the default source when empty.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "microphone.hpp"

namespace pbi::speech_service {

class PulseSource : public Microphone {
public:
    // Connects and starts recording; throws speech::SpeechError naming the device and
    // PulseAudio's reason.
    PulseSource(const std::string& device, const std::string& stream_name);
    ~PulseSource() override;
    PulseSource(const PulseSource&) = delete;
    PulseSource& operator=(const PulseSource&) = delete;
    // Blocks until `count` samples are recorded; throws SpeechError on a lost connection.
    void read(int16_t* out, size_t count) override;
    // The recording latency (samples captured but not yet read), ns; 0 if unknown.
    int64_t latency_ns() override;
    const std::string& device() const { return device_; }

private:
    std::string device_;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace pbi::speech_service
