// Streaming recognition: an energy voice-activity detector splits a 16 kHz mono stream
// into utterances and feeds each, as it arrives, to a Recognizer, so that the result is
// ready a hangover after the speech ends. Word times are put on the caller's clock: each
// push() says when its first sample was captured (system clock, ns), and sample i after
// that is at stamp + i / 16 kHz. No clock is read in here.
//
// VAD: per 10 ms frame, energy E = 10 log10(mean(x^2) + 1) dB. The noise floor follows
// E down at once and up by floor_rise_db_per_s while no speech is detected; and when even
// the quietest frame of the last floor_window_s lies threshold_db above it, the floor is
// raised to that frame (minimum statistics): a room that got louder at once (a vacuum
// switched on) would otherwise be one endless utterance, whose loud frames never let the
// floor rise. A frame is
// loud when E > max(floor + threshold_db, min_speech_db) in silence, and, with hysteresis,
// when E > max(floor + release_db, min_speech_db) in speech: the quiet ends of words in
// noise (the floor high, min_speech_db below it) stay in the utterance. onset_s of consecutive loud
// frames start an utterance (preroll_s of audio before them is included); hangover_s of
// consecutive quiet frames end it; max_utterance_s cuts it.
//
// Endpointing: an utterance ends sooner, after early_hangover_s of quiet, when the
// decoder's partial hypothesis at that point is a sentence of the grammar that no word
// could continue ("go there", "program one"; not "go", which "go there" continues, nor
// "yellow robot"). Such a pause cannot be the middle of a command; any other pause must
// last hangover_s. The decoder lags the audio by a few frames, so a last word not yet
// finished leaves the hypothesis incomplete and the longer hangover applies. One-word
// sentences ("accept") do not end early (early_min_words 2): the first word of a longer
// command is often heard as one ("execute ..." as "accept" in noise). The parses in
// early_parses end early whatever their length: "stop", which must not wait, and whose
// false start costs a pause of the robot, not a wrong motion. So does an utterance in
// which the keyphrase search (recognizer.hpp) has heard its phrase.
//
// Not thread-safe; single consumer.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "speech/recognizer.hpp"

namespace pbi::speech {

struct VadConfig {
    double threshold_db = 12.0;        // above the noise floor, dB: starts speech
    double release_db = 9.0;           // above the noise floor, dB: keeps speech going
    double min_speech_db = 30.0;       // absolute floor for "loud", dB (rms ~ 32 of 32768)
    double floor_rise_db_per_s = 3.0;  // noise floor adaptation upwards, dB/s
    double floor_window_s = 3.0;       // a floor this long unbroken is the new floor, s (0: off)
    double onset_s = 0.05;             // loud time that starts an utterance, s
    double hangover_s = 0.25;          // quiet time that ends it, s
    double early_hangover_s = 0.1;     // ... when the hypothesis is a final sentence, s (0: off)
    int early_min_words = 2;           // ... of at least this many words
    std::vector<std::string> early_parses = {"stop"};  // ... or of these parses, of any length
    double preroll_s = 0.2;            // audio kept before the onset, s
    double max_utterance_s = 10.0;     // longer utterances are cut, s
    double partial_interval_s = 0.3;   // partial hypotheses at most this often, s (0: none)
};

struct TimedWord {
    std::string text;
    int64_t start_ns = 0;
    int64_t end_ns = 0;
    double confidence = 0;  // the word's own (Recognizer word score), 0..1
};

struct Utterance {
    bool final = true;            // false: a partial hypothesis while speaking
    int64_t start_ns = 0;         // first loud frame (final) or utterance start (partial)
    int64_t end_ns = 0;           // end of the last loud frame
    int64_t start_sample = 0;     // stream sample index of start_ns
    int64_t end_sample = 0;       // stream sample index of end_ns
    std::vector<TimedWord> words;  // empty for partials
    std::string text;
    std::string parse;
    double score_per_frame = 0;
    Features features;
    double confidence = 0;
    bool accepted = false;
    bool keyphrase_heard = false;  // accepted as the keyphrase by keyword spotting (recognizer.hpp)
};

// The voice-activity detector alone (testable without a decoder).
class EnergyVad {
public:
    enum class Edge { kNone, kStart, kEnd };
    explicit EnergyVad(const VadConfig& config);
    // Classifies the next frame of kSamplesPerFrame samples. kStart on the frame that
    // completes the onset (the utterance began onset_frames()-1 frames earlier); kEnd on
    // the frame that completes the hangover (the last loud frame was hangover_frames()
    // frames earlier).
    Edge frame(const int16_t* samples);
    bool in_speech() const { return in_speech_; }
    // Back to silence (after a forced cut), keeping the noise floor.
    void reset();
    int onset_frames() const { return onset_; }
    int hangover_frames() const { return hangover_; }
    // Consecutive quiet frames so far in speech (0 in silence).
    int quiet_run() const { return in_speech_ ? run_ : 0; }
    double floor_db() const { return floor_; }
    static double energy_db(const int16_t* samples, int count);

private:
    const VadConfig config_;
    const int onset_;
    const int hangover_;
    const int64_t window_;  // floor_window_s in frames (0: off)
    int64_t frames_ = 0;    // frames classified
    std::deque<std::pair<int64_t, double>> window_min_;  // (frame, E), E increasing: the window's minima
    double floor_ = -1;  // < 0: not yet initialised
    bool in_speech_ = false;
    int run_ = 0;  // consecutive loud (silence state) or quiet (speech state) frames
};

class StreamRecognizer {
public:
    // `recognizer` is borrowed and must outlive this object.
    StreamRecognizer(Recognizer& recognizer, const VadConfig& vad);

    // Appends samples whose first was captured at `stamp_ns`; returns the utterances
    // (and partials) completed by them, in order.
    std::vector<Utterance> push(const int16_t* samples, size_t count, int64_t stamp_ns);
    // End of stream: completes an utterance in progress (returns it, if any).
    std::vector<Utterance> finish();

    int64_t samples_seen() const { return total_; }
    bool in_speech() const { return vad_.in_speech(); }

private:
    void process_frame(const int16_t* frame, std::vector<Utterance>& out);
    Utterance close_utterance(int64_t last_loud_end_sample);
    bool early_final(const std::vector<std::string>& words) const;
    int64_t time_of(int64_t sample) const;

    Recognizer& rec_;
    const VadConfig config_;
    EnergyVad vad_;
    std::vector<int16_t> pending_;      // < one frame, not yet classified
    std::deque<int16_t> preroll_;       // recent quiet audio
    const size_t preroll_samples_;
    int64_t total_ = 0;                 // samples classified so far
    int64_t anchor_sample_ = 0;         // sample index of anchor_ns_
    int64_t anchor_ns_ = 0;
    int64_t utt_origin_ = 0;            // stream sample of the decoder's first sample
    int64_t utt_start_ = 0;             // first loud sample
    int64_t last_partial_ = 0;          // sample index of the last partial
    const int early_frames_;            // early_hangover_s in frames (0: off)
    std::string last_partial_text_;
};

}  // namespace pbi::speech
