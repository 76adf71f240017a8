#include "hmm/mllr.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <sstream>

#include "hmm/chain.hpp"
#include "hmm/emission.hpp"

namespace pbi::hmm {

std::string model_signature(const ModelSet& models) {
  std::ostringstream os;
  os << "d" << models.dim();
  for (const Unit& u : models.units()) {
    os << ';' << u.name << ':';
    for (const State& s : u.states) os << s.num_mixtures() << ',';
  }
  // FNV-1a of the description keeps the signature short.
  const std::string text = os.str();
  unsigned long long h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  std::ostringstream out;
  out << "d" << models.dim() << "-u" << models.units().size() << "-g" << models.num_gaussians() << "-"
      << std::hex << h;
  return out.str();
}

Expected<ModelSet> apply(const ModelSet& base, const MllrTransform& t) {
  const std::string sig = model_signature(base);
  if (t.base_signature != sig) {
    return Error("MLLR transform was estimated for models '" + t.base_signature +
                 "', these are '" + sig + "'; adapt again from these models");
  }
  if (static_cast<int>(t.gaussian_class.size()) != base.num_gaussians()) {
    return Error("MLLR transform covers " + std::to_string(t.gaussian_class.size()) + " Gaussians, models have " +
                 std::to_string(base.num_gaussians()));
  }
  const int dim = base.dim();
  for (size_t c = 0; c < t.classes.size(); ++c) {
    const auto& k = t.classes[c];
    if (k.w.rows() != dim || k.w.cols() != dim + 1 || !k.w.allFinite() ||
        (k.h.size() != 0 && (k.h.size() != dim || !k.h.allFinite() || (k.h.array() <= 0).any()))) {
      return Error("MLLR transform class " + std::to_string(c) + ": W must be finite " + std::to_string(dim) + "x" +
                   std::to_string(dim + 1) + " and h finite, positive, " + std::to_string(dim) + " values");
    }
  }
  ModelSet out = base;
  const Eigen::VectorXd& floor = base.var_floor();
  for (int s = 0; s < base.num_states(); ++s) {
    State& st = out.mutable_state(s);
    for (int m = 0; m < st.num_mixtures(); ++m) {
      const int cls = t.gaussian_class[base.first_gaussian(s) + m];
      if (cls < 0 || cls >= static_cast<int>(t.classes.size())) {
        return Error("MLLR transform: Gaussian " + std::to_string(base.first_gaussian(s) + m) + " has class " +
                     std::to_string(cls) + " of " + std::to_string(t.classes.size()));
      }
      const auto& k = t.classes[cls];
      const Eigen::VectorXd mu = st.means.col(m);
      st.means.col(m) = k.w.col(0) + k.w.rightCols(dim) * mu;
      if (k.h.size() == dim) {
        Eigen::VectorXd v = st.vars.col(m).cwiseProduct(k.h);
        if (floor.size() == dim) v = v.cwiseMax(floor);
        st.vars.col(m) = v;
      }
    }
  }
  return out;
}

MllrAdapter::MllrAdapter(const ModelSet& base, const MllrOptions& options)
    : base_(&base), opt_(options), current_(base), acc_(base) {
  const int g_total = base.num_gaussians();
  const int dim = base.dim();
  base_means_.resize(dim, g_total);
  base_vars_.resize(dim, g_total);
  for (int s = 0; s < base.num_states(); ++s) {
    const State& st = base.state(s);
    for (int m = 0; m < st.num_mixtures(); ++m) {
      base_means_.col(base.first_gaussian(s) + m) = st.means.col(m);
      base_vars_.col(base.first_gaussian(s) + m) = st.vars.col(m);
    }
  }
  // Regression tree: split the leaf with most Gaussians by 2-means on variance-normalised
  // means, until max_classes leaves or nothing can be split.
  TreeNode root;
  for (int g = 0; g < g_total; ++g) root.gaussians.push_back(g);
  tree_.push_back(root);
  leaves_.push_back(0);
  const Eigen::VectorXd scale = base_vars_.rowwise().mean().cwiseSqrt().cwiseInverse();
  while (static_cast<int>(leaves_.size()) < opt_.max_classes) {
    auto it = std::max_element(leaves_.begin(), leaves_.end(), [&](int a, int b) {
      return tree_[a].gaussians.size() < tree_[b].gaussians.size();
    });
    const int leaf = *it;
    const std::vector<int> gs = tree_[leaf].gaussians;
    if (gs.size() < 2) break;
    // Initial centres: the two Gaussians farthest apart along the axis of largest spread.
    Eigen::MatrixXd x(dim, static_cast<Eigen::Index>(gs.size()));
    for (size_t i = 0; i < gs.size(); ++i) x.col(static_cast<Eigen::Index>(i)) = base_means_.col(gs[i]).cwiseProduct(scale);
    const Eigen::VectorXd mean = x.rowwise().mean();
    const Eigen::VectorXd spread = (x.colwise() - mean).array().square().rowwise().sum();
    Eigen::Index axis;
    spread.maxCoeff(&axis);
    Eigen::Index lo, hi;
    x.row(axis).minCoeff(&lo);
    x.row(axis).maxCoeff(&hi);
    Eigen::VectorXd c0 = x.col(lo), c1 = x.col(hi);
    std::vector<int> side(gs.size(), 0);
    for (int iter = 0; iter < 20; ++iter) {
      for (size_t i = 0; i < gs.size(); ++i) {
        const auto xi = x.col(static_cast<Eigen::Index>(i));
        side[i] = (xi - c1).squaredNorm() < (xi - c0).squaredNorm();
      }
      Eigen::VectorXd n0 = Eigen::VectorXd::Zero(dim), n1 = n0;
      int k0 = 0, k1 = 0;
      for (size_t i = 0; i < gs.size(); ++i) {
        (side[i] ? n1 : n0) += x.col(static_cast<Eigen::Index>(i));
        (side[i] ? k1 : k0) += 1;
      }
      if (k0 == 0 || k1 == 0) break;
      c0 = n0 / k0;
      c1 = n1 / k1;
    }
    TreeNode a, b;
    a.parent = b.parent = leaf;
    for (size_t i = 0; i < gs.size(); ++i) (side[i] ? b : a).gaussians.push_back(gs[i]);
    if (a.gaussians.empty() || b.gaussians.empty()) break;
    tree_.push_back(a);
    tree_.push_back(b);
    *it = static_cast<int>(tree_.size()) - 2;
    leaves_.push_back(static_cast<int>(tree_.size()) - 1);
  }
  std::sort(leaves_.begin(), leaves_.end());
}

Status MllrAdapter::add(const Sentence& s) {
  auto units = units_of_words(current_, s.labels);
  if (!units) return Error(s.name + ": " + units.error().message());
  if (s.frames.rows() != base_->dim()) {
    return Error(s.name + ": frames have " + std::to_string(s.frames.rows()) + " channels, the models " +
                 std::to_string(base_->dim()));
  }
  if (s.frames.cols() == 0) return Error(s.name + ": no frames");
  if (Status st = check_frames(s.frames, s.name); !st) return st;
  const EmissionTable table(current_);
  const Chain chain(current_, *units);
  if (is_log_zero(acc_.add(current_, table, chain, s.frames, opt_.beam))) {
    return Error(s.name + ": " + std::to_string(s.frames.cols()) + " frames cannot pass through its " +
                 std::to_string(s.labels.size()) + " labels; not used for adaptation");
  }
  return Status::Ok();
}

Expected<std::vector<RecognisedWord>> MllrAdapter::add_unsupervised(const Eigen::MatrixXd& frames,
                                                                   const Network& network,
                                                                   const RecognizerOptions& options) {
  auto words = recognise(current_, network, frames, options);
  if (!words) return words.error();
  Sentence s{"unsupervised", frames, {}};
  for (const auto& w : *words) s.labels.push_back(w.name);
  if (s.labels.empty()) return words;
  if (Status st = add(s); !st) return st.error();
  return words;
}

MllrTransform::Class MllrAdapter::estimate_class(const std::vector<int>& gs, const Eigen::MatrixXd& s1,
                                                 const Eigen::MatrixXd& s2) const {
  const int dim = base_->dim();
  const Eigen::VectorXd& occ = acc_.occupancy();
  MllrTransform::Class k;
  k.w = Eigen::MatrixXd::Zero(dim, dim + 1);
  k.w.rightCols(dim).setIdentity();
  for (int g : gs) k.occupancy += occ(g);
  Eigen::VectorXd xi(dim + 1);
  for (int i = 0; i < dim; ++i) {
    Eigen::MatrixXd gm = Eigen::MatrixXd::Zero(dim + 1, dim + 1);
    Eigen::VectorXd kv = Eigen::VectorXd::Zero(dim + 1);
    for (int g : gs) {
      if (!(occ(g) > 0)) continue;
      xi(0) = 1.0;
      xi.tail(dim) = base_means_.col(g);
      const double iv = 1.0 / base_vars_(i, g);
      gm.noalias() += (occ(g) * iv) * xi * xi.transpose();
      kv.noalias() += (s1(i, g) * iv) * xi;
    }
    // Rank-deficient statistics (fewer distinct means than D+1) get the minimum-norm
    // solution rather than a blow-up.
    const Eigen::VectorXd w = gm.completeOrthogonalDecomposition().solve(kv);
    if (w.allFinite()) k.w.row(i) = w.transpose();
  }
  if (opt_.adapt_variances) {
    k.h = Eigen::VectorXd::Zero(dim);
    double total = 0;
    for (int g : gs) {
      if (!(occ(g) > 0)) continue;
      xi(0) = 1.0;
      xi.tail(dim) = base_means_.col(g);
      const Eigen::VectorXd mu = k.w * xi;
      const Eigen::ArrayXd dev = s2.col(g).array() - 2.0 * mu.array() * s1.col(g).array() + occ(g) * mu.array().square();
      k.h.array() += dev / base_vars_.col(g).array();
      total += occ(g);
    }
    if (total > 0) {
      k.h /= total;
      k.h = k.h.cwiseMax(1e-3);
    } else {
      k.h.setOnes();
    }
  }
  return k;
}

MllrTransform MllrAdapter::estimate() const {
  MllrTransform t;
  t.dim = base_->dim();
  t.base_signature = model_signature(*base_);
  t.gaussian_class.assign(base_->num_gaussians(), 0);
  const Eigen::MatrixXd s1 = acc_.first_order(), s2 = acc_.second_order();
  const Eigen::VectorXd& occ = acc_.occupancy();
  std::vector<int> class_of_node(tree_.size(), -1);
  for (int leaf : leaves_) {
    int node = leaf;
    auto occ_of = [&](int n) {
      double o = 0;
      for (int g : tree_[n].gaussians) o += occ(g);
      return o;
    };
    while (node != 0 && occ_of(node) < opt_.min_occupancy) node = tree_[node].parent;
    if (class_of_node[node] < 0) {
      class_of_node[node] = static_cast<int>(t.classes.size());
      if (occ_of(node) >= opt_.min_occupancy || node == 0) {
        MllrTransform::Class k = estimate_class(tree_[node].gaussians, s1, s2);
        if (occ_of(node) < opt_.min_occupancy) {  // not even the root has enough: identity
          k.w.setZero();
          k.w.rightCols(t.dim).setIdentity();
          if (k.h.size()) k.h.setOnes();
        }
        t.classes.push_back(std::move(k));
      }
    }
    for (int g : tree_[leaf].gaussians) t.gaussian_class[g] = class_of_node[node];
  }
  return t;
}

void MllrAdapter::update() {
  auto adapted = apply(*base_, estimate());
  if (adapted) current_ = std::move(adapted.value());
}

}  // namespace pbi::hmm
