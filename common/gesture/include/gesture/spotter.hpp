// Gesture spotting (thesis 4.2.4, Figure 9) and parameter extraction (4.2.5).
//
// Per hand, glove samples become 44-dimensional features (features.hpp) that run through a
// token-passing recognizer over the spotting network: any gesture or garbage, looped. When
// the recognizer decides a word that is not garbage, its parameters are extracted from the
// samples it spans:
//   every gesture   "class"     WORD    Point, Grasp, Waive, Turn or Open
//   pointing        "target"    POINT   where the index finger's ray meets the floor (the
//                                       median over the still last part of the gesture);
//                                       absent if the finger did not point at the floor
//                   "origin"    POINT   the fingertip
//   waiving         "direction" WORD    forward (WVF) or backward (WVB)
//                   "speed"     SCALAR  m/s, the wrist's mean speed during the gesture
//                   "frequency" SCALAR  Hz, waive cycles per second
//   turning         "direction" WORD    clockwise (TNO) or counterclockwise (TNI)
//                   "rate"      SCALAR  rad/s, one turn over the gesture's duration,
//                                       positive counter-clockwise
// Two hands: a pointing gesture (or a power grasp) is held back for pair_window; if the other
// hand makes one that overlaps it in time, one two-hand gesture is reported instead of the
// two: PT2 with "corners" POINTS (left hand's target, right hand's) or GP2 (two fists).
//
// Time comes only from the samples' stamps, so tests replay any timeline. The model set is
// borrowed and must outlive the spotter. Not thread-safe.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/status.hpp"
#include "gesture/decoder.hpp"
#include "gesture/features.hpp"
#include "hand/kinematics.hpp"
#include "hand/sample.hpp"
#include "hand/vocabulary.hpp"
#include "hmm/recognizer.hpp"

namespace pbi::gesture {

enum class Hands { kLeft, kRight, kBoth };

struct Param {
    enum class Kind { kScalar, kVector, kPoint, kPoints, kWord };
    std::string name;
    Kind kind = Kind::kScalar;
    std::vector<double> values;
    std::vector<Eigen::Vector3d> points;
    std::string word;
};

struct SpottedGesture {
    std::string symbol;  // a word of the vocabulary, or PT2 / GP2
    hand::GestureClass cls = hand::GestureClass::kGarbage;
    Hands hands = Hands::kRight;
    std::string user_id;
    std::int64_t start_ns = 0, end_ns = 0;  // stamps of its first and last sample
    std::int64_t decided_ns = 0;            // stamp of the sample that decided it
    long start_frame = 0, end_frame = 0, decided_frame = 0;  // per-hand sample counts
    double score = 0;                       // log likelihood per frame
    std::vector<Param> params;

    const Param* param(const std::string& name) const;
};

struct SpotterOptions {
    double beam = 300.0;                  // log units (narrower beams prune the right path during preparations)
    double word_insertion_penalty = -10;  // log, on entering any word
    int max_delay = 120;                  // frames: a word is decided at the latest this long after its end
                                          // (hmm::Recognizer only)
    // > 0: decide with SpottingDecoder (decoder.hpp) once the hypotheses within this many log
    // units of the best agree; <= 0: with hmm::Recognizer's rule (every token agrees).
    double decision_margin = 5.0;
    double pair_window = 0.5;             // s: how long a hand's pointing or fist waits for the other's
    double max_gap = 0.25;                // s: a longer gap between samples' stamps restarts the hand's recognizer
    double idle_timeout = 1.0;            // s: a hand silent this long (idle()) is finished
    double point_tail = 0.5;              // last fraction of a pointing gesture used for the target
    double max_range = 12.0;              // m: pointing targets further away are not reported
    int history = 900;                    // samples kept per hand for parameters (15 s)
    int min_frames = 12;                  // shorter gestures are not reported (a word cut off at a gap)
    hand::HandGeometry geometry;          // the users' hand, nominal
};

// One hand.
class HandSpotter {
public:
    // Checks that `models` has every word of the vocabulary. Borrows `models`.
    static base::Expected<std::unique_ptr<HandSpotter>> create(const hmm::ModelSet& models, hand::Side side,
                                                               const SpotterOptions& options = {});
    // A validated sample (SampleValidator) of this hand. Returns the gestures it decided.
    std::vector<SpottedGesture> push(const hand::HandSample& sample);
    // Everything not decided yet (end of input); the recognizer starts afresh.
    std::vector<SpottedGesture> finish();
    // Uses other models from the next frame on: the current hypothesis is finished (its
    // gestures returned in `decided`), the feature stream goes on undisturbed.
    base::Status set_models(const hmm::ModelSet& models, std::vector<SpottedGesture>& decided);
    long frames() const { return frames_; }
    // Stamp of the last sample, and whether frames since the last finish() await a decision.
    std::int64_t last_stamp() const { return last_stamp_; }
    bool open() const { return frames_ > rec_origin_; }
    // Nothing would be lost by set_models() now: the best hypothesis is in garbage with no
    // undecided gesture (always false with hmm::Recognizer, which cannot tell).
    bool in_garbage() const { return dec_ && dec_->in_garbage(30); }
    // Every decided word including garbage, for scoring: symbol and frames.
    const std::vector<hmm::RecognisedWord>& last_words() const { return last_words_; }

private:
    HandSpotter(const hmm::ModelSet& models, hand::Side side, const SpotterOptions& options);
    void feed(const Eigen::VectorXd& f, std::vector<SpottedGesture>& out);
    void convert(const std::vector<hmm::RecognisedWord>& words, std::vector<SpottedGesture>& out);
    const hand::HandSample* at(long frame) const;
    void parameters(SpottedGesture& g) const;

    const hmm::ModelSet* models_;
    const hand::Side side_;
    const SpotterOptions options_;
    std::optional<hmm::Recognizer> rec_;   // one of the two
    std::optional<SpottingDecoder> dec_;
    FeatureStream stream_;
    std::deque<hand::HandSample> history_;  // samples frames_-history_.size() .. frames_-1
    long frames_ = 0;       // samples pushed
    long rec_origin_ = 0;   // sample index of the recognizer's frame 0
    long fed_ = 0;          // feature frames given to the recognizer since rec_origin_
    std::int64_t last_stamp_ = 0;
    std::vector<hmm::RecognisedWord> last_words_;
};

// Both hands, with two-hand gestures.
class GestureSpotter {
public:
    static base::Expected<std::unique_ptr<GestureSpotter>> create(const hmm::ModelSet& models,
                                                                  const SpotterOptions& options = {});
    // Gestures ready to report after this sample (pairing may hold one back for a while).
    std::vector<SpottedGesture> push(const hand::HandSample& sample);
    std::vector<SpottedGesture> finish();
    // No sample for a while (the glove stopped): a hand silent for more than idle_timeout
    // before `now_ns` is finished, and held-back gestures older than pair_window are released.
    std::vector<SpottedGesture> idle(std::int64_t now_ns);
    HandSpotter& hand(hand::Side side) { return side == hand::Side::kLeft ? *left_ : *right_; }

private:
    GestureSpotter(std::unique_ptr<HandSpotter> l, std::unique_ptr<HandSpotter> r, const SpotterOptions& o)
        : left_(std::move(l)), right_(std::move(r)), options_(o) {}
    void arrive(SpottedGesture g, std::vector<SpottedGesture>& out);
    void release(std::int64_t now_ns, std::vector<SpottedGesture>& out);

    std::unique_ptr<HandSpotter> left_, right_;
    const SpotterOptions options_;
    std::vector<SpottedGesture> pending_;
};

// Pairs two one-hand gestures into PT2 or GP2 (left first); nullopt if they do not pair.
std::optional<SpottedGesture> pair_hands(const SpottedGesture& left, const SpottedGesture& right);

}  // namespace pbi::gesture
