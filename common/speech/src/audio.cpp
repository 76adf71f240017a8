#include "speech/audio.hpp"

#include <cstring>
#include <fstream>

#include <soxr.h>

namespace pbi::speech {
namespace {

uint32_t le32(const char* p)
{
    const auto* u = reinterpret_cast<const unsigned char*>(p);
    return u[0] | (u[1] << 8) | (u[2] << 16) | (static_cast<uint32_t>(u[3]) << 24);
}
uint16_t le16(const char* p)
{
    const auto* u = reinterpret_cast<const unsigned char*>(p);
    return static_cast<uint16_t>(u[0] | (u[1] << 8));
}

}  // namespace

void check_rate(const std::string& name, long rate, bool resample)
{
    if (rate == kSampleRate) {
        return;
    }
    if (!resample) {
        throw SpeechError(name + ": sample rate " + std::to_string(rate) +
                          " Hz; 16000 Hz needed and resampling is off (resample: true, or sox in.wav -r 16000 out.wav)");
    }
    if (rate < kMinInputRate || rate > kMaxInputRate) {
        throw SpeechError(name + ": sample rate " + std::to_string(rate) + " Hz is outside " +
                          std::to_string(kMinInputRate) + ".." + std::to_string(kMaxInputRate) + " Hz");
    }
}

Resampler::Resampler(int input_rate) : rate_(input_rate)
{
    check_rate("resampler", input_rate, true);
    soxr_error_t error = nullptr;
    const soxr_io_spec_t io = soxr_io_spec(SOXR_INT16_I, SOXR_INT16_I);
    const soxr_quality_spec_t q = soxr_quality_spec(SOXR_MQ, 0);
    soxr_ = soxr_create(input_rate, kSampleRate, 1, &error, &io, &q, nullptr);
    if (soxr_ == nullptr || error != nullptr) {
        throw SpeechError("resampler " + std::to_string(input_rate) + " Hz -> 16000 Hz: " + soxr_strerror(error));
    }
}

Resampler::~Resampler() { soxr_delete(static_cast<soxr_t>(soxr_)); }

void Resampler::process(const int16_t* in, size_t count, std::vector<int16_t>& out)
{
    auto* s = static_cast<soxr_t>(soxr_);
    size_t used_total = 0;
    do {
        const size_t room = (count - used_total) * kSampleRate / static_cast<size_t>(rate_) + 64;
        const size_t old = out.size();
        out.resize(old + room);
        size_t used = 0, made = 0;
        soxr_process(s, in + used_total, count - used_total, &used, out.data() + old, room, &made);
        out.resize(old + made);
        used_total += used;
        if (used == 0 && made == 0) {
            break;
        }
    } while (used_total < count);
}

void Resampler::flush(std::vector<int16_t>& out)
{
    auto* s = static_cast<soxr_t>(soxr_);
    for (;;) {
        const size_t old = out.size();
        out.resize(old + 1024);
        size_t made = 0;
        soxr_process(s, nullptr, 0, nullptr, out.data() + old, 1024, &made);
        out.resize(old + made);
        if (made == 0) {
            return;
        }
    }
}

double Resampler::delay() const { return soxr_delay(static_cast<soxr_t>(soxr_)); }

AudioFormat parse_audio_format(const std::string& text)
{
    if (text == "auto") {
        return AudioFormat::kAuto;
    }
    if (text == "wav") {
        return AudioFormat::kWav;
    }
    if (text == "raw") {
        return AudioFormat::kRaw;
    }
    throw SpeechError("audio format '" + text + "' is not one of auto, wav, raw");
}

PcmReader::~PcmReader() = default;

PcmReader::PcmReader(std::istream& in, std::string name, AudioFormat format, bool resample, int raw_rate)
    : in_(in), name_(std::move(name))
{
    char head[12];
    in_.read(head, sizeof head);
    const auto got = static_cast<size_t>(in_.gcount());
    const bool riff = got == sizeof head && std::memcmp(head, "RIFF", 4) == 0;
    if (format == AudioFormat::kRaw || (format == AudioFormat::kAuto && !riff)) {
        pushback_.assign(head, head + got);
        check_rate(name_ + " (raw)", raw_rate, resample);
        rate_ = raw_rate;
        if (rate_ != kSampleRate) {
            resampler_ = std::make_unique<Resampler>(rate_);
        }
        return;
    }
    if (!riff || std::memcmp(head + 8, "WAVE", 4) != 0) {
        throw SpeechError(name_ + ": not a WAV file (no RIFF/WAVE header)");
    }
    bool have_fmt = false;
    for (;;) {
        char chunk[8];
        in_.read(chunk, sizeof chunk);
        if (in_.gcount() != sizeof chunk) {
            throw SpeechError(name_ + ": WAV file ends before its \"data\" chunk");
        }
        const uint32_t size = le32(chunk + 4);
        const std::string id(chunk, 4);
        if (id == "fmt ") {
            if (size < 16 || size > 4096) {
                throw SpeechError(name_ + ": WAV \"fmt \" chunk of " + std::to_string(size) + " bytes");
            }
            std::vector<char> fmt(size + (size & 1));
            in_.read(fmt.data(), static_cast<std::streamsize>(fmt.size()));
            if (static_cast<size_t>(in_.gcount()) != fmt.size()) {
                throw SpeechError(name_ + ": WAV \"fmt \" chunk is truncated");
            }
            const uint16_t tag = le16(fmt.data());
            channels_ = le16(fmt.data() + 2);
            const uint32_t rate = le32(fmt.data() + 4);
            const uint16_t bits = le16(fmt.data() + 14);
            const bool extensible = tag == 0xFFFE && size >= 26 && le16(fmt.data() + 24) == 1;
            if (tag != 1 && !extensible) {
                throw SpeechError(name_ + ": WAV format tag " + std::to_string(tag) + " is not PCM (1)");
            }
            if (bits != 16) {
                throw SpeechError(name_ + ": WAV has " + std::to_string(bits) +
                                  " bits per sample; 16 needed (sox in.wav -b 16 out.wav)");
            }
            check_rate(name_, static_cast<long>(rate), resample);
            rate_ = static_cast<int>(rate);
            if (channels_ < 1 || channels_ > 16) {
                throw SpeechError(name_ + ": WAV has " + std::to_string(channels_) + " channels");
            }
            have_fmt = true;
        } else if (id == "data") {
            if (!have_fmt) {
                throw SpeechError(name_ + ": WAV \"data\" chunk before \"fmt \"");
            }
            remaining_ = size == 0xFFFFFFFFu || size == 0 ? UINT64_MAX : size;  // streamed WAVs
            if (rate_ != kSampleRate) {
                resampler_ = std::make_unique<Resampler>(rate_);
            }
            return;
        } else {
            in_.ignore(static_cast<std::streamsize>(size + (size & 1)));
        }
    }
}

size_t PcmReader::read(int16_t* out, size_t max)
{
    if (!resampler_) {
        return read_input(out, max);
    }
    while (resampled_.size() - resampled_pos_ < max && !input_done_) {
        if (resampled_pos_ > 0) {
            resampled_.erase(resampled_.begin(), resampled_.begin() + static_cast<std::ptrdiff_t>(resampled_pos_));
            resampled_pos_ = 0;
        }
        int16_t in[2048];
        const size_t n = read_input(in, 2048);
        if (n == 0) {
            resampler_->flush(resampled_);
            input_done_ = true;
        } else {
            resampler_->process(in, n, resampled_);
        }
    }
    const size_t n = std::min(max, resampled_.size() - resampled_pos_);
    if (n > 0) {
        std::memcpy(out, resampled_.data() + resampled_pos_, n * sizeof(int16_t));
    }
    resampled_pos_ += n;
    return n;
}

size_t PcmReader::read_input(int16_t* out, size_t max)
{
    const size_t frame_bytes = 2 * static_cast<size_t>(channels_);
    size_t want = max * frame_bytes;
    if (remaining_ != UINT64_MAX) {
        want = std::min<uint64_t>(want, remaining_ - remaining_ % frame_bytes);
    }
    buf_.resize(want);
    size_t have = std::min(pushback_.size(), want);
    if (have > 0) {  // memcpy from an empty vector's null data() is undefined even for 0 bytes
        std::memcpy(buf_.data(), pushback_.data(), have);
    }
    pushback_.erase(pushback_.begin(), pushback_.begin() + static_cast<std::ptrdiff_t>(have));
    while (have < want && in_) {
        in_.read(buf_.data() + have, static_cast<std::streamsize>(want - have));
        have += static_cast<size_t>(in_.gcount());
    }
    const size_t n = have / frame_bytes;
    if (remaining_ != UINT64_MAX) {
        remaining_ -= n * frame_bytes;
    }
    for (size_t i = 0; i < n; ++i) {
        int sum = 0;
        for (int c = 0; c < channels_; ++c) {
            sum += static_cast<int16_t>(le16(buf_.data() + i * frame_bytes + 2 * static_cast<size_t>(c)));
        }
        out[i] = static_cast<int16_t>(sum / channels_);
    }
    return n;
}

std::vector<int16_t> read_audio_file(const std::string& path, AudioFormat format, bool resample, int raw_rate)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw SpeechError(path + ": cannot open the audio file");
    }
    PcmReader reader(in, path, format, resample, raw_rate);
    std::vector<int16_t> all;
    int16_t block[4096];
    while (const size_t n = reader.read(block, 4096)) {
        all.insert(all.end(), block, block + n);
    }
    return all;
}

}  // namespace pbi::speech
