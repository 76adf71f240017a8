// Where pbi-speech's audio comes from: one interface, five sources, chosen by the name in
// the config's `input`:
//
//   input              source                                           pumped
//   a file path        a WAV or raw file (format, raw_rate, realtime)   pulled, ends at its end
//   -                  standard input, WAV or raw                       pulled, ends at its end
//   topic              pbi/audio (AudioChunk), one microphone at a time  watched (an Inbox's fd)
//   pulse[:DEVICE]     a PulseAudio microphone (a source name)           pulled, reopened when lost
//   alsa[:DEVICE]      an ALSA microphone (a PCM name, "default")        pulled, reopened when lost
//
// The one shape. A source hands 16 kHz mono blocks to an AudioSink (SpeechService's
// decoder) from pump(), which delivers what is ready and says what comes next. There are
// two ways to be ready, and a source says which by fd():
//   - watched (fd() >= 0, the topic): samples arrive on a middleware thread and wait in an
//     Inbox; SpeechService pumps the source on app::ServiceLoop whenever the fd is readable,
//     until SIGINT/SIGTERM;
//   - pulled (fd() < 0, a file, stdin, a microphone): pump() blocks for one 20 ms block in
//     the read itself (the sound library's call, or a file read that also wakes on the
//     shutdown fd) and returns; SpeechService checks the signal between pumps, waiting the
//     `wait` pump asked for (real-time pacing of a file, the reconnect delay of a lost
//     microphone). These are not on app::ServiceLoop because a device read has no fd to
//     watch and a file ends by itself, which ServiceLoop (it runs until a signal) cannot say.
// Either way the decoder runs on the one thread that calls pump(), and at the end
// SpeechService calls close() (the utterances in progress end) and logs summary().
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "speech_service/config.hpp"

namespace pbi::bus {
class Participant;
}

namespace pbi::speech_service {

// 16 kHz mono samples of one stream, the first captured at `stamp_ns` (system clock).
struct AudioBlock {
    const std::string& source;         // the stream's name, SpeechEvent.source_id
    std::span<const int16_t> samples;  // borrowed for the call
    int64_t stamp_ns = 0;
};

// What a source feeds. Called on the thread that pumps the source.
class AudioSink {
public:
    virtual ~AudioSink() = default;
    // A stream starts; `start_ns` is its clock anchor (system clock).
    virtual void begin(const std::string& source, int64_t start_ns) = 0;
    virtual void audio(const AudioBlock& block) = 0;
    // The stream's audio stops (the input ended, the microphone was lost, shutdown): the
    // utterance in progress ends. The stream may go on later (a microphone back).
    virtual void end(const std::string& source) = 0;
};

// What SpeechService does after a pump.
struct Pumped {
    enum class Then {
        kAgain,    // pump again after `wait` (the shutdown signal cuts the wait short)
        kEnded,    // the input is over
        kStopped,  // a blocked read gave up because the shutdown signal arrived
    };
    Then then = Then::kAgain;
    std::chrono::nanoseconds wait{0};
};

class AudioSource {
public:
    virtual ~AudioSource() = default;
    // Readable when pump() has something to deliver (watched), or -1 (pulled).
    virtual int fd() const = 0;
    // Whether the input ends by itself (a file, stdin): its events would be lost if nobody
    // listened yet, so SpeechService first waits for `wait_subscribers` readers.
    virtual bool ends() const = 0;
    // Delivers what is ready to `sink`. Throws speech::SpeechError when the input cannot be
    // read any more in a way no retry mends (a malformed file).
    virtual Pumped pump(AudioSink& sink) = 0;
    // Ends every stream this source started (sink.end for each).
    virtual void close(AudioSink& sink) = 0;
    // The last log line, after `signal` (0: the input ended by itself).
    virtual std::string summary(int signal) const = 0;
};

// What a source may need of the service, borrowed for the source's lifetime.
struct SourceContext {
    int stop_fd = -1;                       // readable at SIGINT/SIGTERM (app::ShutdownSignal::fd)
    bus::Participant* participant = nullptr;  // for "topic"; null: "topic" cannot be opened
};

// A source by name. `name` is matched exactly, or as a prefix before ':' when the source
// takes a device; the file source takes any path that exists.
struct AudioInput {
    std::string_view name;   // "-", "topic", "pulse", "alsa"; "" for a file path
    std::string_view usage;  // as messages show it: "pulse[:DEVICE]"
    bool takes_device;       // "name:DEVICE" accepted
    // Opens the source; `argument` is the DEVICE (may be empty) or the file path.
    std::unique_ptr<AudioSource> (*open)(const SpeechConfig& config, const std::string& argument,
                                         const SourceContext& context);
};

// Every source, the file source last.
const std::vector<AudioInput>& audio_inputs();

// Which source `input` names, and its argument.
struct InputChoice {
    const AudioInput* input = nullptr;
    std::string argument;
};
// Throws app::ConfigError for an input that is neither a source's name nor an existing
// file, listing the names: "input 'x': no such file (or '-', 'topic', 'pulse[:DEVICE]',
// 'alsa[:DEVICE]')"; for "mic" it says what a microphone is called, after `where` (the
// config's file:line: key 'input': ).
InputChoice select_input(const std::string& input, const std::string& where = "");

// The source of config.input, opened: a file and its header read, a microphone connected.
// Throws app::ConfigError when it cannot be (no such device, a file that is no WAV, no
// participant for "topic").
std::unique_ptr<AudioSource> open_audio_source(const SpeechConfig& config, const SourceContext& context);

}  // namespace pbi::speech_service
