// Reading 16 kHz mono 16-bit PCM from a WAV or raw stream (a file or standard input).
// WAV: RIFF/WAVE with a PCM (format 1) 16-bit "fmt " chunk; several channels are mixed
// down to mono. Raw: signed 16-bit little-endian mono, no header, at the rate given.
// Other rates than 16 kHz (8 to 192 kHz) are resampled to 16 kHz (libsoxr, medium
// quality) unless resampling is off; then they are refused with a message naming the
// rate (resample with: sox in.wav -r 16000 -c 1 -b 16 out.wav).
#pragma once

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "speech/recognizer.hpp"

namespace pbi::speech {

enum class AudioFormat { kAuto, kWav, kRaw };  // kAuto: WAV if it starts with "RIFF"

inline constexpr int kMinInputRate = 8000;    // Hz
inline constexpr int kMaxInputRate = 192000;  // Hz

// Streaming mono 16-bit resampler from `input_rate` to 16 kHz (libsoxr). Throws
// SpeechError naming the rate if it is outside kMinInputRate..kMaxInputRate.
class Resampler {
public:
    explicit Resampler(int input_rate);
    ~Resampler();
    Resampler(const Resampler&) = delete;
    Resampler& operator=(const Resampler&) = delete;
    // Appends the 16 kHz samples made from `count` more input samples to `out`.
    void process(const int16_t* in, size_t count, std::vector<int16_t>& out);
    // End of input: appends what is still inside the filter.
    void flush(std::vector<int16_t>& out);
    // Output samples not yet delivered (the filter's delay), for time stamps.
    double delay() const;
    int input_rate() const { return rate_; }

private:
    int rate_;
    void* soxr_ = nullptr;
};

// Throws SpeechError naming `name` and the rate unless it is 16 kHz or, with
// `resample`, a rate the Resampler takes.
void check_rate(const std::string& name, long rate, bool resample);

// Parses "auto", "wav" or "raw"; throws SpeechError naming the value otherwise.
AudioFormat parse_audio_format(const std::string& text);

class PcmReader {
public:
    // Reads the header (WAV) from `in`, which is borrowed. `name` is used in messages.
    // Throws SpeechError for a malformed or unsupported header, naming file and field.
    // `raw_rate` is the rate of raw input (a WAV says its own).
    PcmReader(std::istream& in, std::string name, AudioFormat format = AudioFormat::kAuto, bool resample = true,
              int raw_rate = kSampleRate);
    ~PcmReader();
    // Reads up to `max` mono 16 kHz samples; 0 at the end of the data.
    size_t read(int16_t* out, size_t max);
    int channels() const { return channels_; }
    int input_rate() const { return rate_; }  // of the file (before resampling)

private:
    std::istream& in_;
    const std::string name_;
    size_t read_input(int16_t* out, size_t max);  // mono samples at the input rate
    int channels_ = 1;
    int rate_ = kSampleRate;
    uint64_t remaining_ = UINT64_MAX;  // data bytes left (WAV), unbounded for raw
    std::vector<char> pushback_;       // bytes read while sniffing the format
    std::vector<char> buf_;
    std::unique_ptr<Resampler> resampler_;  // when rate_ != 16 kHz
    std::vector<int16_t> resampled_;        // 16 kHz samples not yet returned
    size_t resampled_pos_ = 0;
    bool input_done_ = false;
};

// Whole-file convenience: all samples of a WAV or raw file, at 16 kHz.
std::vector<int16_t> read_audio_file(const std::string& path, AudioFormat format = AudioFormat::kAuto,
                                     bool resample = true, int raw_rate = kSampleRate);

}  // namespace pbi::speech
