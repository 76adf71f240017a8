// pbi::speech: command recognition with PocketSphinx 0.8 (thesis 4.3; Sphinx-II there).
//
// A Recognizer decodes one utterance (16 kHz mono 16-bit PCM) against the JSGF command
// grammar and, in parallel, against a free phone loop (allphone search with the en-us
// phonetic language model). The grammar alone always finds some command, and its
// posterior is 1.0 by construction; the phone loop is the "anything at all" hypothesis.
// The per-frame log score difference
//     d = (score(grammar path) - score(phone loop)) / frames        [natural log units]
// is near zero when the grammar explains the audio about as well as unconstrained
// phones, and strongly negative for speech outside the grammar. The confidence is the
// logistic of
//     z = (d - confidence_offset) / confidence_scale
//         + w_min_word * min_word + w_word_mean * word_mean + w_filler * filler_excess
//         + w_phones * (phone_ratio - 1)
// and an utterance is accepted when confidence >= confidence_threshold (all in config;
// with the three weights 0 it is the logistic of d alone). The other features:
//   min_word      the lowest per-word score (below), nat/frame: a word forced onto speech
//                 it does not fit, which the utterance average dilutes with silence;
//   word_mean     the word scores' frame-weighted mean, nat/frame;
//   filler_excess (frames the grammar path spends in silence/noise fillers - frames the
//                 phone loop spends in SIL/noise phones) / frames: speech the grammar
//                 could only explain as noise;
//   phone_ratio   phones of the grammar words / speech phones of the phone loop.
// pbi-bench-speech fits the weights (a logistic regression on a training split of its
// corpus) and reports rejection on the test split (held out only with --fit-voices; its
// README names which figures are in-sample).
//
// Per-word score: over each word's frames, (grammar acoustic score of the word - phone
// loop acoustic score of the same frames, its phones prorated by overlap) / frames, both
// without language scores; a word that fits its audio about as well as free phones
// scores near 0 (pbi-bench-speech: -3..+1 for right words, flite, clean and pink 20 dB),
// one forced onto other speech strongly negative (-4..-12). Its confidence is
// the logistic  1 / (1 + exp(-(score - word_offset) / word_scale)).
//
// Keyword spotting (keyphrase, "stop"): a third decoder, PocketSphinx's keyphrase search,
// listens to the same audio for that one phrase against its own phone loop, so that a
// stop does not depend on the grammar decoding it or on the rejection model accepting it
// (both lose stops in noise and on unusual voices: tests/bench/speech/README.md). Its
// score is log10 of PocketSphinx's p(phrase) / p(phone loop) over the phrase's frames, the
// best over the utterance; at or above keyphrase_threshold the utterance is the keyphrase
// command, accepted, whatever the grammar made of it (a false stop costs a pause, a
// missed one a collision). The search runs at a permissive threshold, so the score is
// known for any utterance and a threshold can be chosen from recorded scores.
//
// Words carry frame-accurate start/end (10 ms frames) as sample offsets from the start
// of the utterance; StreamRecognizer (stream.hpp) turns them into system-clock times.
//
// Construction throws SpeechError (configuration time: missing model, unreadable or
// malformed grammar, words missing from the dictionary — all named); decoding returns
// values and does not throw on any audio. Not thread-safe: one thread per Recognizer.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbi::speech {

class SpeechError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr int kSampleRate = 16000;       // Hz; the en-us model's rate
inline constexpr int kSamplesPerFrame = 160;    // 10 ms frames

struct RecognizerConfig {
    // Acoustic model directory, dictionary and phonetic LM (Debian pocketsphinx-en-us).
    std::string model = "/usr/share/pocketsphinx/model/en-us/en-us";
    std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
    std::string phone_lm = "/usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin";
    // Extra pronunciations, "word PH ON ES" per line, ';' or '#' comments (may be empty).
    std::string extra_dictionary;
    // The JSGF grammar file and the public rule decoded (without <> or grammar prefix).
    std::string grammar;
    std::string top_rule = "command";
    // Confidence: the logistic at the top of this file. Fitted by pbi-bench-speech on every
    // sentence of its six voices, clean, pink and white 20 dB, decoded with topn 8 (1,090
    // utterances; evaluated by fitting on three voices and testing on the other three,
    // tests/bench/speech/README.md):
    // logit = 2.096 + 1.237 d + 0.631 min_word + 0.328 word_mean - 5.597 filler_excess
    //         - 0.910 (phone_ratio - 1).
    // The threshold is below 0.5 (the class-balanced fit's even odds): at 0.42 flite's
    // commands are rejected less in pink noise, and non-commands still accepted <= 10 %.
    double confidence_offset = -1.6946;  // nat/frame at which confidence is 0.5 (other terms 0)
    double confidence_scale = 0.8086;    // nat/frame, slope of the logistic in d
    double confidence_threshold = 0.42;  // accept at or above, 0..1
    double weight_min_word = 0.6308;     // per nat/frame of min_word
    double weight_word_mean = 0.3283;    // per nat/frame of word_mean
    double weight_filler = -5.5972;      // per unit of filler_excess
    double weight_phones = -0.9099;      // per unit of phone_ratio - 1
    // Per-word confidence: logistic of the word score.
    double word_offset = -3.5;          // nat/frame at which a word's confidence is 0.5
    double word_scale = 0.5;            // nat/frame
    // Gaussians scored per mixture (-topn; 0: PocketSphinx's 4), in both decoders so that d
    // compares like with like. 4 loses words in noise: on flite rms and awb in pink noise at
    // 20 dB, 8 decodes 94 % of the commands right against 91 % (tests/bench/speech/README.md).
    int topn = 8;
    // PocketSphinx beams and weights (its defaults when 0).
    double grammar_lw = 0;              // language weight of grammar transitions
    double phone_insertion_penalty = 0;  // -pip of the phone loop
    // Beam of the phone loop (relative likelihood kept). Its default 1e-48 costs ~10x
    // real time on this machine; 1e-20 runs at a fraction of real time.
    double phone_beam = 1e-20;
    // Keyword spotting (above): the phrase ("" off; a sentence of top_rule) and the score
    // at which it is heard, log10 of p(phrase) / p(phone loop).
    std::string keyphrase;
    double keyphrase_threshold = -20;
};

// One recognised word; sample offsets from the first sample of the utterance.
struct WordSpan {
    std::string text;
    int64_t start_sample = 0;  // first sample of the word's first frame
    int64_t end_sample = 0;    // one past the last sample of its last frame
    double score_per_frame = 0;  // word score above, nat/frame
    double confidence = 0;       // 0..1, logistic of score_per_frame
};

// The features of the utterance confidence (see the top of this file).
struct Features {
    double score_per_frame = 0;  // d
    double min_word = 0;         // lowest word score, nat/frame (0 without words)
    double word_mean = 0;        // frame-weighted mean word score, nat/frame (0 without words)
    double filler_excess = 0;
    double phone_ratio = 1;
    double snr_db = 0;           // 90th - 10th percentile of frame energy, dB (not in the model)
    double keyphrase = kNoKeyphrase;  // keyword spotting's best score, log10 (not in the model)
    static constexpr double kNoKeyphrase = -1000;  // no detection, or spotting off
};

// The utterance confidence of a feature set under a config (the logistic at the top of
// this file); what Recognizer::confidence_of(Features) gives, without a decoder.
double confidence_of(const RecognizerConfig& config, const Features& f);

struct Decoded {
    std::vector<WordSpan> words;   // grammar words only (no silence or fillers)
    std::string text;              // words joined by single spaces ("" if none)
    std::string parse;             // first public rule (not top_rule) accepting the words
    int frames = 0;                // frames decoded
    double grammar_score = 0;      // nat, best grammar path
    double phone_score = 0;        // nat, best phone-loop path
    double score_per_frame = 0;    // d above
    Features features;
    double confidence = 0;         // 0..1
    bool accepted = false;         // confidence >= threshold and at least one word, or keyphrase heard
    bool keyphrase_heard = false;  // keyphrase score >= threshold: words, text, parse are the keyphrase's
};

// What a grammar file gives, without the acoustic model: the same loading the Recognizer
// does (sphinxbase's JSGF parse, every public rule compiled, the public rules in file
// order, the words of top_rule each checked with `in_dictionary`), for checks of a grammar
// before deployment and for the fuzz harness (tests/fuzz/fuzz_grammar.cpp). Throws
// SpeechError naming the file, as the constructor does.
struct GrammarSummary {
    std::vector<std::string> rules;       // public rules, file order
    std::vector<std::string> vocabulary;  // words of top_rule, sorted
};
GrammarSummary check_grammar(const std::string& path, const std::string& top_rule,
                             const std::function<bool(const std::string&)>& in_dictionary);

class Recognizer {
public:
    explicit Recognizer(const RecognizerConfig& config);  // throws SpeechError
    ~Recognizer();
    Recognizer(const Recognizer&) = delete;
    Recognizer& operator=(const Recognizer&) = delete;

    // Streaming use: begin(), feed() any number of times, end() for the result.
    // partial() gives the grammar's current best words while feeding. The live cepstral
    // means carry over from one utterance to the next (a microphone's channel is learnt
    // once), so a result depends on what this recognizer decoded before.
    void begin();
    void feed(const int16_t* samples, size_t count);
    std::string partial();
    // Whether the keyphrase has been heard in the utterance so far (at its threshold).
    bool keyphrase_heard();
    Decoded end();

    // Whole-buffer convenience: begin, feed, end.
    Decoded decode(const std::vector<int16_t>& samples);

    // The public rule names of the grammar (file order) and its vocabulary.
    const std::vector<std::string>& rules() const;
    const std::vector<std::string>& vocabulary() const;
    // The parse of a word sequence, "" if no public rule (other than top_rule) accepts it.
    std::string parse(const std::vector<std::string>& words) const;
    // Where a word sequence stands in top_rule: not a sentence of it (kIncomplete, which
    // includes word sequences outside it), a sentence that more words could continue
    // ("go", "complete"), or a sentence nothing can continue ("go there", "program one").
    enum class Completion { kIncomplete, kExtendable, kFinal };
    Completion completion(const std::vector<std::string>& words) const;
    // The words of a hypothesis string: fillers (<sil>, [NOISE]) dropped, "word(2)" -> "word".
    static std::vector<std::string> words_of(const std::string& hypothesis);
    // Confidence of a per-frame score difference, per the config (other features neutral).
    double confidence_of(double score_per_frame) const;
    // Confidence of a full feature set, per the config.
    double confidence_of(const Features& f) const;
    // Confidence of a word score, per the config.
    double word_confidence_of(double word_score_per_frame) const;

    const RecognizerConfig& config() const { return config_; }

private:
    struct Impl;
    const RecognizerConfig config_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace pbi::speech
