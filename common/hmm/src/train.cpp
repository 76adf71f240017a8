#include "hmm/train.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

namespace pbi::hmm {

Status check_frames(const Eigen::MatrixXd& frames, const std::string& name) {
  for (Eigen::Index t = 0; t < frames.cols(); ++t) {
    for (Eigen::Index d = 0; d < frames.rows(); ++d) {
      if (!std::isfinite(frames(d, t))) {
        std::ostringstream os;
        os << name << ": frame " << t + 1 << " channel " << d + 1 << " is " << frames(d, t)
           << "; frames must be finite numbers";
        return Error(os.str());
      }
    }
  }
  return Status::Ok();
}

Expected<GlobalStats> global_stats(const std::vector<Sentence>& data) {
  Eigen::Index dim = -1;
  for (const Sentence& s : data) {
    if (s.frames.cols() > 0) {
      dim = s.frames.rows();
      break;
    }
  }
  if (dim < 0) return Error("global statistics: no frames in " + std::to_string(data.size()) + " sentences");
  // Two passes (mean, then centred squares) for precision.
  GlobalStats g;
  g.mean = Eigen::VectorXd::Zero(dim);
  for (const Sentence& s : data) {
    if (s.frames.cols() == 0 || s.frames.rows() != dim || !check_frames(s.frames, s.name)) continue;
    g.mean += s.frames.rowwise().sum();
    g.frames += s.frames.cols();
  }
  if (g.frames == 0) return Error("global statistics: no valid frames");
  g.mean /= static_cast<double>(g.frames);
  g.var = Eigen::VectorXd::Zero(dim);
  for (const Sentence& s : data) {
    if (s.frames.cols() == 0 || s.frames.rows() != dim || !check_frames(s.frames, s.name)) continue;
    g.var += (s.frames.colwise() - g.mean).array().square().matrix().rowwise().sum();
  }
  g.var /= static_cast<double>(g.frames);
  return g;
}

namespace {
// Component m of M gets mean + offset(m) * sd, offsets 0, +0.2, -0.2, +0.4, -0.4, ...
double spread(int m) {
  if (m == 0) return 0.0;
  const int k = (m + 1) / 2;
  return (m % 2 == 1 ? 0.2 : -0.2) * k;
}

void set_state(State& st, const Eigen::VectorXd& mean, const Eigen::VectorXd& var) {
  const int mix = st.num_mixtures();
  const Eigen::VectorXd sd = var.array().sqrt();
  for (int m = 0; m < mix; ++m) {
    st.means.col(m) = mean + spread(m) * sd;
    st.vars.col(m) = var;
  }
  st.weights.setConstant(1.0 / mix);
}

Eigen::VectorXd make_floor(const Eigen::VectorXd& var, const TrainOptions& o) {
  return (var * o.var_floor_fraction).cwiseMax(o.absolute_var_floor);
}
}  // namespace

void flat_start(ModelSet& models, const GlobalStats& stats, const TrainOptions& options) {
  const Eigen::VectorXd floor = make_floor(stats.var, options);
  models.set_var_floor(floor);
  const Eigen::VectorXd var = stats.var.cwiseMax(floor);
  for (Unit& u : models.mutable_units()) {
    for (State& st : u.states) set_state(st, stats.mean, var);
  }
}

void split_mixtures(ModelSet& models, int target) {
  for (Unit& u : models.mutable_units()) {
    for (State& st : u.states) {
      while (st.num_mixtures() < target) {
        const int m = st.num_mixtures();
        Eigen::Index heavy;
        st.weights.maxCoeff(&heavy);
        const Eigen::VectorXd sd = st.vars.col(heavy).array().sqrt();
        st.weights.conservativeResize(m + 1);
        st.means.conservativeResize(Eigen::NoChange, m + 1);
        st.vars.conservativeResize(Eigen::NoChange, m + 1);
        st.weights(heavy) *= 0.5;
        st.weights(m) = st.weights(heavy);
        st.means.col(m) = st.means.col(heavy) - 0.2 * sd;
        st.means.col(heavy) += 0.2 * sd;
        st.vars.col(m) = st.vars.col(heavy);
      }
    }
  }
  models.reindex();
}

Accumulator::Accumulator(const ModelSet& models) {
  const int dim = models.dim();
  centre_ = Eigen::VectorXd::Zero(dim);
  for (int s = 0; s < models.num_states(); ++s) centre_ += models.state(s).means.rowwise().mean();
  if (models.num_states() > 0) centre_ /= models.num_states();
  occ_ = Eigen::VectorXd::Zero(models.num_gaussians());
  sum_ = Eigen::MatrixXd::Zero(dim, models.num_gaussians());
  sq_ = Eigen::MatrixXd::Zero(dim, models.num_gaussians());
  for (const Unit& u : models.units()) trans_.push_back(Eigen::MatrixXd::Zero(u.trans.rows(), u.trans.cols()));
  examples_.assign(models.units().size(), 0);
}

double Accumulator::add(const ModelSet& models, const EmissionTable& table, const Chain& chain,
                        const Eigen::MatrixXd& frames, double beam) {
  const auto& states = chain.emission_states();
  Eigen::MatrixXd gauss, ll;
  table.compute(frames, states, gauss, ll);
  Lattice beta, alpha;
  const double lp_b = backward(chain, ll, beta, beam);
  if (is_log_zero(lp_b)) return kLogZero;
  const double lp = forward(chain, ll, &alpha, &beta);
  if (is_log_zero(lp)) return kLogZero;
  const Eigen::Index t_len = frames.cols();
  const int nn = chain.num_nodes();
  // State posteriors per density row.
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(states.size()), t_len);
  for (Eigen::Index t = 1; t <= t_len; ++t) {
    for (int n = 0; n < nn; ++n) {
      const int row = chain.nodes()[n].row;
      if (row < 0) continue;
      const double a = alpha(t, n), b = beta(t, n);
      if (is_log_zero(a) || is_log_zero(b)) continue;
      gamma(row, t - 1) += std::exp(a + b - lp);
    }
  }
  // Component posteriors, then statistics by matrix products.
  Eigen::MatrixXd post(gauss.rows(), t_len);
  int r = 0;
  for (size_t k = 0; k < states.size(); ++k) {
    const int m = table.state_end(states[k]) - table.state_begin(states[k]);
    for (int i = 0; i < m; ++i, ++r) {
      post.row(r) = gamma.row(k).array() * (gauss.row(r) - ll.row(k)).array().exp();
    }
  }
  const Eigen::MatrixXd xc = frames.colwise() - centre_;
  const Eigen::MatrixXd s1 = xc * post.transpose();
  const Eigen::MatrixXd s2 = xc.array().square().matrix() * post.transpose();
  const Eigen::VectorXd o = post.rowwise().sum();
  r = 0;
  for (int s : states) {
    const int b = models.first_gaussian(s), m = table.state_end(s) - table.state_begin(s);
    occ_.segment(b, m) += o.segment(r, m);
    sum_.middleCols(b, m) += s1.middleCols(r, m);
    sq_.middleCols(b, m) += s2.middleCols(r, m);
    r += m;
  }
  // Transition counts.
  for (const ChainArc& a : chain.arcs()) {
    const int u = chain.units()[a.pos];
    double c = 0;
    if (chain.emitting(a.to)) {
      const int row = chain.nodes()[a.to].row;
      for (Eigen::Index t = 1; t <= t_len; ++t) {
        const double x = alpha(t - 1, a.from), y = beta(t, a.to);
        if (is_log_zero(x) || is_log_zero(y)) continue;
        c += std::exp(x + a.logp + ll(row, t - 1) + y - lp);
      }
    } else {
      for (Eigen::Index t = 0; t <= t_len; ++t) {
        const double x = alpha(t, a.from), y = beta(t, a.to);
        if (is_log_zero(x) || is_log_zero(y)) continue;
        c += std::exp(x + a.logp + y - lp);
      }
    }
    trans_[u](a.from_local, a.to_local) += c;
  }
  std::vector<int> seen;
  for (int u : chain.units()) {
    if (std::find(seen.begin(), seen.end(), u) == seen.end()) {
      seen.push_back(u);
      ++examples_[u];
    }
  }
  log_likelihood_ += lp;
  frames_ += t_len;
  ++sentences_;
  return lp;
}

void Accumulator::merge(const Accumulator& o) {
  occ_ += o.occ_;
  sum_ += o.sum_ + (o.centre_ - centre_) * o.occ_.transpose();
  // sq about our centre: sum g (x - c)^2 = sum g (x - c')^2 + 2 (c' - c) sum g (x - c') + g (c' - c)^2
  const Eigen::VectorXd dc = o.centre_ - centre_;
  sq_ += o.sq_ + 2.0 * (dc.asDiagonal() * o.sum_) +
         dc.array().square().matrix() * o.occ_.transpose();
  for (size_t u = 0; u < trans_.size(); ++u) {
    trans_[u] += o.trans_[u];
    examples_[u] += o.examples_[u];
  }
  log_likelihood_ += o.log_likelihood_;
  frames_ += o.frames_;
  sentences_ += o.sentences_;
}

Eigen::MatrixXd Accumulator::first_order() const { return sum_ + centre_ * occ_.transpose(); }

Eigen::MatrixXd Accumulator::second_order() const {
  return sq_ + 2.0 * (centre_.asDiagonal() * sum_) + centre_.array().square().matrix() * occ_.transpose();
}

namespace {
struct Prepared {
  const Sentence* sentence;
  std::vector<int> units;
};

void accumulate_range(const ModelSet& models, const EmissionTable& table,
                      const std::vector<Prepared>& items, size_t begin, size_t end, double beam,
                      Accumulator& acc, std::vector<std::string>& warnings) {
  for (size_t i = begin; i < end; ++i) {
    const Sentence& s = *items[i].sentence;
    const Chain chain(models, items[i].units);
    const double lp = acc.add(models, table, chain, s.frames, beam);
    if (is_log_zero(lp)) {
      warnings.push_back(s.name + ": " + std::to_string(s.frames.cols()) +
                         " frames cannot pass through its " + std::to_string(s.labels.size()) +
                         " labels (too short, or pruned by the beam); skipped");
    }
  }
}
}  // namespace

Expected<Accumulator> accumulate(const ModelSet& models, const std::vector<Sentence>& data,
                                 const TrainOptions& options, IterationReport& report) {
  std::vector<Prepared> items;
  for (const Sentence& s : data) {
    auto units = units_of_words(models, s.labels);
    if (!units) return Error(s.name + ": " + units.error().message());
    if (s.frames.cols() == 0) {
      report.warnings.push_back(s.name + ": no frames; skipped");
      ++report.skipped;
      continue;
    }
    if (s.frames.rows() != models.dim()) {
      return Error(s.name + ": frames have " + std::to_string(s.frames.rows()) +
                   " channels, the model set " + std::to_string(models.dim()));
    }
    if (Status st = check_frames(s.frames, s.name); !st) {
      report.warnings.push_back(st.error().message() + "; sentence skipped");
      ++report.skipped;
      continue;
    }
    if (s.labels.empty()) {
      report.warnings.push_back(s.name + ": no labels; skipped");
      ++report.skipped;
      continue;
    }
    items.push_back(Prepared{&s, std::move(units.value())});
  }
  const EmissionTable table(models);
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(items.size())));
  std::vector<Accumulator> accs(threads, Accumulator(models));
  std::vector<std::vector<std::string>> warns(threads);
  // Contiguous chunks balanced by frame count, so the partition is deterministic.
  long total = 0;
  for (const auto& it : items) total += it.sentence->frames.cols();
  std::vector<size_t> cut{0};
  long run = 0;
  for (size_t i = 0; i < items.size() && static_cast<int>(cut.size()) < threads; ++i) {
    run += items[i].sentence->frames.cols();
    if (run * threads >= total * static_cast<long>(cut.size())) cut.push_back(i + 1);
  }
  while (static_cast<int>(cut.size()) <= threads) cut.push_back(items.size());
  cut.back() = items.size();
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) {
    pool.emplace_back([&, k] {
      accumulate_range(models, table, items, cut[k], cut[k + 1], options.beam, accs[k], warns[k]);
    });
  }
  accumulate_range(models, table, items, cut[0], cut[1], options.beam, accs[0], warns[0]);
  for (auto& th : pool) th.join();
  for (int k = 1; k < threads; ++k) accs[0].merge(accs[k]);
  for (auto& w : warns) {
    report.skipped += static_cast<int>(w.size());
    report.warnings.insert(report.warnings.end(), w.begin(), w.end());
  }
  report.log_likelihood = accs[0].log_likelihood();
  report.frames = accs[0].frames();
  report.sentences = accs[0].sentences();
  return std::move(accs[0]);
}

void update(ModelSet& models, const Accumulator& acc, const TrainOptions& o, IterationReport& report) {
  const Eigen::MatrixXd s1 = acc.first_order(), s2 = acc.second_order();
  const Eigen::VectorXd& occ = acc.occupancy();
  const Eigen::VectorXd& floor = models.var_floor();
  const bool has_floor = floor.size() == models.dim();
  for (int u = 0; u < static_cast<int>(models.units().size()); ++u) {
    Unit& unit = models.mutable_units()[u];
    if (acc.examples()[u] < o.min_examples) {
      if (acc.examples()[u] > 0 || o.min_examples > 0) {
        report.warnings.push_back("unit '" + unit.name + "': seen in " +
                                  std::to_string(acc.examples()[u]) + " sentences, fewer than " +
                                  std::to_string(o.min_examples) + "; not updated");
      }
      continue;
    }
    for (int s = 0; s < unit.num_states(); ++s) {
      State& st = unit.states[s];
      const int g0 = models.gaussian_index(u, s, 0);
      const double socc = occ.segment(g0, st.num_mixtures()).sum();
      if (!(socc > 0)) continue;
      for (int m = 0; m < st.num_mixtures(); ++m) {
        const int g = g0 + m;
        if (occ(g) < o.min_gaussian_occupancy || !(occ(g) > 0)) continue;
        const Eigen::VectorXd mean = s1.col(g) / occ(g);
        if (o.update_means) st.means.col(m) = mean;
        if (o.update_vars) {
          Eigen::VectorXd var = s2.col(g) / occ(g) - mean.array().square().matrix();
          var = var.cwiseMax(o.absolute_var_floor);
          if (has_floor) var = var.cwiseMax(floor);
          st.vars.col(m) = var;
        }
      }
      if (o.update_weights && st.num_mixtures() > 1) {
        Eigen::VectorXd w = (occ.segment(g0, st.num_mixtures()) / socc).cwiseMax(o.mixture_weight_floor);
        st.weights = w / w.sum();
      }
    }
    if (o.update_transitions) {
      const Eigen::MatrixXd& c = acc.transitions()[u];
      for (int i = 0; i <= unit.num_states(); ++i) {
        const double rs = c.row(i).sum();
        if (rs > 0) unit.trans.row(i) = c.row(i) / rs;
      }
    }
  }
}

Expected<IterationReport> embedded_iteration(ModelSet& models, const std::vector<Sentence>& data,
                                             const TrainOptions& options) {
  IterationReport report;
  auto acc = accumulate(models, data, options, report);
  if (!acc) return acc.error();
  if (report.sentences == 0) return Error("training: none of " + std::to_string(data.size()) + " sentences could be used");
  update(models, acc.value(), options, report);
  return report;
}

namespace {

// Calls f(state, frame) for each usable frame of `data`, with the state a flat start
// gives it: the sentence's states in order, each an equal share of its frames.
template <class F>
Status each_uniform_frame(const ModelSet& models, const std::vector<Sentence>& data, F&& f) {
  for (const Sentence& s : data) {
    auto units = units_of_words(models, s.labels);
    if (!units) return Error(s.name + ": " + units.error().message());
    if (s.frames.cols() == 0 || s.frames.rows() != models.dim() || !check_frames(s.frames, s.name)) continue;
    std::vector<int> seq;
    for (int u : units.value()) {
      for (int k = 0; k < models.units()[u].num_states(); ++k) seq.push_back(models.state_index(u, k));
    }
    const Eigen::Index t_len = s.frames.cols();
    for (Eigen::Index t = 0; t < t_len; ++t) {
      f(seq[static_cast<size_t>(t * static_cast<Eigen::Index>(seq.size()) / t_len)], s.frames.col(t));
    }
  }
  return Status::Ok();
}

}  // namespace

Status init_uniform(ModelSet& models, const std::vector<Sentence>& data, const TrainOptions& options) {
  const int dim = models.dim();
  const int ns = models.num_states();
  Eigen::VectorXd n = Eigen::VectorXd::Zero(ns);
  Eigen::MatrixXd s1 = Eigen::MatrixXd::Zero(dim, ns), s2 = Eigen::MatrixXd::Zero(dim, ns);
  Eigen::VectorXd gm = Eigen::VectorXd::Zero(dim);
  long total = 0;
  const Status counted = each_uniform_frame(models, data, [&](int g, const auto& frame) {
    n(g) += 1;
    s1.col(g) += frame;
    gm += frame;
    ++total;
  });
  if (!counted) return counted;
  if (total == 0) return Error("uniform initialisation: no valid frames");
  gm /= static_cast<double>(total);
  // Centred second pass for precision.
  const Status centred = each_uniform_frame(models, data, [&](int g, const auto& frame) {
    const Eigen::VectorXd mean = s1.col(g) / n(g);
    s2.col(g) += (frame - mean).array().square().matrix();
  });
  if (!centred) return centred;
  Eigen::VectorXd gvar = Eigen::VectorXd::Zero(dim);
  for (int g = 0; g < ns; ++g) {
    if (n(g) > 0) gvar += s2.col(g) + n(g) * (s1.col(g) / n(g) - gm).array().square().matrix();
  }
  gvar /= static_cast<double>(total);
  const Eigen::VectorXd floor = make_floor(gvar, options);
  models.set_var_floor(floor);
  for (int g = 0; g < ns; ++g) {
    if (n(g) < 1) continue;
    const Eigen::VectorXd var = n(g) >= 2 ? Eigen::VectorXd((s2.col(g) / n(g)).cwiseMax(floor)) : gvar.cwiseMax(floor);
    set_state(models.mutable_state(g), s1.col(g) / n(g), var);
  }
  return Status::Ok();
}

Expected<std::vector<IterationReport>> train_isolated(
    ModelSet& models, const std::vector<Sentence>& segments, int iterations,
    const TrainOptions& options, const std::function<void(int, const IterationReport&)>& progress) {
  for (const Sentence& s : segments) {
    if (s.labels.size() != 1) {
      return Error(s.name + ": isolated-word training needs exactly one label per segment, found " +
                   std::to_string(s.labels.size()));
    }
  }
  if (Status st = init_uniform(models, segments, options); !st) return st.error();
  std::vector<IterationReport> reports;
  for (int i = 0; i < iterations; ++i) {
    auto r = embedded_iteration(models, segments, options);
    if (!r) return r.error();
    if (progress) progress(i + 1, r.value());
    reports.push_back(std::move(r.value()));
  }
  return reports;
}

}  // namespace pbi::hmm
