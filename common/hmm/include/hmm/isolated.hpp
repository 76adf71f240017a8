// Isolated-gesture (isolated-word) classification: one left-right HMM per class, trained
// on segments that each hold one whole example (uniform initialisation, Baum-Welch, then
// mixture splitting 1 -> 2 -> 4 ... with Baum-Welch after each split), and a classifier that
// picks the word whose model gives a sample the highest forward log likelihood.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "hmm/emission.hpp"
#include "hmm/chain.hpp"
#include "hmm/model.hpp"
#include "hmm/status.hpp"
#include "hmm/train.hpp"

namespace pbi::hmm {

struct IsolatedConfig {
  Topology topology{.num_states = 8, .self_loop = 0.6};
  int mixtures = 1;     // target components per state (split by doubling, capped here)
  int iterations = 8;   // Baum-Welch iterations after initialisation and after each split
  TrainOptions train;
};

// A model set with one unit and one word per distinct label of `data` (sorted by name),
// trained as above. Every segment must have exactly one label.
Expected<ModelSet> train_classes(const std::vector<Sentence>& data, const IsolatedConfig& config,
                                 std::vector<IterationReport>* reports = nullptr);

class IsolatedClassifier {
 public:
  // Borrowed: `models` must outlive the classifier and not change.
  explicit IsolatedClassifier(const ModelSet& models);

  struct Result {
    int word = -1;                      // index into models.words(), -1 when no word fits
    std::string name;
    std::vector<double> log_likelihood; // per word; kLogZero when it cannot produce the sample
  };
  // Errors: wrong number of channels, non-finite values, no frames.
  Expected<Result> classify(const Eigen::MatrixXd& frames, const std::string& name = "sample") const;

 private:
  const ModelSet* models_;
  EmissionTable table_;
  std::vector<Chain> chains_;
};

}  // namespace pbi::hmm
