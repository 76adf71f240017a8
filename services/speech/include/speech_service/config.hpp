// pbi-speech's configuration: one YAML file (deploy/speech.yaml) and the flags that override
// some of its keys. Read once at start; every error is an app::ConfigError of one line that
// names the file, the line, the key and the value (exit 2).
#pragma once

#include <memory>
#include <string>

#include "speech/recognizer.hpp"
#include "speech/stream.hpp"

namespace pbi::speech_service {

// The flags of pbi-speech that override the config file; an unset one leaves the key as read.
struct SpeechFlags {
    std::string input;          // --input; empty: the config's
    std::string format;         // --format; empty: the config's
    int raw_rate = 0;           // --rate, Hz; 0: the config's raw_rate
    bool realtime = false;      // --realtime; false: the config's
    int wait_subscribers = -1;  // --wait-subscribers; negative: the config's
    std::string log_level;      // --log-level; empty: the config's
};

struct SpeechConfig {
    speech::RecognizerConfig rec;  // the grammar (required) and the confidence model
    speech::VadConfig vad;         // the utterance cutter
    // Where the audio comes from: a WAV/raw file path, "-" (stdin), "topic" (pbi/audio),
    // "pulse[:DEVICE]" or "alsa[:DEVICE]" (a live microphone); audio_source.hpp.
    std::string input = "topic";
    std::string format = "auto";   // auto, wav, raw (file and stdin)
    bool resample = true;          // other rates than 16 kHz: resample (true) or refuse
    int raw_rate = 16000;          // Hz, of raw input (file or stdin)
    bool realtime = false;         // play a file at real time (stdin and topic are paced by their writer)
    std::string source_id;         // SpeechEvent.source_id; default: the file name, "stdin" or the chunk's
    int wait_subscribers = 0;      // wait for this many pbi/speech readers before reading a file
    double wait_timeout = 10;      // s, for wait_subscribers
    double reconnect_s = 0.5;      // s between attempts to open a lost microphone
    std::string log_level = "info";

    // Reads every key above from `path` (keys of `rec` and `vad` as in deploy/speech.yaml,
    // `confidence.*` and `vad.*`), then applies `flags`. `grammar` and `extra_dictionary`
    // are relative to the config file. Throws app::ConfigError for no path, an unreadable
    // file, a wrong type, a value out of range, an unknown key, a --rate outside
    // 8000..192000 Hz, an input that names no source (audio_source.hpp) or a bad format.
    static SpeechConfig load(const std::string& path, const SpeechFlags& flags = {});
};

// The recognizer of `config` (its grammar and models loaded), with one log line naming the
// grammar, its rules and words. Throws app::ConfigError naming what is missing or malformed.
std::unique_ptr<speech::Recognizer> load_recognizer(const SpeechConfig& config);

}  // namespace pbi::speech_service
