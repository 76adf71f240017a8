// A sequence of units joined end to end, and the exact algorithms over it.
//
// A Chain is what HTK builds for one training sentence (the units of its label sequence) or
// for one word: nodes in topological order, node 0 the entry of the first unit, the last node
// the exit of the last unit, and the exit of unit k the same node as the entry of unit k+1.
// Emitting nodes consume one frame per visit; non-emitting nodes (entries, exits) none, so a
// tee unit (entry -> exit) may be passed in zero frames.
//
// The algorithms work in the log domain on a matrix of state log densities
// (Chain::emission_states() rows x T frames, from EmissionTable::compute). Lattices are
// (T+1) x nodes: row t holds the values after t frames.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "hmm/model.hpp"

namespace pbi::hmm {

using Lattice = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ChainArc {
  int from;        // node
  int to;          // node
  double logp;     // log transition probability
  int pos;         // position (unit) in the chain whose matrix holds it
  int from_local;  // row in that unit's transition matrix
  int to_local;    // column
};

class Chain {
 public:
  // Units by index; all must exist in `models`. Transitions of probability 0 are left out.
  Chain(const ModelSet& models, const std::vector<int>& units);

  struct Node {
    int row = -1;    // row in the state log-density matrix; -1 for non-emitting nodes
    int pos = 0;     // position in the chain (for entry/exit: the unit they enter/leave)
    int local = 0;   // state number within its unit's transition matrix (1..N for emitting)
  };

  const std::vector<int>& units() const { return units_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<ChainArc>& arcs() const { return arcs_; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  // Distinct global emitting states used, in row order of the density matrix.
  const std::vector<int>& emission_states() const { return emission_states_; }
  // Arcs into / out of node n: indices into arcs().
  const int* in_begin(int n) const { return in_.data() + in_off_[n]; }
  const int* in_end(int n) const { return in_.data() + in_off_[n + 1]; }
  const int* out_begin(int n) const { return out_.data() + out_off_[n]; }
  const int* out_end(int n) const { return out_.data() + out_off_[n + 1]; }
  bool emitting(int n) const { return nodes_[n].row >= 0; }
  int exit_node() const { return num_nodes() - 1; }
  // Node of the exit of position k (= entry of position k+1); entry of position 0 is node 0.
  int boundary_node(int k) const { return boundary_[k + 1]; }

 private:
  std::vector<int> units_;
  std::vector<Node> nodes_;
  std::vector<ChainArc> arcs_;
  std::vector<int> emission_states_;
  std::vector<int> boundary_;  // K+1 non-emitting nodes
  std::vector<int> in_off_, in_, out_off_, out_;
};

// The unit sequence of a word sequence; word_of_pos (optional) receives, per unit position,
// the index in `words` it came from. Errors name an unknown word.
Expected<std::vector<int>> units_of_words(const ModelSet& models,
                                          const std::vector<std::string>& words,
                                          std::vector<int>* word_of_pos = nullptr);

// Forward pass. Returns log P(frames, reaching the exit) or kLogZero. alpha may be null.
// mask (optional, same shape as the lattice): nodes whose mask is log-zero are skipped.
double forward(const Chain& chain, const Eigen::MatrixXd& state_ll, Lattice* alpha,
               const Lattice* mask = nullptr);
// Backward pass with beam pruning (per frame, values below max - beam become log-zero;
// beam <= 0 disables pruning). Returns log P computed from the entry (equal to forward's
// when nothing is pruned).
double backward(const Chain& chain, const Eigen::MatrixXd& state_ll, Lattice& beta,
                double beam = 0.0);

struct ViterbiPath {
  double log_likelihood = kLogZero;  // of the best path; kLogZero if none reaches the exit
  std::vector<int> nodes;            // emitting node per frame (size T) when found
};
ViterbiPath viterbi(const Chain& chain, const Eigen::MatrixXd& state_ll);

// A stretch of frames [start, end] (inclusive) spent in one unit or word.
struct Segment {
  int index = 0;    // unit index (unit segments) or word index in the label list (words)
  int start = 0;
  int end = 0;      // inclusive; end < start for a tee unit passed without frames
  double score = 0; // log likelihood accumulated over the segment
};

struct Alignment {
  double log_likelihood = kLogZero;
  std::vector<int> states;       // global emitting state per frame
  std::vector<Segment> units;    // one per chain position, in order
  std::vector<Segment> words;    // one per label when word_of_pos was given
};

// Forced alignment: the Viterbi path of `chain` turned into unit and word segments.
// word_of_pos as from units_of_words (may be empty: no word segments).
Alignment align(const Chain& chain, const Eigen::MatrixXd& state_ll,
                const std::vector<int>& word_of_pos);

}  // namespace pbi::hmm
