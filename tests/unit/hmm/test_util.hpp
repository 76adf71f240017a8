// Shared helpers for the hmm tests: tiny models and a brute-force path enumerator that does
// not use Chain (it walks the units' own transition matrices), so forward/Viterbi results
// are checked against an independent computation.
#pragma once

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hmm/model.hpp"

namespace pbi::hmm::testing {

// log of the weighted mixture density, evaluated directly.
inline double direct_log_b(const State& st, const Eigen::VectorXd& x) {
  double p = 0;
  for (int m = 0; m < st.num_mixtures(); ++m) {
    double e = 0, ld = 0;
    for (int d = 0; d < st.dim(); ++d) {
      const double v = st.vars(d, m);
      e += (x(d) - st.means(d, m)) * (x(d) - st.means(d, m)) / v;
      ld += std::log(2 * std::numbers::pi * v);
    }
    p += st.weights(m) * std::exp(-0.5 * (e + ld));
  }
  return std::log(p);
}

struct BruteResult {
  double total = 0;      // sum over all paths (probability, not log)
  double best = -1e300;  // best path log probability
  std::vector<int> best_states;  // global state per frame
  int paths = 0;
};

struct Transition {
  int unit, from, to;
};

// Visits every path through units[0..K) in sequence that consumes exactly the T frames, with
// its log probability, global state per frame and the transitions taken.
inline void enumerate_paths(
    const ModelSet& ms, const std::vector<int>& units, const Eigen::MatrixXd& frames,
    const std::function<void(double, const std::vector<int>&, const std::vector<Transition>&)>& visit) {
  const int t_len = static_cast<int>(frames.cols());
  const int k_len = static_cast<int>(units.size());
  std::vector<int> path;
  std::vector<Transition> tr;
  // node: 0 = entry, 1..N emitting, N+1 exit. lp so far; t frames consumed.
  std::function<void(int, int, int, double)> walk = [&](int k, int node, int t, double lp) {
    const Unit& u = ms.units()[units[k]];
    const int n = u.num_states();
    if (node == n + 1) {
      if (k + 1 == k_len) {
        if (t == t_len) visit(lp, path, tr);
        return;
      }
      walk(k + 1, 0, t, lp);
      return;
    }
    for (int j = 1; j <= n + 1; ++j) {
      const double a = u.trans(node, j);
      if (a <= 0) continue;
      tr.push_back(Transition{units[k], node, j});
      if (j == n + 1) {
        walk(k, j, t, lp + std::log(a));
      } else if (t < t_len) {
        const double b = direct_log_b(u.states[j - 1], frames.col(t));
        path.push_back(ms.state_index(units[k], j - 1));
        walk(k, j, t + 1, lp + std::log(a) + b);
        path.pop_back();
      }
      tr.pop_back();
    }
  };
  walk(0, 0, 0, 0.0);
}

inline BruteResult brute_force(const ModelSet& ms, const std::vector<int>& units,
                               const Eigen::MatrixXd& frames) {
  BruteResult r;
  enumerate_paths(ms, units, frames, [&](double lp, const std::vector<int>& states, const std::vector<Transition>&) {
    r.total += std::exp(lp);
    ++r.paths;
    if (lp > r.best) {
      r.best = lp;
      r.best_states = states;
    }
  });
  return r;
}

// Random parameters for every state of a model set (means N(0, spread), vars in [0.3, 2]).
inline void randomise(ModelSet& ms, std::mt19937_64& rng, double spread = 1.0) {
  std::normal_distribution<double> z(0, spread);
  std::uniform_real_distribution<double> v(0.3, 2.0), w(0.2, 1.0);
  for (Unit& u : ms.mutable_units()) {
    for (State& st : u.states) {
      for (int m = 0; m < st.num_mixtures(); ++m) {
        for (int d = 0; d < st.dim(); ++d) {
          st.means(d, m) = z(rng);
          st.vars(d, m) = v(rng);
        }
        st.weights(m) = w(rng);
      }
      st.weights /= st.weights.sum();
    }
  }
}

inline Eigen::MatrixXd random_frames(int dim, int t_len, std::mt19937_64& rng, double spread = 1.0) {
  std::normal_distribution<double> z(0, spread);
  Eigen::MatrixXd f(dim, t_len);
  for (int t = 0; t < t_len; ++t)
    for (int d = 0; d < dim; ++d) f(d, t) = z(rng);
  return f;
}

}  // namespace pbi::hmm::testing
