// Log output densities of every emitting state of a ModelSet, for blocks of frames.
//
// log N(x; mu, diag(v)) is evaluated as one matrix product per block: with y = x - c (c a
// fixed centre that keeps the expansion well conditioned), each Gaussian is
//   gconst + sum_d (-0.5/v_d) y_d^2 + (mu_d - c_d)/v_d y_d,
// so a block of T frames costs one (G x 2D) * (2D x T) product. The table is a snapshot:
// rebuild it after the model set changes. Const methods are thread-safe.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "hmm/model.hpp"

namespace pbi::hmm {

class EmissionTable {
 public:
  explicit EmissionTable(const ModelSet& models);

  int dim() const { return dim_; }
  int num_states() const { return static_cast<int>(state_begin_.size()) - 1; }
  int num_gaussians() const { return static_cast<int>(gconst_.size()); }

  // For the listed global states (each once), the log weighted component densities
  // log(c_m N_m(x_t)) into gauss (rows: the components of states[0], then states[1], ...;
  // columns: frames) and the state log densities log b_j(x_t) into state (rows follow
  // `states`). frames is D x T.
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& frames, const std::vector<int>& states,
               Eigen::MatrixXd& gauss, Eigen::MatrixXd& state) const;
  // All states, one frame: out has num_states() entries. scratch is reused between calls.
  void compute_frame(const Eigen::Ref<const Eigen::VectorXd>& frame, Eigen::VectorXd& out,
                     Eigen::VectorXd& scratch) const;

  // Component range of a global state: [begin, end).
  int state_begin(int s) const { return state_begin_[s]; }
  int state_end(int s) const { return state_begin_[s + 1]; }

 private:
  int dim_;
  Eigen::VectorXd centre_;       // D
  Eigen::MatrixXd coef_;         // G x 2D: [-0.5/v | (mu-c)/v]
  Eigen::VectorXd gconst_;       // G: log c - 0.5 (D log 2pi + sum log v + sum (mu-c)^2/v)
  std::vector<int> state_begin_; // S+1
};

}  // namespace pbi::hmm
