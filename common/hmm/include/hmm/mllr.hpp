// MLLR adaptation of means and diagonal variances (Leggetter & Woodland 1995; Gales 1996).
//
// A transform maps every Gaussian of a base model set: mu' = W [1; mu] with W = [b A]
// (D x (D+1)), and, with variance adaptation, sigma'^2_d = h_d sigma^2_d (the diagonal form
// of Gales' H for diagonal covariances). Gaussians share a transform by regression class:
// the leaves of a binary regression tree built by splitting the base Gaussians by their
// means (2-means, deterministic); a leaf with too little adaptation data uses its nearest
// ancestor that has enough (the root is one global transform). Transforms are stored apart
// from the base models (io.hpp) and carry the base's structural signature.
//
// Statistics are collected under the current (adapted) models and transforms estimated
// relative to the base, so adaptation can be incremental: add data, update(), recognise
// with adapted(), add more.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "hmm/model.hpp"
#include "hmm/recognizer.hpp"
#include "hmm/status.hpp"
#include "hmm/train.hpp"

namespace pbi::hmm {

struct MllrTransform {
  struct Class {
    Eigen::MatrixXd w;     // D x (D+1): [b A]
    Eigen::VectorXd h;     // D variance scales, or empty (variances unchanged)
    double occupancy = 0;  // frames of adaptation data behind it (0: identity)
  };
  int dim = 0;
  std::string base_signature;
  std::vector<int> gaussian_class;  // per global Gaussian of the base set
  std::vector<Class> classes;
};

// Identifies the structure (dimension, units, states, mixtures) of a model set.
std::string model_signature(const ModelSet& models);

// The adapted model set; error if the transform was made for a different structure.
Expected<ModelSet> apply(const ModelSet& base, const MllrTransform& transform);

struct MllrOptions {
  int max_classes = 1;           // regression tree leaves (1: one global transform)
  double min_occupancy = 200.0;  // frames a class needs for its own transform
  bool adapt_variances = true;
  double beam = 2000.0;          // forward-backward pruning, as in training
};

class MllrAdapter {
 public:
  // Borrows `base` (must outlive the adapter, unchanged).
  MllrAdapter(const ModelSet& base, const MllrOptions& options = {});

  // Supervised: one sentence with its known labels. Returns a warning-worthy error for a
  // sentence that cannot be aligned or has bad frames (nothing is added then).
  Status add(const Sentence& sentence);
  // Unsupervised: recognise the frames with the current models over `network`, then add
  // them with the recognised labels. Returns what was recognised.
  Expected<std::vector<RecognisedWord>> add_unsupervised(const Eigen::MatrixXd& frames,
                                                        const Network& network,
                                                        const RecognizerOptions& options = {});
  // Transform from all statistics so far (identity for classes without enough data).
  MllrTransform estimate() const;
  // Incremental: current models := apply(base, estimate()). Statistics are kept.
  void update();
  // Drops the statistics but keeps the current models, so the next pass aligns the data
  // with the adapted models (iterate: add all, update, restart, add all, update).
  void restart() { acc_ = Accumulator(*base_); }
  const ModelSet& adapted() const { return current_; }
  double occupancy() const { return acc_.occupancy().sum(); }
  int num_tree_leaves() const { return static_cast<int>(leaves_.size()); }

 private:
  struct TreeNode {
    std::vector<int> gaussians;
    int parent = -1;
  };
  MllrTransform::Class estimate_class(const std::vector<int>& gaussians, const Eigen::MatrixXd& s1,
                                      const Eigen::MatrixXd& s2) const;

  const ModelSet* base_;
  MllrOptions opt_;
  ModelSet current_;
  Accumulator acc_;
  std::vector<TreeNode> tree_;
  std::vector<int> leaves_;
  Eigen::MatrixXd base_means_, base_vars_;  // D x G
};

}  // namespace pbi::hmm
