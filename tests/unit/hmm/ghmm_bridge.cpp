#include "ghmm_bridge.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

extern "C" {
#include <ghmm/ghmm.h>
#include <ghmm/sfoba.h>
#include <ghmm/smodel.h>
#include <ghmm/sreestimate.h>
#include <ghmm/sviterbi.h>
}

namespace pbi::hmm::testing {

GhmmModel::GhmmModel(const ModelSet& models, int unit_index) {
  const Unit& u = models.units()[unit_index];
  const int n = u.num_states();
  const int dim = models.dim();
  exit_ = u.trans(1, n + 1);
  for (int i = 1; i <= n; ++i) {
    if (std::abs(u.trans(i, n + 1) - exit_) > 1e-12 || exit_ <= 0 || exit_ >= 1) {
      throw std::invalid_argument("GHMM bridge: every state needs the same exit probability in (0,1)");
    }
  }
  int mmax = 0;
  for (const State& st : u.states) mmax = std::max(mmax, st.num_mixtures());
  model_ = ghmm_cmodel_calloc(n, GHMM_kContinuousHMM | GHMM_kMultivariate);
  if (!model_) throw std::runtime_error("GHMM: ghmm_cmodel_calloc failed");
  model_->N = n;
  model_->M = mmax;
  model_->dim = dim;
  model_->cos = 1;
  model_->prior = -1;
  for (int i = 0; i < n; ++i) {
    ghmm_cstate& s = model_->s[i];
    int outs = 0, ins = 0;
    for (int j = 1; j <= n; ++j) {
      if (u.trans(i + 1, j) > 0) ++outs;
      if (u.trans(j, i + 1) > 0) ++ins;
    }
    const State& st = u.states[i];
    if (ghmm_cstate_alloc(&s, st.num_mixtures(), ins, outs, 1) != 0) throw std::runtime_error("GHMM: cstate_alloc failed");
    s.M = st.num_mixtures();
    s.pi = u.trans(0, i + 1);
    s.fix = 0;
    int k = 0;
    for (int j = 1; j <= n; ++j) {
      if (u.trans(i + 1, j) > 0) {
        s.out_id[k] = j - 1;
        s.out_a[0][k] = u.trans(i + 1, j) / (1 - exit_);
        ++k;
      }
    }
    k = 0;
    for (int j = 1; j <= n; ++j) {
      if (u.trans(j, i + 1) > 0) {
        s.in_id[k] = j - 1;
        s.in_a[0][k] = u.trans(j, i + 1) / (1 - exit_);
        ++k;
      }
    }
    s.out_states = outs;
    s.in_states = ins;
    for (int m = 0; m < st.num_mixtures(); ++m) {
      s.c[m] = st.weights(m);
      ghmm_c_emission& e = s.e[m];
      e.type = multinormal;
      e.dimension = dim;
      if (ghmm_c_emission_alloc(&e, dim) != 0) throw std::runtime_error("GHMM: emission_alloc failed");
      double det = 1;
      for (int a = 0; a < dim; ++a) {
        e.mean.vec[a] = st.means(a, m);
        det *= st.vars(a, m);
        for (int b = 0; b < dim; ++b) {
          const bool d = a == b;
          e.variance.mat[a * dim + b] = d ? st.vars(a, m) : 0.0;
          e.sigmainv[a * dim + b] = d ? 1.0 / st.vars(a, m) : 0.0;
          e.sigmacd[a * dim + b] = d ? std::sqrt(st.vars(a, m)) : 0.0;
        }
      }
      e.det = det;
      e.fixed = 0;
    }
  }
}

GhmmModel::~GhmmModel() {
  if (model_) ghmm_cmodel_free(&model_);
}

namespace {
std::vector<double> flatten(const Eigen::MatrixXd& frames) {
  return std::vector<double>(frames.data(), frames.data() + frames.size());  // column = frame
}
}  // namespace

bool GhmmModel::log_likelihood(const Eigen::MatrixXd& frames, double& out) const {
  std::vector<double> o = flatten(frames);
  // GHMM counts the sequence length in doubles (frames x dim) for multivariate models.
  return ghmm_cmodel_logp(model_, o.data(), static_cast<int>(frames.size()), &out) == 0;
}

std::vector<int> GhmmModel::viterbi(const Eigen::MatrixXd& frames, double& log_p) const {
  std::vector<double> o = flatten(frames);
  int* path = ghmm_cmodel_viterbi(model_, o.data(), static_cast<int>(frames.size()), &log_p);
  std::vector<int> out;
  if (!path) return out;
  out.assign(path, path + frames.cols());
  std::free(path);
  return out;
}

double GhmmModel::baum_welch(const std::vector<Eigen::MatrixXd>& seqs, int iterations) {
  ghmm_cseq* sq = ghmm_cseq_calloc(static_cast<long>(seqs.size()));
  if (!sq) return std::numeric_limits<double>::quiet_NaN();
  sq->dim = model_->dim;
  for (size_t i = 0; i < seqs.size(); ++i) {
    const size_t len = static_cast<size_t>(seqs[i].size());
    sq->seq[i] = static_cast<double*>(std::malloc(len * sizeof(double)));
    std::memcpy(sq->seq[i], seqs[i].data(), len * sizeof(double));
    sq->seq_len[i] = static_cast<int>(seqs[i].size());  // GHMM counts doubles (frames x dim)
    sq->seq_w[i] = 1.0;
  }
  sq->total_w = static_cast<double>(seqs.size());
  double logp = 0;
  ghmm_cmodel_baum_welch_context ctx{};
  ctx.smo = model_;
  ctx.sqd = sq;
  ctx.logp = &logp;
  ctx.eps = 0.0;
  ctx.max_iter = iterations;
  const int rc = ghmm_cmodel_baum_welch(&ctx);
  ghmm_cseq_free(&sq);
  return rc == 0 ? logp : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace pbi::hmm::testing
