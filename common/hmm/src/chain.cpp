#include "hmm/chain.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace pbi::hmm {

Chain::Chain(const ModelSet& models, const std::vector<int>& units) : units_(units) {
  std::map<int, int> row_of_state;
  auto add_node = [&](Node nd) {
    nodes_.push_back(nd);
    return static_cast<int>(nodes_.size()) - 1;
  };
  boundary_.push_back(add_node(Node{-1, 0, 0}));
  for (int k = 0; k < static_cast<int>(units.size()); ++k) {
    const Unit& u = models.units()[units[k]];
    const int n = u.num_states();
    const int entry = boundary_.back();
    std::vector<int> emit(n);
    for (int s = 0; s < n; ++s) {
      const int g = models.state_index(units[k], s);
      auto [it, inserted] = row_of_state.try_emplace(g, static_cast<int>(emission_states_.size()));
      if (inserted) emission_states_.push_back(g);
      emit[s] = add_node(Node{it->second, k, s + 1});
    }
    const int exit = add_node(Node{-1, k, n + 1});
    boundary_.push_back(exit);
    for (int i = 0; i <= n; ++i) {
      for (int j = 1; j <= n + 1; ++j) {
        const double a = u.trans(i, j);
        if (a <= 0.0) continue;
        const int from = i == 0 ? entry : emit[i - 1];
        const int to = j == n + 1 ? exit : emit[j - 1];
        arcs_.push_back(ChainArc{from, to, std::log(a), k, i, j});
      }
    }
  }
  const int nn = num_nodes();
  auto build = [&](bool incoming, std::vector<int>& off, std::vector<int>& idx) {
    off.assign(nn + 1, 0);
    for (const ChainArc& a : arcs_) ++off[(incoming ? a.to : a.from) + 1];
    for (int i = 0; i < nn; ++i) off[i + 1] += off[i];
    idx.resize(arcs_.size());
    std::vector<int> fill(off.begin(), off.end() - 1);
    for (int i = 0; i < static_cast<int>(arcs_.size()); ++i) {
      idx[fill[incoming ? arcs_[i].to : arcs_[i].from]++] = i;
    }
  };
  build(true, in_off_, in_);
  build(false, out_off_, out_);
}

Expected<std::vector<int>> units_of_words(const ModelSet& models,
                                          const std::vector<std::string>& words,
                                          std::vector<int>* word_of_pos) {
  std::vector<int> units;
  if (word_of_pos) word_of_pos->clear();
  for (size_t i = 0; i < words.size(); ++i) {
    const int w = models.find_word(words[i]);
    if (w < 0) return Error("label '" + words[i] + "' is not a word of the model set");
    for (int u : models.words()[w].units) {
      units.push_back(u);
      if (word_of_pos) word_of_pos->push_back(static_cast<int>(i));
    }
  }
  return units;
}

double forward(const Chain& chain, const Eigen::MatrixXd& ll, Lattice* alpha_out,
               const Lattice* mask) {
  const int nn = chain.num_nodes();
  const Eigen::Index t_len = ll.cols();
  Lattice local;
  Lattice& alpha = alpha_out ? *alpha_out : local;
  alpha.setConstant(t_len + 1, nn, kLogZero);
  const auto& arcs = chain.arcs();
  for (Eigen::Index t = 0; t <= t_len; ++t) {
    for (int n = 0; n < nn; ++n) {
      if (mask && is_log_zero((*mask)(t, n))) continue;
      const bool emit = chain.emitting(n);
      if (t == 0 && n == 0) {
        alpha(0, 0) = 0.0;
        continue;
      }
      if (emit && t == 0) continue;
      const Eigen::Index src = emit ? t - 1 : t;
      double acc = kLogZero;
      for (const int* p = chain.in_begin(n); p != chain.in_end(n); ++p) {
        const ChainArc& a = arcs[*p];
        const double v = alpha(src, a.from);
        if (!is_log_zero(v)) acc = log_add(acc, v + a.logp);
      }
      if (emit && !is_log_zero(acc)) acc += ll(chain.nodes()[n].row, t - 1);
      alpha(t, n) = acc;
    }
  }
  return alpha(t_len, nn - 1);
}

double backward(const Chain& chain, const Eigen::MatrixXd& ll, Lattice& beta, double beam) {
  const int nn = chain.num_nodes();
  const Eigen::Index t_len = ll.cols();
  beta.setConstant(t_len + 1, nn, kLogZero);
  const auto& arcs = chain.arcs();
  for (Eigen::Index t = t_len; t >= 0; --t) {
    double best = kLogZero;
    for (int n = nn - 1; n >= 0; --n) {
      if (t == t_len && n == nn - 1) {
        beta(t, n) = 0.0;
        best = 0.0;
        continue;
      }
      double acc = kLogZero;
      for (const int* p = chain.out_begin(n); p != chain.out_end(n); ++p) {
        const ChainArc& a = arcs[*p];
        if (chain.emitting(a.to)) {
          if (t == t_len) continue;
          const double v = beta(t + 1, a.to);
          if (!is_log_zero(v)) acc = log_add(acc, v + a.logp + ll(chain.nodes()[a.to].row, t));
        } else {
          const double v = beta(t, a.to);
          if (!is_log_zero(v)) acc = log_add(acc, v + a.logp);
        }
      }
      beta(t, n) = acc;
      best = std::max(best, acc);
    }
    if (beam > 0.0 && !is_log_zero(best)) {
      for (int n = 0; n < nn; ++n) {
        if (beta(t, n) < best - beam) beta(t, n) = kLogZero;
      }
    }
  }
  return beta(0, 0);
}

namespace {
struct Trellis {
  Lattice delta;
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> back;  // arc index
};

Trellis run_viterbi(const Chain& chain, const Eigen::MatrixXd& ll) {
  const int nn = chain.num_nodes();
  const Eigen::Index t_len = ll.cols();
  Trellis tr;
  tr.delta.setConstant(t_len + 1, nn, kLogZero);
  tr.back.setConstant(t_len + 1, nn, -1);
  const auto& arcs = chain.arcs();
  for (Eigen::Index t = 0; t <= t_len; ++t) {
    for (int n = 0; n < nn; ++n) {
      const bool emit = chain.emitting(n);
      if (t == 0 && n == 0) {
        tr.delta(0, 0) = 0.0;
        continue;
      }
      if (emit && t == 0) continue;
      const Eigen::Index src = emit ? t - 1 : t;
      double best = kLogZero;
      int arg = -1;
      for (const int* p = chain.in_begin(n); p != chain.in_end(n); ++p) {
        const ChainArc& a = arcs[*p];
        const double v = tr.delta(src, a.from);
        if (is_log_zero(v)) continue;
        if (v + a.logp > best) {
          best = v + a.logp;
          arg = *p;
        }
      }
      if (arg >= 0 && emit) best += ll(chain.nodes()[n].row, t - 1);
      tr.delta(t, n) = arg >= 0 ? best : kLogZero;
      tr.back(t, n) = arg;
    }
  }
  return tr;
}
}  // namespace

ViterbiPath viterbi(const Chain& chain, const Eigen::MatrixXd& ll) {
  const Trellis tr = run_viterbi(chain, ll);
  const Eigen::Index t_len = ll.cols();
  ViterbiPath out;
  const int last = chain.num_nodes() - 1;
  if (is_log_zero(tr.delta(t_len, last))) return out;
  out.log_likelihood = tr.delta(t_len, last);
  out.nodes.assign(t_len, -1);
  Eigen::Index t = t_len;
  int n = last;
  while (!(t == 0 && n == 0)) {
    const int a = tr.back(t, n);
    if (chain.emitting(n)) {
      out.nodes[t - 1] = n;
      n = chain.arcs()[a].from;
      --t;
    } else {
      n = chain.arcs()[a].from;
    }
  }
  return out;
}

Alignment align(const Chain& chain, const Eigen::MatrixXd& ll, const std::vector<int>& word_of_pos) {
  Alignment al;
  const Trellis tr = run_viterbi(chain, ll);
  const int t_len = static_cast<int>(ll.cols());
  const int last = chain.num_nodes() - 1;
  if (is_log_zero(tr.delta(t_len, last))) return al;
  al.log_likelihood = tr.delta(t_len, last);
  std::vector<int> path(t_len);
  std::vector<double> cum(t_len);
  {
    int t = t_len, n = last;
    while (!(t == 0 && n == 0)) {
      const int a = tr.back(t, n);
      if (chain.emitting(n)) {
        path[t - 1] = n;
        cum[t - 1] = tr.delta(t, n);
        --t;
      }
      n = chain.arcs()[a].from;
    }
  }
  const int k_len = static_cast<int>(chain.units().size());
  al.states.resize(t_len);
  for (int t = 0; t < t_len; ++t) {
    al.states[t] = chain.emission_states()[chain.nodes()[path[t]].row];
  }
  // Unit segments: frames whose node belongs to position k; tee units passed in zero
  // frames get an empty segment at the boundary.
  int t = 0;
  for (int k = 0; k < k_len; ++k) {
    Segment s{chain.units()[k], t, t - 1, 0.0};
    while (t < t_len && chain.nodes()[path[t]].pos == k) ++t;
    s.end = t - 1;
    const double before = s.start > 0 ? cum[s.start - 1] : 0.0;
    const double after = s.end >= 0 ? cum[s.end] : 0.0;
    s.score = s.end >= s.start ? after - before : 0.0;
    al.units.push_back(s);
  }
  if (!al.units.empty()) al.units.back().score += al.log_likelihood - (t_len > 0 ? cum[t_len - 1] : 0.0);
  if (!word_of_pos.empty()) {
    for (int k = 0; k < k_len; ++k) {
      const Segment& u = al.units[k];
      if (al.words.empty() || al.words.back().index != word_of_pos[k]) {
        al.words.push_back(Segment{word_of_pos[k], u.start, u.end, u.score});
      } else {
        al.words.back().end = u.end;
        al.words.back().score += u.score;
      }
    }
  }
  return al;
}

}  // namespace pbi::hmm
