#include "speech/audio.hpp"

#include <cstring>
#include <fstream>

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

PcmReader::PcmReader(std::istream& in, std::string name, AudioFormat format) : in_(in), name_(std::move(name))
{
    char head[12];
    in_.read(head, sizeof head);
    const auto got = static_cast<size_t>(in_.gcount());
    const bool riff = got == sizeof head && std::memcmp(head, "RIFF", 4) == 0;
    if (format == AudioFormat::kRaw || (format == AudioFormat::kAuto && !riff)) {
        pushback_.assign(head, head + got);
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
            if (rate != static_cast<uint32_t>(kSampleRate)) {
                throw SpeechError(name_ + ": sample rate " + std::to_string(rate) +
                                  " Hz; 16000 Hz needed (sox in.wav -r 16000 out.wav)");
            }
            if (channels_ < 1 || channels_ > 16) {
                throw SpeechError(name_ + ": WAV has " + std::to_string(channels_) + " channels");
            }
            have_fmt = true;
        } else if (id == "data") {
            if (!have_fmt) {
                throw SpeechError(name_ + ": WAV \"data\" chunk before \"fmt \"");
            }
            remaining_ = size == 0xFFFFFFFFu || size == 0 ? UINT64_MAX : size;  // streamed WAVs
            return;
        } else {
            in_.ignore(static_cast<std::streamsize>(size + (size & 1)));
        }
    }
}

size_t PcmReader::read(int16_t* out, size_t max)
{
    const size_t frame_bytes = 2 * static_cast<size_t>(channels_);
    size_t want = max * frame_bytes;
    if (remaining_ != UINT64_MAX) {
        want = std::min<uint64_t>(want, remaining_ - remaining_ % frame_bytes);
    }
    buf_.resize(want);
    size_t have = std::min(pushback_.size(), want);
    std::memcpy(buf_.data(), pushback_.data(), have);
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

std::vector<int16_t> read_audio_file(const std::string& path, AudioFormat format)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw SpeechError(path + ": cannot open the audio file");
    }
    PcmReader reader(in, path, format);
    std::vector<int16_t> all;
    int16_t block[4096];
    while (const size_t n = reader.read(block, 4096)) {
        all.insert(all.end(), block, block + n);
    }
    return all;
}

}  // namespace pbi::speech
