// Continuous-density HMMs in the HTK style.
//
// A Unit is one HMM ("phoneme" of thesis Table 2, e.g. wvf1): N emitting states, each a
// Gaussian mixture with diagonal covariance, plus a non-emitting entry (index 0) and exit
// (index N+1) in an (N+2)x(N+2) transition matrix of probabilities. A Word is a sequence of
// units (WVF = wvf1 wvf2 sp). A ModelSet holds the units and the dictionary of words.
//
// Emitting states are numbered globally across the set (state_index()), and so are the
// Gaussians (gaussian_index()); the numbering is fixed by the order of units, states and
// mixture components and is what emission tables, accumulators and MLLR transforms use.
//
// Not thread-safe for writing; concurrent const use is fine.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "hmm/status.hpp"

namespace pbi::hmm {

// One emitting state: a mixture of M diagonal Gaussians in D dimensions.
struct State {
  Eigen::VectorXd weights;  // M mixture weights, each > 0, summing to 1
  Eigen::MatrixXd means;    // D x M, one column per component
  Eigen::MatrixXd vars;     // D x M diagonal variances, each > 0

  int num_mixtures() const { return static_cast<int>(weights.size()); }
  int dim() const { return static_cast<int>(means.rows()); }
};

struct Unit {
  std::string name;
  std::vector<State> states;  // the N emitting states
  // (N+2)x(N+2) transition probabilities; row 0 is the entry, column N+1 the exit. Rows 0..N
  // sum to 1, row N+1 and column 0 are zero. trans(0, N+1) > 0 makes a "tee" unit that can
  // be passed without consuming a frame (HTK's sp).
  Eigen::MatrixXd trans;

  int num_states() const { return static_cast<int>(states.size()); }
};

struct Word {
  std::string name;
  std::vector<int> units;  // indices into ModelSet::units, at least one
};

// Shape of a left-right unit.
struct Topology {
  int num_states = 3;        // emitting states, >= 1
  double self_loop = 0.6;    // initial probability of staying in a state
  double skip = 0.0;         // initial probability of skipping one state (0 = no skips)
  double tee = 0.0;          // probability of passing the unit without a frame (0 = none)
  int num_mixtures = 1;      // components per state
};

class ModelSet {
 public:
  ModelSet() = default;
  explicit ModelSet(int dim) : dim_(dim) {}

  int dim() const { return dim_; }
  const std::vector<Unit>& units() const { return units_; }
  const std::vector<Word>& words() const { return words_; }
  // Mutable access for trainers and adapters; call reindex() after changing state or mixture
  // counts (not needed for changing values).
  std::vector<Unit>& mutable_units() { return units_; }

  // Adds a left-right unit with every state at mean 0, variance 1. Returns its index.
  // Throws std::invalid_argument on a duplicate name or a bad topology (configuration time).
  int add_unit(const std::string& name, const Topology& topology);
  // Adds a unit as given (validated by validate()). Returns its index.
  int add_unit(Unit unit);
  // Adds a word made of the named units. Returns an error naming an unknown unit.
  Status add_word(const std::string& name, const std::vector<std::string>& unit_names);
  // A word for each unit with the same name, for the units that have no word yet.
  void add_unit_words();

  int find_unit(const std::string& name) const;  // -1 if absent
  int find_word(const std::string& name) const;  // -1 if absent

  int num_states() const { return static_cast<int>(state_owner_.size()); }
  int num_gaussians() const { return total_gaussians_; }
  int state_index(int unit, int state) const { return state_offset_[unit] + state; }
  int gaussian_index(int unit, int state, int mixture) const {
    return gaussian_offset_[state_index(unit, state)] + mixture;
  }
  int first_gaussian(int global_state) const { return gaussian_offset_[global_state]; }
  const State& state(int global_state) const;
  State& mutable_state(int global_state);

  // Recomputes the global numbering after structural changes.
  void reindex();

  // Variance floor (D entries, each > 0, or empty for none) applied whenever variances are
  // re-estimated or adapted. Set by flat_start from the global variance.
  const Eigen::VectorXd& var_floor() const { return var_floor_; }
  void set_var_floor(Eigen::VectorXd floor) { var_floor_ = std::move(floor); }

  // The feature transform the models expect on raw frames (a spec of hmm/features.hpp, e.g.
  // "pos+rel+d1,norm=centre"); empty for raw frames. Saved in the model file.
  const std::string& front_end() const { return front_end_; }
  void set_front_end(std::string spec) { front_end_ = std::move(spec); }

  // Every number finite, variances > 0, weights and transition rows sum to 1 (within 1e-6),
  // words refer to existing units, dimensions agree. The error names unit, state and field.
  Status validate() const;

 private:
  int dim_ = 0;
  std::vector<Unit> units_;
  std::vector<Word> words_;
  std::vector<int> state_offset_;     // per unit: global index of its first state
  std::vector<std::pair<int, int>> state_owner_;  // per global state: (unit, state)
  std::vector<int> gaussian_offset_;  // per global state: global index of first Gaussian
  int total_gaussians_ = 0;
  Eigen::VectorXd var_floor_;
  std::string front_end_;
};

// Log of 0 used throughout: probabilities live in the log domain.
inline constexpr double kLogZero = -1.0e300;
inline bool is_log_zero(double x) { return x <= -1.0e299; }
// log(exp(a) + exp(b)) without overflow; exact to double precision.
double log_add(double a, double b);
// log of a probability, with log(0) = kLogZero.
double safe_log(double p);

}  // namespace pbi::hmm
