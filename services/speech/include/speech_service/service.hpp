// pbi-speech: spoken commands (thesis 4.3) to SpeechEvents.
//
// Reads:  audio from the one source config.input names (audio_source.hpp): a WAV/raw file,
//         "-" for standard input, "topic" for pbi/audio (AudioChunk), "pulse[:DEVICE]" or
//         "alsa[:DEVICE]" for a live microphone (reopened when lost). Other rates than
//         16 kHz are resampled (`resample: true`) or refused with a message naming the rate.
// Writes: pbi/speech (SpeechEvent) once per utterance, accepted or rejected (accepted is
//         false for speech outside the grammar); words with system-clock times.
// Before the first sample nothing is published. A file or stdin source ends at its end,
// after the events are acknowledged; the topic and a microphone run until SIGINT/SIGTERM.
// Times: a file/stdin stream starts at the system clock when its first sample is read and
// advances by the sample count (played at real time with `realtime: true`); pbi/audio
// carries the capture time of each chunk; a microphone's block is stamped when it was
// captured (the read's return minus the device's latency and the block's length).
// On stdout: `STREAM <source> start_ns=<t>` when a file, stdin or microphone stream starts,
// `EVENT <id> accepted|rejected <parse> <words>` per event, `RECONNECTED <source> count=N`
// when a lost microphone is back.
#pragma once

#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "speech/recognizer.hpp"
#include "speech_service/bus_adapter.hpp"
#include "speech_service/config.hpp"

namespace pbi::speech_service {

class SpeechService {
public:
    // `recognizer` (load_recognizer) and `participant` are borrowed and must outlive the
    // service. Creates the pbi/speech writer; the source is opened by run().
    SpeechService(const SpeechConfig& config, speech::Recognizer& recognizer, bus::Participant& participant);

    // Opens the source, waits for `wait_subscribers` readers when the source ends by
    // itself, then decodes until the input ends or SIGINT/SIGTERM: the utterance in
    // progress is ended, the readers get up to 2 s to acknowledge every event, one line is
    // logged, and 0 is returned. Throws app::ConfigError when the source cannot be opened
    // or a file cannot be read (exit 2).
    int run(app::ShutdownSignal& stop);

private:
    const SpeechConfig config_;
    speech::Recognizer& recognizer_;
    bus::Participant& participant_;
    SpeechWriter out_;
};

}  // namespace pbi::speech_service
