// Reading 16 kHz mono 16-bit PCM from a WAV or raw stream (a file or standard input).
// WAV: RIFF/WAVE with a PCM (format 1) 16-bit "fmt " chunk; several channels are mixed
// down to mono. Any rate other than 16 kHz is refused with a message naming the rate
// (resample with: sox in.wav -r 16000 -c 1 -b 16 out.wav). Raw: signed 16-bit
// little-endian mono at 16 kHz, no header.
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "speech/recognizer.hpp"

namespace pbi::speech {

enum class AudioFormat { kAuto, kWav, kRaw };  // kAuto: WAV if it starts with "RIFF"

// Parses "auto", "wav" or "raw"; throws SpeechError naming the value otherwise.
AudioFormat parse_audio_format(const std::string& text);

class PcmReader {
public:
    // Reads the header (WAV) from `in`, which is borrowed. `name` is used in messages.
    // Throws SpeechError for a malformed or unsupported header, naming file and field.
    PcmReader(std::istream& in, std::string name, AudioFormat format = AudioFormat::kAuto);
    // Reads up to `max` mono samples; 0 at the end of the data.
    size_t read(int16_t* out, size_t max);
    int channels() const { return channels_; }

private:
    std::istream& in_;
    const std::string name_;
    int channels_ = 1;
    uint64_t remaining_ = UINT64_MAX;  // data bytes left (WAV), unbounded for raw
    std::vector<char> pushback_;       // bytes read while sniffing the format
    std::vector<char> buf_;
};

// Whole-file convenience: all samples of a WAV or raw file.
std::vector<int16_t> read_audio_file(const std::string& path, AudioFormat format = AudioFormat::kAuto);

}  // namespace pbi::speech
