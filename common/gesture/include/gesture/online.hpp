// Unsupervised adaptation while running (thesis 4.2.3): the recognizer's own transcript of
// what the user just did is the label sequence for adapting to them.
//
// Each hand's calibrated angles are collected in chunks (30 s by default). A full chunk is
// recognised as a whole (Viterbi over the word loop with the current models, so its labels
// include garbage), and a diagonal transform (adapt.hpp) is estimated from the base models
// and the last few chunks of both hands. The caller swaps the new models in when it is safe
// (pbi-gesture: when the hand's best hypothesis is in garbage). Runs in the caller's thread:
// a chunk costs a recognition and a few forced alignments (tens of milliseconds).
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "gesture/adapt.hpp"
#include "hand/joints.hpp"
#include "hand/kinematics.hpp"
#include "hmm/model.hpp"
#include "hmm/train.hpp"

namespace pbi::gesture {

class OnlineAdaptation {
public:
    struct Options {
        int chunk_frames = 1800;   // 30 s at 60 Hz
        int max_chunks = 10;       // the newest chunks used
        double penalty = -10;      // word insertion penalty of the transcript
        DiagonalAdaptOptions diag;
    };
    // Borrows `base` (must outlive this).
    explicit OnlineAdaptation(const hmm::ModelSet& base) : OnlineAdaptation(base, Options{}) {}
    OnlineAdaptation(const hmm::ModelSet& base, const Options& options);

    // One sample's angles of one hand. Returns new adapted models when a chunk completed and
    // the transform could be estimated.
    std::shared_ptr<const hmm::ModelSet> add(hand::Side side, const hand::Angles& angles);
    int updates() const { return updates_; }
    const std::vector<std::string>& last_transcript() const { return last_labels_; }

private:
    const hmm::ModelSet* base_;
    const Options options_;
    std::shared_ptr<const hmm::ModelSet> current_;
    std::vector<hand::Angles> buffer_[2];
    std::deque<hmm::Sentence> chunks_;
    int updates_ = 0;
    std::vector<std::string> last_labels_;
};

}  // namespace pbi::gesture
