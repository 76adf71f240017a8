#include "hmm/io.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hmm.pb.h"

namespace pbi::hmm {

namespace {

constexpr char kModelMagic[8] = {'P', 'B', 'I', 'H', 'M', 'M', 'S', '\n'};
constexpr char kTransformMagic[8] = {'P', 'B', 'I', 'H', 'M', 'M', 'X', '\n'};
constexpr size_t kHeader = 8 + 4 + 8 + 4;

uint32_t crc32(const std::string& data) {
  static const std::array<uint32_t, 256> table = [] {  // thread-safe initialisation
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char ch : data) c = table[(c ^ ch) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put(std::string& s, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
uint64_t get(const std::string& s, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

std::string wrap(const char (&magic)[8], const std::string& payload) {
  std::string out(magic, 8);
  put(out, kModelFormatVersion, 4);
  put(out, payload.size(), 8);
  put(out, crc32(payload), 4);
  out += payload;
  return out;
}

Expected<std::string> unwrap(const char (&magic)[8], const std::string& bytes, const std::string& name,
                             const char* what) {
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), magic, 8) != 0) {
    return Error(name + ": not a PBI " + what + " file (bad or missing header); expected one written by 'pbi model'");
  }
  const uint64_t version = get(bytes, 8, 4), len = get(bytes, 12, 8), crc = get(bytes, 20, 4);
  if (version > kModelFormatVersion) {
    return Error(name + ": format version " + std::to_string(version) + " is newer than this build reads (" +
                 std::to_string(kModelFormatVersion) + "); update PBI");
  }
  if (bytes.size() - kHeader != len) {
    return Error(name + ": truncated or padded: header promises " + std::to_string(len) + " bytes of data, file has " +
                 std::to_string(bytes.size() - kHeader));
  }
  std::string payload = bytes.substr(kHeader);
  if (crc32(payload) != crc) return Error(name + ": checksum mismatch; the file is corrupt");
  return payload;
}

Expected<std::string> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}


template <class Rep>
Eigen::VectorXd vec(const Rep& r) {
  Eigen::VectorXd v(r.size());
  for (int i = 0; i < r.size(); ++i) v(i) = r.Get(i);
  return v;
}

}  // namespace

std::string serialize_models(const ModelSet& ms) {
  proto::ModelSet p;
  p.set_dim(static_cast<uint32_t>(ms.dim()));
  for (const Unit& u : ms.units()) {
    proto::Unit* pu = p.add_units();
    pu->set_name(u.name);
    for (const State& s : u.states) {
      proto::State* ps = pu->add_states();
      for (int m = 0; m < s.num_mixtures(); ++m) {
        proto::Mixture* pm = ps->add_mixtures();
        pm->set_weight(s.weights(m));
        for (int d = 0; d < s.dim(); ++d) {
          pm->add_mean(s.means(d, m));
          pm->add_var(s.vars(d, m));
        }
      }
    }
    for (int i = 0; i < u.trans.rows(); ++i)
      for (int j = 0; j < u.trans.cols(); ++j) pu->add_trans(u.trans(i, j));
  }
  for (const Word& w : ms.words()) {
    proto::Word* pw = p.add_words();
    pw->set_name(w.name);
    for (int u : w.units) pw->add_units(ms.units()[u].name);
  }
  for (int d = 0; d < ms.var_floor().size(); ++d) p.add_var_floor(ms.var_floor()(d));
  p.set_front_end(ms.front_end());
  return wrap(kModelMagic, p.SerializeAsString());
}

Expected<ModelSet> parse_models(const std::string& bytes, const std::string& name) {
  auto payload = unwrap(kModelMagic, bytes, name, "model");
  if (!payload) return payload.error();
  proto::ModelSet p;
  if (!p.ParseFromString(*payload)) return Error(name + ": model data does not parse; the file is corrupt");
  const int dim = static_cast<int>(p.dim());
  ModelSet ms(dim);
  try {
    for (const proto::Unit& pu : p.units()) {
      Unit u;
      u.name = pu.name();
      const int n = pu.states_size();
      for (int s = 0; s < n; ++s) {
        const proto::State& ps = pu.states(s);
        const int mix = ps.mixtures_size();
        State st;
        st.weights.resize(mix);
        st.means.resize(dim, mix);
        st.vars.resize(dim, mix);
        for (int m = 0; m < mix; ++m) {
          const proto::Mixture& pm = ps.mixtures(m);
          if (pm.mean_size() != dim || pm.var_size() != dim) {
            return Error(name + ": unit '" + u.name + "' state " + std::to_string(s + 1) + " mixture " +
                         std::to_string(m + 1) + ": " + std::to_string(pm.mean_size()) + " means and " +
                         std::to_string(pm.var_size()) + " variances, expected " + std::to_string(dim));
          }
          st.weights(m) = pm.weight();
          st.means.col(m) = vec(pm.mean());
          st.vars.col(m) = vec(pm.var());
        }
        u.states.push_back(std::move(st));
      }
      if (pu.trans_size() != (n + 2) * (n + 2)) {
        return Error(name + ": unit '" + u.name + "': " + std::to_string(pu.trans_size()) +
                     " transition values, expected " + std::to_string((n + 2) * (n + 2)));
      }
      u.trans.resize(n + 2, n + 2);
      for (int i = 0; i < n + 2; ++i)
        for (int j = 0; j < n + 2; ++j) u.trans(i, j) = pu.trans(i * (n + 2) + j);
      ms.add_unit(std::move(u));
    }
  } catch (const std::invalid_argument& e) {
    return Error(name + ": " + e.what());
  }
  for (const proto::Word& pw : p.words()) {
    std::vector<std::string> units(pw.units().begin(), pw.units().end());
    if (Status st = ms.add_word(pw.name(), units); !st) return Error(name + ": " + st.error().message());
  }
  if (p.var_floor_size() > 0) ms.set_var_floor(vec(p.var_floor()));
  ms.set_front_end(p.front_end());
  if (Status st = ms.validate(); !st) return Error(name + ": " + st.error().message());
  return ms;
}

Status save_models(const ModelSet& models, const std::string& path, base::FileSystem& fs) {
  return base::replace_file(fs, path, serialize_models(models));
}

Expected<ModelSet> load_models(const std::string& path) {
  auto bytes = read_all(path);
  if (!bytes) return bytes.error();
  return parse_models(*bytes, path);
}

std::string serialize_transform(const MllrTransform& t) {
  proto::MllrTransform p;
  p.set_dim(static_cast<uint32_t>(t.dim));
  p.set_base_signature(t.base_signature);
  for (int c : t.gaussian_class) p.add_gaussian_class(static_cast<uint32_t>(c));
  for (const auto& k : t.classes) {
    proto::MllrClass* pc = p.add_classes();
    for (int i = 0; i < k.w.rows(); ++i)
      for (int j = 0; j < k.w.cols(); ++j) pc->add_w(k.w(i, j));
    for (int d = 0; d < k.h.size(); ++d) pc->add_h(k.h(d));
    pc->set_occupancy(k.occupancy);
  }
  return wrap(kTransformMagic, p.SerializeAsString());
}

Expected<MllrTransform> parse_transform(const std::string& bytes, const std::string& name) {
  auto payload = unwrap(kTransformMagic, bytes, name, "MLLR transform");
  if (!payload) return payload.error();
  proto::MllrTransform p;
  if (!p.ParseFromString(*payload)) return Error(name + ": transform data does not parse; the file is corrupt");
  MllrTransform t;
  t.dim = static_cast<int>(p.dim());
  t.base_signature = p.base_signature();
  for (uint32_t c : p.gaussian_class()) {
    if (static_cast<int>(c) >= p.classes_size()) {
      return Error(name + ": Gaussian class " + std::to_string(c) + " of " + std::to_string(p.classes_size()));
    }
    t.gaussian_class.push_back(static_cast<int>(c));
  }
  for (int c = 0; c < p.classes_size(); ++c) {
    const proto::MllrClass& pc = p.classes(c);
    if (pc.w_size() != t.dim * (t.dim + 1) || (pc.h_size() != 0 && pc.h_size() != t.dim)) {
      return Error(name + ": class " + std::to_string(c) + " has " + std::to_string(pc.w_size()) +
                   " W values and " + std::to_string(pc.h_size()) + " h values for dimension " + std::to_string(t.dim));
    }
    MllrTransform::Class k;
    k.w.resize(t.dim, t.dim + 1);
    for (int i = 0; i < t.dim; ++i)
      for (int j = 0; j <= t.dim; ++j) k.w(i, j) = pc.w(i * (t.dim + 1) + j);
    k.h = vec(pc.h());
    k.occupancy = pc.occupancy();
    if (!k.w.allFinite() || !k.h.allFinite()) return Error(name + ": class " + std::to_string(c) + " has non-finite values");
    t.classes.push_back(std::move(k));
  }
  return t;
}

Status save_transform(const MllrTransform& t, const std::string& path) {
  return base::replace_file(base::posix_file_system(), path, serialize_transform(t));
}

Expected<MllrTransform> load_transform(const std::string& path) {
  auto bytes = read_all(path);
  if (!bytes) return bytes.error();
  return parse_transform(*bytes, path);
}

Expected<Eigen::MatrixXd> read_frames(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error(path + ": cannot open: " + std::strerror(errno));
  std::vector<double> values;
  long width = -1;
  int first_line = 0;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    size_t p = line.find_first_not_of(" \t\r");
    if (p == std::string::npos || line[p] == '#') continue;
    long count = 0;
    while (p != std::string::npos && p < line.size()) {
      const size_t e = line.find_first_of(" \t\r", p);
      const std::string tok = line.substr(p, e == std::string::npos ? std::string::npos : e - p);
      ++count;
      double v = 0;
      const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
      if (r.ec != std::errc() || r.ptr != tok.data() + tok.size()) {
        return Error(path + ":" + std::to_string(lineno) + ": field " + std::to_string(count) + " '" + tok +
                     "' is not a number");
      }
      if (!std::isfinite(v)) {
        return Error(path + ":" + std::to_string(lineno) + ": field " + std::to_string(count) + " is " + tok +
                     "; frames must be finite numbers");
      }
      values.push_back(v);
      p = e == std::string::npos ? e : line.find_first_not_of(" \t\r", e);
    }
    if (width < 0) {
      width = count;
      first_line = lineno;
    } else if (count != width) {
      return Error(path + ":" + std::to_string(lineno) + ": " + std::to_string(count) + " values, line " +
                   std::to_string(first_line) + " has " + std::to_string(width));
    }
  }
  if (width <= 0) return Eigen::MatrixXd(0, 0);
  const Eigen::Index t_len = static_cast<Eigen::Index>(values.size()) / width;
  return Eigen::MatrixXd(Eigen::Map<Eigen::MatrixXd>(values.data(), width, t_len));
}

Status write_frames(const Eigen::MatrixXd& frames, const std::string& path) {
  std::ostringstream os;
  os.precision(17);
  for (Eigen::Index t = 0; t < frames.cols(); ++t) {
    for (Eigen::Index d = 0; d < frames.rows(); ++d) os << (d ? " " : "") << frames(d, t);
    os << '\n';
  }
  return base::replace_file(base::posix_file_system(), path, os.str());
}

Expected<std::vector<ManifestEntry>> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error(path + ": cannot open: " + std::strerror(errno));
  std::vector<ManifestEntry> out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream is(line);
    ManifestEntry e;
    e.line = lineno;
    if (!(is >> e.file) || e.file[0] == '#') continue;
    std::string l;
    while (is >> l) e.labels.push_back(l);
    if (e.labels.empty()) {
      return Error(path + ":" + std::to_string(lineno) + ": '" + e.file +
                   "' has no labels; expected: <frame file> <label> [<label> ...]");
    }
    out.push_back(std::move(e));
  }
  if (out.empty()) return Error(path + ": no sentences");
  return out;
}

Expected<std::vector<Sentence>> load_corpus(const std::string& data_dir, const std::string& manifest) {
  auto entries = read_manifest(manifest);
  if (!entries) return entries.error();
  std::vector<Sentence> out;
  for (const auto& e : *entries) {
    const std::string path = (std::filesystem::path(data_dir) / e.file).string();
    auto f = read_frames(path);
    if (!f) return f.error();
    if (!out.empty() && f->cols() > 0 && out.front().frames.cols() > 0 && f->rows() != out.front().frames.rows()) {
      return Error(path + ": frames have " + std::to_string(f->rows()) + " values, " + out.front().name + " has " +
                   std::to_string(out.front().frames.rows()));
    }
    out.push_back(Sentence{path, std::move(f.value()), e.labels});
  }
  return out;
}

}  // namespace pbi::hmm
