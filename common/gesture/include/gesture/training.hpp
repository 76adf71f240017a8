// Training data from simulated users and the training recipe of thesis 4.2.3: embedded
// Baum-Welch on unsegmented sentences that carry only their label sequence, then MLLR for a
// new user from a few sentences.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/status.hpp"
#include "gesture/features.hpp"
#include "gesture/models.hpp"
#include "hand/simulator.hpp"
#include "hand/vocabulary.hpp"
#include "hmm/mllr.hpp"
#include "hmm/train.hpp"

namespace pbi::gesture {

// The glove readings of a simulated sentence as features, labels without boundaries.
hmm::Sentence to_sentence(const hand::SimulatedSentence& s, const std::string& name);
std::vector<hand::Angles> angles_of(const hand::SimulatedSentence& s);

struct CorpusOptions {
    int users = 3;               // training users, seeds base_seed + 1 .. + users
    int sentences = 4000;        // in all, spread over the users and both hands
    // Isolated recordings first, as many: each gesture (and garbage) recorded on its own,
    // the recording starting and stopping at its ends (HTK's HInit/HRest bootstrap).
    int bootstrap = 1320;        // 40 per word and user
    std::uint64_t base_seed = 1000;
    hand::SentenceOptions sentence;
};
// The training users of a corpus (the same every time for the same options).
std::vector<hand::UserProfile> training_users(const CorpusOptions& options);
// The isolated recordings come first; *isolated (optional) receives how many there are
// (a waive or a turn gives two: both of its cycles), for TrainPlan::bootstrap.
std::vector<hmm::Sentence> make_corpus(const CorpusOptions& options, int* isolated = nullptr);

struct TrainPlan {
    ModelShape shape;
    int iterations = 4;     // embedded Baum-Welch iterations per mixture stage
    int final_mixtures = 2; // gesture units split up to this (1, 2, 4 ...)
    int threads = 2;
    int bootstrap = 0;        // leading sentences of the corpus that are isolated recordings
    int bootstrap_iterations = 4;
    // Variance floor as a fraction of the global variance of each channel (HTK's HCompV -f).
    // 0.1, chosen on held-out simulated users (tests/bench/gesture/README.md); it was 0.01,
    // which fits the training users' postures too tightly for new users.
    double var_floor = 0.1;
};
using Progress = std::function<void(const std::string& line)>;
// Flat start, uniform segmentation, embedded Baum-Welch; mixtures split in stages. The
// first `plan.bootstrap` sentences (isolated recordings of one word) initialise the
// models by isolated-word training (uniform segmentation, Baum-Welch) instead of the flat
// start's uniform segmentation of whole sentences.
base::Expected<hmm::ModelSet> train_models(const std::vector<hmm::Sentence>& corpus, const TrainPlan& plan,
                                           const Progress& progress = {});

// common/hmm's full-transform MLLR (see adapt.hpp for why adapt_diagonal is the default).
struct AdaptPlan {
    int passes = 2;
    hmm::MllrOptions mllr{.max_classes = 4, .min_occupancy = 400.0, .adapt_variances = true, .beam = 2000.0};
};
// Supervised MLLR on a few labelled sentences of a new user.
base::Expected<hmm::MllrTransform> adapt_models(const hmm::ModelSet& base, const std::vector<hmm::Sentence>& data,
                                                const AdaptPlan& plan = {});

}  // namespace pbi::gesture
