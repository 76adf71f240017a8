#include "hmm/model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbi::hmm {

double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (is_log_zero(b)) return a;
  const double d = b - a;
  if (d < -40.0) return a;  // exp(-40) is below double precision relative to 1
  return a + std::log1p(std::exp(d));
}

double safe_log(double p) { return p > 0.0 ? std::log(p) : kLogZero; }

int ModelSet::add_unit(const std::string& name, const Topology& t) {
  if (find_unit(name) >= 0) throw std::invalid_argument("unit '" + name + "' already exists");
  if (t.num_states < 1 || t.num_mixtures < 1 || t.self_loop < 0 || t.skip < 0 || t.tee < 0 ||
      t.tee >= 1 || t.self_loop + t.skip >= 1.0) {
    throw std::invalid_argument("unit '" + name +
                                "': topology needs num_states >= 1, num_mixtures >= 1, "
                                "0 <= self_loop + skip < 1 and 0 <= tee < 1");
  }
  Unit u;
  u.name = name;
  const int n = t.num_states;
  for (int s = 0; s < n; ++s) {
    State st;
    st.weights = Eigen::VectorXd::Constant(t.num_mixtures, 1.0 / t.num_mixtures);
    st.means = Eigen::MatrixXd::Zero(dim_, t.num_mixtures);
    st.vars = Eigen::MatrixXd::Ones(dim_, t.num_mixtures);
    u.states.push_back(std::move(st));
  }
  u.trans = Eigen::MatrixXd::Zero(n + 2, n + 2);
  u.trans(0, 1) = 1.0 - t.tee;
  u.trans(0, n + 1) = t.tee;
  for (int i = 1; i <= n; ++i) {
    // Emitting state i: stay, go to i+1, skip to i+2. Mass aimed beyond the exit goes to it.
    u.trans(i, i) = t.self_loop;
    double next = 1.0 - t.self_loop - t.skip;
    double skip = t.skip;
    if (i + 2 > n + 1) {
      next += skip;
      skip = 0.0;
    }
    u.trans(i, i + 1) += next;
    if (skip > 0.0) u.trans(i, i + 2) += skip;
  }
  return add_unit(std::move(u));
}

int ModelSet::add_unit(Unit unit) {
  if (find_unit(unit.name) >= 0) {
    throw std::invalid_argument("unit '" + unit.name + "' already exists");
  }
  units_.push_back(std::move(unit));
  reindex();
  return static_cast<int>(units_.size()) - 1;
}

Status ModelSet::add_word(const std::string& name, const std::vector<std::string>& unit_names) {
  if (find_word(name) >= 0) return Error("word '" + name + "' is defined twice");
  if (unit_names.empty()) return Error("word '" + name + "' has no units");
  Word w;
  w.name = name;
  for (const auto& un : unit_names) {
    const int u = find_unit(un);
    if (u < 0) return Error("word '" + name + "' uses unknown unit '" + un + "'");
    w.units.push_back(u);
  }
  words_.push_back(std::move(w));
  return Status::Ok();
}

void ModelSet::add_unit_words() {
  for (int u = 0; u < static_cast<int>(units_.size()); ++u) {
    if (find_word(units_[u].name) < 0) words_.push_back(Word{units_[u].name, {u}});
  }
}

int ModelSet::find_unit(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(units_.size()); ++i) {
    if (units_[i].name == name) return i;
  }
  return -1;
}

int ModelSet::find_word(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(words_.size()); ++i) {
    if (words_[i].name == name) return i;
  }
  return -1;
}

const State& ModelSet::state(int g) const {
  const auto [u, s] = state_owner_[g];
  return units_[u].states[s];
}

State& ModelSet::mutable_state(int g) {
  const auto [u, s] = state_owner_[g];
  return units_[u].states[s];
}

void ModelSet::reindex() {
  state_offset_.clear();
  state_owner_.clear();
  gaussian_offset_.clear();
  total_gaussians_ = 0;
  for (int u = 0; u < static_cast<int>(units_.size()); ++u) {
    state_offset_.push_back(static_cast<int>(state_owner_.size()));
    for (int s = 0; s < units_[u].num_states(); ++s) {
      state_owner_.emplace_back(u, s);
      gaussian_offset_.push_back(total_gaussians_);
      total_gaussians_ += units_[u].states[s].num_mixtures();
    }
  }
}

Status ModelSet::validate() const {
  if (dim_ < 1) return Error("model set: dimension " + std::to_string(dim_) + " must be >= 1");
  if (units_.empty()) return Error("model set: no units");
  for (const Unit& u : units_) {
    const int n = u.num_states();
    const std::string where = "unit '" + u.name + "'";
    if (n < 1) return Error(where + ": no emitting states");
    if (u.trans.rows() != n + 2 || u.trans.cols() != n + 2) {
      return Error(where + ": transition matrix is " + std::to_string(u.trans.rows()) + "x" +
                   std::to_string(u.trans.cols()) + ", expected " + std::to_string(n + 2) +
                   "x" + std::to_string(n + 2));
    }
    for (int i = 0; i < n + 2; ++i) {
      double sum = 0;
      for (int j = 0; j < n + 2; ++j) {
        const double a = u.trans(i, j);
        if (!std::isfinite(a) || a < 0 || a > 1 + 1e-9 || (a > 0 && (j == 0 || i == n + 1))) {
          std::ostringstream os;
          os << where << ": transition (" << i << "," << j << ") = " << a
             << " is not a valid probability for this position";
          return Error(os.str());
        }
        sum += a;
      }
      if (i <= n && std::abs(sum - 1.0) > 1e-6) {
        std::ostringstream os;
        os << where << ": transition row " << i << " sums to " << sum << ", expected 1";
        return Error(os.str());
      }
    }
    for (int s = 0; s < n; ++s) {
      const State& st = u.states[s];
      const std::string sw = where + " state " + std::to_string(s + 1);
      const int m = st.num_mixtures();
      if (m < 1) return Error(sw + ": no mixture components");
      if (st.means.rows() != dim_ || st.vars.rows() != dim_ || st.means.cols() != m ||
          st.vars.cols() != m) {
        return Error(sw + ": mean/variance shape does not match dimension " +
                     std::to_string(dim_) + " and " + std::to_string(m) + " components");
      }
      double wsum = 0;
      for (int k = 0; k < m; ++k) {
        const double w = st.weights(k);
        if (!std::isfinite(w) || w <= 0) {
          std::ostringstream os;
          os << sw << " mixture " << k + 1 << ": weight " << w << " must be > 0";
          return Error(os.str());
        }
        wsum += w;
        for (int d = 0; d < dim_; ++d) {
          if (!std::isfinite(st.means(d, k))) {
            std::ostringstream os;
            os << sw << " mixture " << k + 1 << ": mean[" << d << "] = " << st.means(d, k)
               << " is not finite";
            return Error(os.str());
          }
          if (!std::isfinite(st.vars(d, k)) || st.vars(d, k) <= 0) {
            std::ostringstream os;
            os << sw << " mixture " << k + 1 << ": variance[" << d << "] = " << st.vars(d, k)
               << " must be finite and > 0";
            return Error(os.str());
          }
        }
      }
      if (std::abs(wsum - 1.0) > 1e-6) {
        std::ostringstream os;
        os << sw << ": mixture weights sum to " << wsum << ", expected 1";
        return Error(os.str());
      }
    }
  }
  if (var_floor_.size() != 0) {
    if (var_floor_.size() != dim_) {
      return Error("model set: variance floor has " + std::to_string(var_floor_.size()) +
                   " entries, expected " + std::to_string(dim_));
    }
    for (int d = 0; d < dim_; ++d) {
      if (!std::isfinite(var_floor_(d)) || var_floor_(d) <= 0) {
        std::ostringstream os;
        os << "model set: variance floor[" << d << "] = " << var_floor_(d)
           << " must be finite and > 0";
        return Error(os.str());
      }
    }
  }
  for (const Word& w : words_) {
    if (w.units.empty()) return Error("word '" + w.name + "' has no units");
    for (int u : w.units) {
      if (u < 0 || u >= static_cast<int>(units_.size())) {
        return Error("word '" + w.name + "' refers to unit #" + std::to_string(u) +
                     " which does not exist");
      }
    }
  }
  return Status::Ok();
}

}  // namespace pbi::hmm
