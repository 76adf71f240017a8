// pbi-speech's side of the bus: the SpeechEvent of an utterance and the one writer of
// pbi/speech. (Its reader of pbi/audio is the topic source's, audio_source.hpp.)
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "bus/bus.hpp"
#include "speech/stream.hpp"

namespace pbi::speech_service {

// The event of a final utterance: id "<source_id>-<seq>", words with their own confidences.
msg::SpeechEvent to_event(const speech::Utterance& u, const std::string& source_id, uint64_t seq);

// Writes pbi/speech. Not thread-safe: one thread publishes (SpeechService's).
class SpeechWriter {
public:
    // `participant` is borrowed and must outlive the writer.
    explicit SpeechWriter(bus::Participant& participant);
    // One event per final utterance, each logged (`utterance source=... text=...
    // delay_ms=...`, delay from the utterance's end to `now_ns`) and printed on stdout as
    // `EVENT <id> accepted|rejected <parse> <words>`; partials are only logged at debug. A
    // refused write is named in the log line; nothing is thrown.
    void publish(const std::vector<speech::Utterance>& utterances, const std::string& source_id, int64_t now_ns);
    // Waits (at most 2 s) until the readers have every event published, if any was.
    void flush();
    // True once `count` readers of pbi/speech are matched; false after `timeout`.
    bool wait_for_readers(std::size_t count, std::chrono::nanoseconds timeout) const;

private:
    bus::Publisher<msg::SpeechEvent> pub_;
    uint64_t seq_ = 0;  // events written, for their ids
};

}  // namespace pbi::speech_service
