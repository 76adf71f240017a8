// Test/benchmark bridge to GHMM (Debian libghmm-dev), an HMM implementation nobody here wrote.
//
// GHMM's continuous models have an initial distribution and no exit state: the likelihood of a
// sequence sums over every final state. Our units have a non-emitting exit. The bridge maps a
// single unit whose emitting states all leave to the exit with the same probability c:
//   pi_j = a(entry, j),   a'_ij = a_ij / (1 - c),
// so that for a sequence of T frames
//   log P_ours = log P_ghmm + (T - 1) log(1 - c) + log c,
// and both have the same Viterbi path. Multivariate normals with diagonal covariance.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hmm/model.hpp"

struct ghmm_cmodel;
struct ghmm_cseq;

namespace pbi::hmm::testing {

// Owns a ghmm_cmodel built from one unit of `models`. The unit's exit probabilities must all
// equal c (0 < c < 1) for the likelihood relation above; use exit_prob() to read it.
class GhmmModel {
 public:
  GhmmModel(const ModelSet& models, int unit);
  ~GhmmModel();
  GhmmModel(const GhmmModel&) = delete;
  GhmmModel& operator=(const GhmmModel&) = delete;

  double exit_prob() const { return exit_; }
  // log P(frames) per GHMM (D x T frames). Returns false on a GHMM error.
  bool log_likelihood(const Eigen::MatrixXd& frames, double& out) const;
  // GHMM's Viterbi path (state number 0..N-1 per frame) and log P of that path.
  std::vector<int> viterbi(const Eigen::MatrixXd& frames, double& log_p) const;
  // `iterations` Baum-Welch iterations over the sequences (GHMM stops early on convergence
  // unless eps is 0). Returns GHMM's final total log likelihood, or NaN on error.
  double baum_welch(const std::vector<Eigen::MatrixXd>& sequences, int iterations);

  ghmm_cmodel* raw() { return model_; }

 private:
  ghmm_cmodel* model_ = nullptr;
  double exit_ = 0;
};

}  // namespace pbi::hmm::testing
