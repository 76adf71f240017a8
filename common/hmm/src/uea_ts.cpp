#include "hmm/uea_ts.hpp"

#include "base/file_system.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pbi::hmm {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

// A value shown in a message: at most 40 characters.
std::string shown(const std::string& v) {
  return "'" + (v.size() > 40 ? v.substr(0, 37) + "..." : v) + "'";
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t b = 0;
  while (true) {
    const size_t e = s.find(sep, b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

struct Parser {
  std::string name;
  int line = 0;
  TsDataset d;
  bool dims_given = false, labels_given = false, univariate = false, univariate_given = false;

  std::string where() const { return name + ":" + std::to_string(line) + ": "; }

  Expected<bool> parse_bool(const std::string& tag, const std::vector<std::string>& w) {
    if (w.size() != 2 || (lower(w[1]) != "true" && lower(w[1]) != "false")) {
      return Error(where() + tag + " takes true or false, found " + shown(w.size() > 1 ? w[1] : "") );
    }
    return lower(w[1]) == "true";
  }

  Expected<int> parse_count(const std::string& tag, const std::vector<std::string>& w) {
    int v = 0;
    if (w.size() == 2) {
      const char* b = w[1].data();
      const char* e = b + w[1].size();
      auto [p, ec] = std::from_chars(b, e, v);
      if (ec == std::errc() && p == e && v > 0) return v;
    }
    return Error(where() + tag + " takes one positive whole number, found " + shown(w.size() > 1 ? w[1] : ""));
  }

  // A header line; `data` is set when it is @data.
  Status header(const std::string& text, bool& data) {
    const auto w = words(text);
    const std::string tag = lower(w[0]);
    if (tag == "@data") {
      if (w.size() != 1) return Error(where() + "@data takes nothing after it, found " + shown(w[1]));
      if (!labels_given) return Error(where() + "@data before @classLabel; a classification file declares its labels");
      data = true;
      return Status::Ok();
    }
    if (tag == "@problemname") {
      if (w.size() < 2) return Error(where() + "@problemName has no name");
      d.problem_name = trim(text.substr(w[0].size()));
    } else if (tag == "@timestamps") {
      auto b = parse_bool(w[0], w);
      if (!b) return b.error();
      if (*b) return Error(where() + "time-stamped series (@timeStamps true) are not supported; resample them to a fixed rate");
    } else if (tag == "@missing") {
      auto b = parse_bool(w[0], w);
      if (!b) return b.error();  // missing values themselves are refused where they occur
    } else if (tag == "@univariate") {
      auto b = parse_bool(w[0], w);
      if (!b) return b.error();
      univariate = *b;
      univariate_given = true;
    } else if (tag == "@dimensions" || tag == "@dimension") {
      auto n = parse_count(w[0], w);
      if (!n) return n.error();
      d.dimensions = *n;
      dims_given = true;
    } else if (tag == "@equallength") {
      auto b = parse_bool(w[0], w);
      if (!b) return b.error();
      d.equal_length = *b;
    } else if (tag == "@serieslength") {
      auto n = parse_count(w[0], w);
      if (!n) return n.error();
      d.series_length = *n;
    } else if (tag == "@classlabel") {
      if (w.size() < 2 || (lower(w[1]) != "true" && lower(w[1]) != "false")) {
        return Error(where() + "@classLabel takes true and the labels, found " + shown(w.size() > 1 ? w[1] : ""));
      }
      if (lower(w[1]) == "false") {
        return Error(where() + "@classLabel false: regression files are not supported; only classification");
      }
      if (w.size() < 3) return Error(where() + "@classLabel true declares no labels");
      d.class_labels.assign(w.begin() + 2, w.end());
      for (size_t i = 0; i < d.class_labels.size(); ++i) {
        for (size_t j = 0; j < i; ++j) {
          if (d.class_labels[i] == d.class_labels[j]) return Error(where() + "@classLabel declares " + shown(d.class_labels[i]) + " twice");
        }
      }
      labels_given = true;
    } else if (tag == "@targetlabel") {
      return Error(where() + "@targetLabel: regression files are not supported; only classification");
    } else {
      return Error(where() + "unknown header " + shown(w[0]) + "; expected @problemName, @timeStamps, @missing, "
                   "@univariate, @dimensions, @equalLength, @seriesLength, @classLabel or @data");
    }
    return Status::Ok();
  }

  Status sample(const std::string& text) {
    const auto fields = split(text, ':');
    if (fields.size() < 2) return Error(where() + "a sample needs its series and a class label separated by ':', found no ':'");
    if (d.dimensions == 0) {
      if (univariate_given && univariate) d.dimensions = 1;
      else d.dimensions = static_cast<int>(fields.size()) - 1;
    }
    if (static_cast<int>(fields.size()) - 1 != d.dimensions) {
      return Error(where() + "sample has " + std::to_string(fields.size() - 1) + " dimensions, expected " +
                   std::to_string(d.dimensions) + (dims_given ? " (@dimensions)" : " (as the first sample)"));
    }
    const std::string label = trim(fields.back());
    if (std::find(d.class_labels.begin(), d.class_labels.end(), label) == d.class_labels.end()) {
      std::string decl;
      for (const auto& l : d.class_labels) decl += (decl.empty() ? "" : " ") + l;
      return Error(where() + "class label " + shown(label) + " is not declared in @classLabel (" + decl + ")");
    }
    std::vector<std::vector<double>> cols(static_cast<size_t>(d.dimensions));
    for (int k = 0; k < d.dimensions; ++k) {
      const std::string& f = fields[static_cast<size_t>(k)];
      if (f.find('(') != std::string::npos) {
        return Error(where() + "dimension " + std::to_string(k + 1) + " has time stamps ('(t,v)' pairs); not supported");
      }
      const auto vals = split(f, ',');
      for (size_t i = 0; i < vals.size(); ++i) {
        const std::string v = trim(vals[i]);
        const std::string at = "dimension " + std::to_string(k + 1) + " value " + std::to_string(i + 1) + " ";
        if (v == "?" || lower(v) == "nan") {
          return Error(where() + at + shown(v) + " is missing; missing values are not supported, interpolate them first");
        }
        double x = 0;
        const char* b = v.data();
        const char* e = b + v.size();
        auto [p, ec] = std::from_chars(b, e, x);
        if (ec == std::errc::result_out_of_range) return Error(where() + at + shown(v) + " is out of range for a double");
        if (v.empty() || ec != std::errc() || p != e) return Error(where() + at + shown(v) + " is not a number");
        if (!std::isfinite(x)) return Error(where() + at + shown(v) + " is not finite");
        cols[static_cast<size_t>(k)].push_back(x);
      }
    }
    const size_t len = cols[0].size();
    for (int k = 1; k < d.dimensions; ++k) {
      if (cols[static_cast<size_t>(k)].size() != len) {
        return Error(where() + "dimension " + std::to_string(k + 1) + " has " + std::to_string(cols[static_cast<size_t>(k)].size()) +
                     " values, dimension 1 has " + std::to_string(len) + "; a sample's dimensions must have one length");
      }
    }
    if (d.equal_length && d.series_length > 0 && static_cast<int>(len) != d.series_length) {
      return Error(where() + "sample has " + std::to_string(len) + " values per dimension, @seriesLength is " +
                   std::to_string(d.series_length));
    }
    Eigen::MatrixXd m(d.dimensions, static_cast<Eigen::Index>(len));
    for (int k = 0; k < d.dimensions; ++k) {
      for (size_t t = 0; t < len; ++t) m(k, static_cast<Eigen::Index>(t)) = cols[static_cast<size_t>(k)][t];
    }
    d.series.push_back(std::move(m));
    d.labels.push_back(label);
    d.lines.push_back(line);
    return Status::Ok();
  }
};

}  // namespace

Expected<TsDataset> parse_ts(std::istream& in, const std::string& name) {
  Parser p;
  p.name = name;
  bool data = false;
  std::string raw;
  while (std::getline(in, raw)) {
    ++p.line;
    const std::string text = trim(raw);
    if (text.empty() || text[0] == '#') continue;
    if (!data) {
      if (text[0] != '@') {
        return Error(p.where() + "data before @data: " + shown(text) + "; headers start with '@', comments with '#'");
      }
      bool is_data = false;
      if (Status s = p.header(text, is_data); !s) return s.error();
      data = is_data;
    } else {
      if (text[0] == '@') return Error(p.where() + "header " + shown(words(text)[0]) + " after @data");
      if (Status s = p.sample(text); !s) return s.error();
    }
  }
  if (in.bad()) return Error(name + ": read error");
  if (!data) return Error(name + ": no @data line; not a .ts file");
  if (p.d.series.empty()) return Error(name + ": no samples after @data");
  if (p.d.equal_length && p.d.series_length == 0) p.d.series_length = static_cast<int>(p.d.series[0].cols());
  if (p.d.equal_length) {
    for (size_t i = 0; i < p.d.size(); ++i) {
      if (p.d.series[i].cols() != p.d.series_length) {
        return Error(name + ":" + std::to_string(p.d.lines[i]) + ": sample has " + std::to_string(p.d.series[i].cols()) +
                     " values per dimension, the first " + std::to_string(p.d.series_length) + " (@equalLength true)");
      }
    }
  }
  return std::move(p.d);
}

Expected<TsDataset> read_ts(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error(path + ": cannot open: " + std::strerror(errno));
  return parse_ts(in, path);
}

std::string serialize_ts(const TsDataset& data) {
  std::ostringstream os;
  os << "# written by PBI (common/hmm/uea_ts)\n";
  if (!data.problem_name.empty()) os << "@problemName " << data.problem_name << "\n";
  os << "@timeStamps false\n@missing false\n@univariate " << (data.dimensions == 1 ? "true" : "false") << "\n";
  os << "@dimensions " << data.dimensions << "\n";
  os << "@equalLength " << (data.equal_length ? "true" : "false") << "\n";
  if (data.series_length > 0) os << "@seriesLength " << data.series_length << "\n";
  os << "@classLabel true";
  for (const auto& l : data.class_labels) os << ' ' << l;
  os << "\n@data\n";
  char buf[64];
  for (size_t i = 0; i < data.size(); ++i) {
    const Eigen::MatrixXd& m = data.series[i];
    for (Eigen::Index k = 0; k < m.rows(); ++k) {
      for (Eigen::Index t = 0; t < m.cols(); ++t) {
        std::snprintf(buf, sizeof buf, "%.17g", m(k, t));
        if (t > 0) os << ',';
        os << buf;
      }
      os << ':';
    }
    os << data.labels[i] << "\n";
  }
  return os.str();
}

Status write_ts(const TsDataset& data, const std::string& path) {
  return base::replace_file(base::posix_file_system(), path, serialize_ts(data));
}

std::vector<Sentence> to_sentences(const TsDataset& data, const std::string& name) {
  std::vector<Sentence> out;
  out.reserve(data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    out.push_back(Sentence{name + ":" + std::to_string(data.lines[i]), data.series[i], {data.labels[i]}});
  }
  return out;
}

}  // namespace pbi::hmm
