#include "hmm/emission.hpp"

#include <cmath>
#include <numbers>

namespace pbi::hmm {

EmissionTable::EmissionTable(const ModelSet& models) : dim_(models.dim()) {
  const int g_total = models.num_gaussians();
  const int s_total = models.num_states();
  centre_ = Eigen::VectorXd::Zero(dim_);
  for (int s = 0; s < s_total; ++s) centre_ += models.state(s).means.rowwise().mean();
  if (s_total > 0) centre_ /= s_total;
  coef_.resize(g_total, 2 * dim_);
  gconst_.resize(g_total);
  state_begin_.assign(s_total + 1, 0);
  const double log2pi = std::log(2.0 * std::numbers::pi);
  int g = 0;
  for (int s = 0; s < s_total; ++s) {
    state_begin_[s] = g;
    const State& st = models.state(s);
    for (int m = 0; m < st.num_mixtures(); ++m, ++g) {
      const Eigen::ArrayXd iv = st.vars.col(m).array().inverse();
      const Eigen::ArrayXd mc = st.means.col(m).array() - centre_.array();
      coef_.row(g).head(dim_) = (-0.5 * iv).matrix().transpose();
      coef_.row(g).tail(dim_) = (mc * iv).matrix().transpose();
      gconst_(g) = std::log(st.weights(m)) -
                   0.5 * (dim_ * log2pi + st.vars.col(m).array().log().sum() +
                          (mc.square() * iv).sum());
    }
  }
  state_begin_[s_total] = g;
}

namespace {
// Row-wise log-sum-exp of groups of rows of `gauss` into `state`.
void reduce(const Eigen::MatrixXd& gauss, const std::vector<int>& sizes, Eigen::MatrixXd& state) {
  const Eigen::Index t_len = gauss.cols();
  state.resize(static_cast<Eigen::Index>(sizes.size()), t_len);
  int row = 0;
  for (size_t k = 0; k < sizes.size(); ++k) {
    const int m = sizes[k];
    if (m == 1) {
      state.row(k) = gauss.row(row);
    } else {
      const Eigen::RowVectorXd mx = gauss.middleRows(row, m).colwise().maxCoeff();
      Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(t_len);
      for (int i = 0; i < m; ++i) sum.array() += (gauss.row(row + i) - mx).array().exp();
      state.row(k) = mx.array() + sum.array().log();
    }
    row += m;
  }
}
}  // namespace

void EmissionTable::compute(const Eigen::Ref<const Eigen::MatrixXd>& frames,
                            const std::vector<int>& states, Eigen::MatrixXd& gauss,
                            Eigen::MatrixXd& state) const {
  const Eigen::Index t_len = frames.cols();
  Eigen::MatrixXd y(2 * dim_, t_len);
  y.bottomRows(dim_) = frames.colwise() - centre_;
  y.topRows(dim_) = y.bottomRows(dim_).array().square().matrix();
  std::vector<int> sizes;
  int rows = 0;
  for (int s : states) {
    sizes.push_back(state_end(s) - state_begin(s));
    rows += sizes.back();
  }
  Eigen::MatrixXd c(rows, 2 * dim_);
  Eigen::VectorXd k(rows);
  int r = 0;
  for (int s : states) {
    const int b = state_begin(s), n = state_end(s) - b;
    c.middleRows(r, n) = coef_.middleRows(b, n);
    k.segment(r, n) = gconst_.segment(b, n);
    r += n;
  }
  gauss.noalias() = c * y;
  gauss.colwise() += k;
  reduce(gauss, sizes, state);
}

void EmissionTable::compute_frame(const Eigen::Ref<const Eigen::VectorXd>& frame,
                                  Eigen::VectorXd& out, Eigen::VectorXd& scratch) const {
  Eigen::VectorXd y(2 * dim_);
  y.tail(dim_) = frame - centre_;
  y.head(dim_) = y.tail(dim_).array().square().matrix();
  scratch.noalias() = coef_ * y;
  scratch += gconst_;
  const int s_total = num_states();
  out.resize(s_total);
  // Subtract each state's maximum, exponentiate the whole vector at once (vectorised).
  for (int s = 0; s < s_total; ++s) {
    const int b = state_begin_[s], e = state_begin_[s + 1];
    if (e - b == 1) {
      out(s) = scratch(b);
      continue;
    }
    const double mx = scratch.segment(b, e - b).maxCoeff();
    out(s) = mx + std::log((scratch.segment(b, e - b).array() - mx).exp().sum());
  }
}

}  // namespace pbi::hmm
