// Training: global statistics and flat start (HCompV), embedded Baum-Welch over unsegmented
// sentences given only their label sequences (HERest), isolated-word training from
// labelled segments (HInit + HRest), and mixture splitting (HHEd MU).
//
// Data rules (never a NaN model):
//  - a sentence with a NaN or infinite value, no frames, or too few frames to pass through
//    its label sequence is skipped and a warning naming it is added to the report;
//  - a label that is not a word of the model set is an error (the manifest or dictionary is
//    wrong, and training on it would silently learn the wrong thing);
//  - variances are floored by ModelSet::var_floor() (a fraction of the global variance, and
//    never below TrainOptions::absolute_var_floor, so constant channels stay finite);
//  - a Gaussian with less occupancy than min_gaussian_occupancy keeps its old mean and
//    variance; a state or transition row that received no data is left unchanged.
//
// Statistics are accumulated per thread and merged in a fixed order, so results do not
// depend on timing.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

#include "hmm/chain.hpp"
#include "hmm/emission.hpp"
#include "hmm/model.hpp"

namespace pbi::hmm {

struct Sentence {
  std::string name;                 // for messages (e.g. the data file)
  Eigen::MatrixXd frames;           // D x T, one column per frame
  std::vector<std::string> labels;  // word labels in order; no boundaries
};

struct TrainOptions {
  double beam = 2000.0;                // backward-pass pruning beam (log units); <= 0 off
  double min_gaussian_occupancy = 3.0; // frames; below, mean and variance are not updated
  double mixture_weight_floor = 1e-5;  // minimum mixture weight (HTK's MINMIX)
  int min_examples = 1;                // units seen in fewer sentences are not updated
  double absolute_var_floor = 1e-6;    // variance floor for constant channels (units^2)
  double var_floor_fraction = 0.01;    // flat start: floor = fraction * global variance
  int threads = 2;                     // accumulation threads (>= 1)
  bool update_means = true, update_vars = true, update_weights = true,
       update_transitions = true;
};

// Whether every value is finite; the error names the sentence, frame (1-based) and channel.
Status check_frames(const Eigen::MatrixXd& frames, const std::string& name);

struct GlobalStats {
  Eigen::VectorXd mean, var;
  long frames = 0;
};
// Mean and variance over all frames of all valid sentences. Error if there are no frames.
Expected<GlobalStats> global_stats(const std::vector<Sentence>& data);

// Every state of every unit gets the global mean and variance (components of a mixture are
// spread by +-0.2 standard deviations so they can separate); sets the variance floor.
void flat_start(ModelSet& models, const GlobalStats& stats, const TrainOptions& options = {});

// Splits the heaviest component of every state until it has `target` components: the two
// halves get half the weight and means at +-0.2 standard deviations.
void split_mixtures(ModelSet& models, int target);

// Sufficient statistics of one or more sentences under a fixed model set.
class Accumulator {
 public:
  explicit Accumulator(const ModelSet& models);

  // Adds one sentence (frames D x T) aligned to `chain`. Returns its log likelihood, or
  // kLogZero if the end of the chain cannot be reached (nothing is added then).
  double add(const ModelSet& models, const EmissionTable& table, const Chain& chain,
             const Eigen::MatrixXd& frames, double beam);
  void merge(const Accumulator& other);

  const Eigen::VectorXd& occupancy() const { return occ_; }      // per Gaussian
  // Per Gaussian: sum of gamma * x and of gamma * x^2 (D x G).
  Eigen::MatrixXd first_order() const;
  Eigen::MatrixXd second_order() const;
  const std::vector<Eigen::MatrixXd>& transitions() const { return trans_; }  // per unit
  const std::vector<int>& examples() const { return examples_; }             // per unit
  double log_likelihood() const { return log_likelihood_; }
  long frames() const { return frames_; }
  int sentences() const { return sentences_; }

 private:
  Eigen::VectorXd centre_;    // statistics are kept about this point for precision
  Eigen::VectorXd occ_;
  Eigen::MatrixXd sum_, sq_;  // D x G, about centre_
  std::vector<Eigen::MatrixXd> trans_;
  std::vector<int> examples_;
  double log_likelihood_ = 0;
  long frames_ = 0;
  int sentences_ = 0;
};

struct IterationReport {
  double log_likelihood = 0;  // total over used sentences, under the model before the update
  long frames = 0;            // in used sentences
  int sentences = 0;          // used
  int skipped = 0;
  std::vector<std::string> warnings;
  double per_frame() const { return frames > 0 ? log_likelihood / frames : 0.0; }
};

// Accumulates every sentence (in options.threads threads) under `models`; warnings for the
// skipped ones. Errors for unknown labels.
Expected<Accumulator> accumulate(const ModelSet& models, const std::vector<Sentence>& data,
                                 const TrainOptions& options, IterationReport& report);
// Re-estimates `models` from merged statistics (the M step).
void update(ModelSet& models, const Accumulator& acc, const TrainOptions& options,
            IterationReport& report);

// One iteration of embedded Baum-Welch: accumulate, then update. Never lowers the total
// training likelihood (up to floors and minimum-occupancy rules).
Expected<IterationReport> embedded_iteration(ModelSet& models, const std::vector<Sentence>& data,
                                             const TrainOptions& options = {});

// Initialises the states of the units used in `data` by cutting each sentence into equal
// parts, one per emitting state of its label chain (HInit's uniform segmentation); states
// that get no frames keep their values. Mixtures as in flat_start.
Status init_uniform(ModelSet& models, const std::vector<Sentence>& data,
                    const TrainOptions& options = {});

// Isolated-word training: `segments` each carry one label; uniform initialisation, then
// `iterations` Baum-Welch iterations. progress (optional) is called after each iteration.
Expected<std::vector<IterationReport>> train_isolated(
    ModelSet& models, const std::vector<Sentence>& segments, int iterations,
    const TrainOptions& options = {},
    const std::function<void(int, const IterationReport&)>& progress = {});

}  // namespace pbi::hmm
