// The audio sources of pbi-speech and the SpeechEvent conversion (no decoding in here).
//   - a WAV or raw file, or standard input ("-"): read through FdStream, whose reads
//     wait on the data and on the shutdown fd together, so SIGTERM ends a blocked read;
//   - the pbi/audio topic: AudioChunks queued by the DDS callback (AudioInbox), taken by
//     the main loop (pollable fd), resampled to 16 kHz if need be (ChunkConverter);
//   - a PulseAudio microphone: pulse.hpp.
#pragma once

#include <unistd.h>

#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <streambuf>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "app/inbox.hpp"

#include "speech/audio.hpp"
#include "speech/stream.hpp"

namespace pbi::speech_service {

// A read-only streambuf on a file descriptor; underflow() polls `fd` and `stop_fd` and
// reports end of file once `stop_fd` is readable. Borrowed fds, not closed here.
class FdStreambuf : public std::streambuf {
public:
    FdStreambuf(int fd, int stop_fd) : fd_(fd), stop_fd_(stop_fd) {}
    bool stopped() const { return stopped_; }

protected:
    int_type underflow() override;

private:
    int fd_;
    int stop_fd_;
    bool stopped_ = false;
    char buf_[8192];
};

// Thread-safe queue of AudioChunks with a pollable eventfd.
using AudioInbox = app::Inbox<msg::AudioChunk>;

// The entry gate of pbi/audio: the field and value of the first absurd one, if any (a
// rate outside kMinInputRate..kMaxInputRate, channels 0 or above kMaxChannels, no samples,
// samples not a whole number of frames, more than kMaxChunkSeconds of audio, a negative
// stamp). pbi-speech refuses such a chunk (app::Refusals: counted, one warning line).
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

msg::SpeechEvent to_event(const speech::Utterance& u, const std::string& source_id, uint64_t seq);

}  // namespace pbi::speech_service
