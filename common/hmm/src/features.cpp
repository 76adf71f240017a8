#include "hmm/features.hpp"

#include <cmath>
#include <sstream>

namespace pbi::hmm {

Expected<FeatureOptions> parse_features(const std::string& spec) {
  FeatureOptions o;
  o.positions = false;
  std::istringstream is(spec);
  std::string part;
  bool streams = false;
  while (std::getline(is, part, ',')) {
    if (part.empty()) continue;
    const auto eq = part.find('=');
    if (eq == std::string::npos) {
      std::istringstream ps(part);
      std::string s;
      while (std::getline(ps, s, '+')) {
        if (s == "pos") o.positions = true;
        else if (s == "rel") o.relative = true;
        else if (s == "d1") o.deltas = std::max(o.deltas, 1);
        else if (s == "d2") o.deltas = 2;
        else return Error("features '" + spec + "': unknown stream '" + s + "'; expected pos, rel, d1 or d2");
      }
      streams = true;
      continue;
    }
    const std::string key = part.substr(0, eq), val = part.substr(eq + 1);
    if (key == "norm") {
      if (val == "none") o.norm = SampleNorm::none;
      else if (val == "centre" || val == "center") o.norm = SampleNorm::centre;
      else if (val == "z") o.norm = SampleNorm::z;
      else return Error("features '" + spec + "': norm='" + val + "'; expected none, centre or z");
    } else if (key == "w") {
      try {
        size_t used = 0;
        o.delta_window = std::stoi(val, &used);
        if (used != val.size() || o.delta_window < 1 || o.delta_window > 20) throw std::invalid_argument(val);
      } catch (const std::exception&) {
        return Error("features '" + spec + "': w='" + val + "'; expected a window of 1 to 20 frames");
      }
    } else if (key == "ds") {
      try {
        size_t used = 0;
        o.delta_scale = std::stod(val, &used);
        if (used != val.size() || !(o.delta_scale > 0) || !std::isfinite(o.delta_scale)) throw std::invalid_argument(val);
      } catch (const std::exception&) {
        return Error("features '" + spec + "': ds='" + val + "'; expected a positive number");
      }
    } else {
      return Error("features '" + spec + "': unknown key '" + key + "'; expected norm, w or ds");
    }
  }
  if (!streams) o.positions = true;
  if (!o.positions && !o.relative && o.deltas == 0) return Error("features '" + spec + "': no stream; use pos, rel, d1 or d2");
  return o;
}

std::string to_string(const FeatureOptions& o) {
  std::string s;
  if (o.positions) s = "pos";
  if (o.relative) s += s.empty() ? "rel" : "+rel";
  if (o.deltas >= 1) s += s.empty() ? "d1" : "+d1";
  if (o.deltas >= 2) s += "+d2";
  s += std::string(",norm=") + (o.norm == SampleNorm::none ? "none" : o.norm == SampleNorm::centre ? "centre" : "z");
  if (o.deltas > 0) {
    s += ",w=" + std::to_string(o.delta_window);
    if (o.delta_scale != 1.0) {
      std::ostringstream os;
      os << o.delta_scale;
      s += ",ds=" + os.str();
    }
  }
  return s;
}

Eigen::MatrixXd deltas(const Eigen::MatrixXd& x, int window) {
  const Eigen::Index t_len = x.cols();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(x.rows(), t_len);
  if (t_len == 0) return d;
  double denom = 0;
  for (int k = 1; k <= window; ++k) denom += 2.0 * k * k;
  for (Eigen::Index t = 0; t < t_len; ++t) {
    for (int k = 1; k <= window; ++k) {
      const Eigen::Index a = std::min<Eigen::Index>(t + k, t_len - 1), b = std::max<Eigen::Index>(t - k, 0);
      d.col(t) += k * (x.col(a) - x.col(b));
    }
  }
  return d / denom;
}

Eigen::MatrixXd make_features(const Eigen::MatrixXd& frames, const FeatureOptions& o) {
  Eigen::MatrixXd x = frames;
  if (o.norm != SampleNorm::none && x.cols() > 0) {
    const Eigen::VectorXd mean = x.rowwise().mean();
    x.colwise() -= mean;
    if (o.norm == SampleNorm::z) {
      for (Eigen::Index d = 0; d < x.rows(); ++d) {
        const double sd = std::sqrt(x.row(d).squaredNorm() / static_cast<double>(x.cols()));
        if (sd > 1e-8) x.row(d) /= sd;
      }
    }
  }
  const Eigen::Index dim = x.rows();
  Eigen::MatrixXd base = x;
  if (o.relative) {
    const Eigen::Index p = dim / 3;
    base.resize(dim + 3 * p * (p - 1) / 2, x.cols());
    base.topRows(dim) = x;
    Eigen::Index r = dim;
    for (Eigen::Index a = 0; a < p; ++a) {
      for (Eigen::Index b = a + 1; b < p; ++b, r += 3) base.middleRows(r, 3) = x.middleRows(3 * b, 3) - x.middleRows(3 * a, 3);
    }
  }
  const Eigen::Index nb = base.rows();
  Eigen::MatrixXd out(o.output_dim(static_cast<int>(dim)), x.cols());
  Eigen::Index row = 0;
  if (o.positions) {
    out.middleRows(row, dim) = x;
    row += dim;
  }
  if (o.relative) {
    out.middleRows(row, nb - dim) = base.bottomRows(nb - dim);
    row += nb - dim;
  }
  if (o.deltas >= 1) {
    const Eigen::MatrixXd d1 = deltas(base, o.delta_window);
    out.middleRows(row, nb) = o.delta_scale * d1;
    row += nb;
    if (o.deltas >= 2) out.middleRows(row, nb) = o.delta_scale * deltas(d1, o.delta_window);
  }
  return out;
}

std::vector<Sentence> make_features(const std::vector<Sentence>& data, const FeatureOptions& o) {
  std::vector<Sentence> out;
  out.reserve(data.size());
  for (const Sentence& s : data) out.push_back(Sentence{s.name, make_features(s.frames, o), s.labels});
  return out;
}

}  // namespace pbi::hmm
