// pbi-bench-natops [--quick] [--data DIR] [--folds K] [--config SPEC [--cv-only]] [--threads N]
//
// The gesture HMMs on real hand-motion data nobody here recorded: NATOPS (Song, Demirdjian
// and Davis 2011) as distributed in the UEA multivariate archive (Bagnall et al. 2018):
// six aircraft-handling gestures, 24 channels (x, y, z of both hand tips, elbows, wrists,
// thumbs), 51 frames, 180 training and 180 test samples.
//
//  1. Independent check of the reader and the split: 1-NN DTW (dependent, full window,
//     squared Euclidean frame distance, raw values) on test against train, which the
//     archive bake-off reports as 0.883.
//  2. Model selection by stratified K-fold cross-validation inside the training split only
//     (features, states, skips, mixtures, variance floor); --quick uses one fixed
//     configuration and no search.
//  3. The chosen configuration trained on the whole training split; the test split scored
//     once: accuracy and the 6x6 confusion matrix, beside the published table.
// Ends with
//   BENCH natops_accuracy <ratio>        isolated-gesture HMMs on the test split
//   BENCH natops_train_time <s>          training the chosen configuration on 180 samples
//   BENCH natops_search_time <s>         the cross-validation search (0 with --quick)
//   BENCH natops_dtw_accuracy <ratio>    the 1-NN DTW check
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hmm/features.hpp"
#include "hmm/isolated.hpp"
#include "hmm/uea_ts.hpp"

using namespace pbi::hmm;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Published accuracies on this train/test split. Source: the UEA multivariate archive
// bake-off (Ruiz, Flynn, Large, Middlehurst and Bagnall, "The great multivariate time series
// classification bake off", Data Mining and Knowledge Discovery 35, 2021), as copied into
// ../shared/data/natops/README.md.
struct Published {
  const char* method;
  double accuracy;
};
constexpr Published kPublished[] = {
    {"1-NN DTW, dependent (DTW_D)", 0.883},
    {"ROCKET", 0.885},
    {"TapNet", 0.903},
    {"InceptionTime", 0.966},
};

// Dependent DTW, full window, squared Euclidean distance between frames.
double dtw(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, std::vector<double>& row, std::vector<double>& prev) {
  const Eigen::Index n = a.cols(), m = b.cols();
  const double inf = std::numeric_limits<double>::infinity();
  prev.assign(static_cast<size_t>(m + 1), inf);
  row.assign(static_cast<size_t>(m + 1), inf);
  prev[0] = 0;
  for (Eigen::Index i = 1; i <= n; ++i) {
    row[0] = inf;
    for (Eigen::Index j = 1; j <= m; ++j) {
      const double c = (a.col(i - 1) - b.col(j - 1)).squaredNorm();
      row[static_cast<size_t>(j)] = c + std::min({prev[static_cast<size_t>(j)], prev[static_cast<size_t>(j - 1)], row[static_cast<size_t>(j - 1)]});
    }
    std::swap(row, prev);
  }
  return prev[static_cast<size_t>(m)];
}

double dtw_1nn(const TsDataset& train, const TsDataset& test) {
  std::vector<double> r, p;
  int hits = 0;
  for (size_t i = 0; i < test.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::string label;
    for (size_t j = 0; j < train.size(); ++j) {
      const double d = dtw(test.series[i], train.series[j], r, p);
      if (d < best) {
        best = d;
        label = train.labels[j];
      }
    }
    hits += label == test.labels[i];
  }
  return static_cast<double>(hits) / static_cast<double>(test.size());
}

struct Config {
  FeatureOptions features;
  IsolatedConfig hmm;

  std::string str() const {
    std::ostringstream os;
    os << "features=" << to_string(features) << " states=" << hmm.topology.num_states
       << " skip=" << hmm.topology.skip << " mixtures=" << hmm.mixtures << " iterations=" << hmm.iterations
       << " varfloor=" << hmm.train.var_floor_fraction;
    return os.str();
  }
};

// "features=pos+d1,norm=centre states=10 skip=0.1 mixtures=2 iterations=8 varfloor=0.01"
Expected<Config> parse_config(const std::string& spec) {
  Config c;
  std::istringstream is(spec);
  std::string kv;
  while (is >> kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) return Error("--config: '" + kv + "' is not key=value");
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    try {
      if (k == "features") {
        auto f = parse_features(v);
        if (!f) return f.error();
        c.features = *f;
      } else if (k == "states") {
        c.hmm.topology.num_states = std::stoi(v);
      } else if (k == "skip") {
        c.hmm.topology.skip = std::stod(v);
      } else if (k == "selfloop") {
        c.hmm.topology.self_loop = std::stod(v);
      } else if (k == "mixtures") {
        c.hmm.mixtures = std::stoi(v);
      } else if (k == "iterations") {
        c.hmm.iterations = std::stoi(v);
      } else if (k == "varfloor") {
        c.hmm.train.var_floor_fraction = std::stod(v);
      } else {
        return Error("--config: unknown key '" + k + "'");
      }
    } catch (const std::exception&) {
      return Error("--config: '" + kv + "' has a bad value");
    }
  }
  return c;
}

struct Eval {
  double accuracy = 0;
  Eigen::MatrixXi confusion;  // [true][predicted], in class_labels order
};

Expected<Eval> train_and_score(const Config& c, const std::vector<Sentence>& train, const std::vector<Sentence>& test,
                               const std::vector<std::string>& classes) {
  const auto tr = make_features(train, c.features);
  auto ms = train_classes(tr, c.hmm);
  if (!ms) return ms.error();
  const IsolatedClassifier clf(ms.value());
  Eval e;
  const int k = static_cast<int>(classes.size());
  e.confusion = Eigen::MatrixXi::Zero(k, k);
  int hits = 0;
  for (const Sentence& s : test) {
    auto r = clf.classify(make_features(s.frames, c.features), s.name);
    if (!r) return r.error();
    const auto ti = std::find(classes.begin(), classes.end(), s.labels[0]) - classes.begin();
    const auto pi = std::find(classes.begin(), classes.end(), r->name) - classes.begin();
    if (pi < k) ++e.confusion(ti, pi);
    hits += r->name == s.labels[0];
  }
  e.accuracy = static_cast<double>(hits) / static_cast<double>(test.size());
  return e;
}

// Stratified folds: within each class, samples in a fixed shuffled order dealt round-robin.
std::vector<int> folds_of(const std::vector<Sentence>& data, int k) {
  std::map<std::string, std::vector<int>> by_class;
  for (size_t i = 0; i < data.size(); ++i) by_class[data[i].labels[0]].push_back(static_cast<int>(i));
  std::vector<int> fold(data.size(), 0);
  std::mt19937_64 rng(16);
  for (auto& [label, idx] : by_class) {
    std::shuffle(idx.begin(), idx.end(), rng);
    for (size_t j = 0; j < idx.size(); ++j) fold[static_cast<size_t>(idx[j])] = static_cast<int>(j % static_cast<size_t>(k));
  }
  return fold;
}

Expected<double> cross_validate(const Config& c, const std::vector<Sentence>& data, const std::vector<int>& fold, int k,
                                const std::vector<std::string>& classes) {
  int hits = 0;
  for (int f = 0; f < k; ++f) {
    std::vector<Sentence> tr, te;
    for (size_t i = 0; i < data.size(); ++i) (fold[i] == f ? te : tr).push_back(data[i]);
    auto e = train_and_score(c, tr, te, classes);
    if (!e) return e.error();
    hits += static_cast<int>(std::lround(e->accuracy * static_cast<double>(te.size())));
  }
  return static_cast<double>(hits) / static_cast<double>(data.size());
}

void print_confusion(const Eigen::MatrixXi& m, const std::vector<std::string>& classes) {
  std::printf("confusion (rows: true class, columns: recognised)\n%8s", "");
  for (const auto& c : classes) std::printf(" %6s", c.c_str());
  std::printf("\n");
  for (int i = 0; i < m.rows(); ++i) {
    std::printf("%8s", classes[static_cast<size_t>(i)].c_str());
    for (int j = 0; j < m.cols(); ++j) std::printf(" %6d", m(i, j));
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("NATOPS: isolated-gesture HMMs against the published UEA table");
  bool quick = false, no_dtw = false, cv_only = false;
  std::string data_dir = PBI_NATOPS_DEFAULT_DIR, fixed;
  int folds = 5, threads = 1;
  app.add_flag("--quick", quick, "One fixed configuration, no search");
  app.add_option("--data", data_dir, "Folder with NATOPS_TRAIN.ts and NATOPS_TEST.ts");
  app.add_option("--folds", folds, "Cross-validation folds inside the training split")->check(CLI::Range(2, 30));
  app.add_option("--config", fixed, "Skip the search: e.g. \"features=pos+d1,norm=centre states=10 mixtures=2\"");
  app.add_option("--threads", threads, "Baum-Welch accumulation threads")->check(CLI::Range(1, 64));
  app.add_flag("--no-dtw", no_dtw, "Leave out the 1-NN DTW check");
  app.add_flag("--cv-only", cv_only, "With --config: print its cross-validation accuracy on the training split and stop");
  CLI11_PARSE(app, argc, argv);

  auto train = read_ts(data_dir + "/NATOPS_TRAIN.ts");
  auto test = read_ts(data_dir + "/NATOPS_TEST.ts");
  if (!train || !test) {
    std::fprintf(stderr, "pbi-bench-natops: %s\n", (!train ? train.error() : test.error()).message().c_str());
    return 2;
  }
  std::printf("NATOPS: %zu training and %zu test samples, %d channels, %d frames, classes", train->size(), test->size(),
              train->dimensions, train->series_length);
  for (const auto& c : train->class_labels) std::printf(" %s", c.c_str());
  std::printf("\n");
  const std::vector<std::string>& classes = train->class_labels;
  const auto tr = to_sentences(*train, data_dir + "/NATOPS_TRAIN.ts");
  const auto te = to_sentences(*test, data_dir + "/NATOPS_TEST.ts");

  double dtw_acc = NAN;
  if (!no_dtw) {
    const double t0 = now();
    dtw_acc = dtw_1nn(*train, *test);
    std::printf("check: 1-NN DTW_D (full window, raw values) here %.3f, published 0.883 (%.1f s)\n", dtw_acc, now() - t0);
  }

  Config best;
  best.hmm.train.threads = threads;
  double search_time = 0;
  if (!fixed.empty() || quick) {
    auto c = parse_config(fixed.empty() ? "features=pos+rel+d1,norm=centre states=6 mixtures=1 iterations=4 varfloor=0.1" : fixed);
    if (!c) {
      std::fprintf(stderr, "pbi-bench-natops: %s\n", c.error().message().c_str());
      return 2;
    }
    best = *c;
    best.hmm.train.threads = threads;
    std::printf("fixed configuration: %s\n", best.str().c_str());
    if (cv_only) {
      auto a = cross_validate(best, tr, folds_of(tr, folds), folds, classes);
      if (!a) {
        std::fprintf(stderr, "pbi-bench-natops: %s\n", a.error().message().c_str());
        return 1;
      }
      std::printf("cv %.4f\n", *a);
      return 0;
    }
  } else {
    const double t0 = now();
    const auto fold = folds_of(tr, folds);
    std::vector<Config> grid;
    // Simplest first: a later configuration must be strictly better to be chosen.
    for (const char* f : {"pos,norm=none", "pos+d1,norm=centre", "pos+rel+d1,norm=none", "pos+rel+d1,norm=centre",
                          "pos+rel+d1+d2,norm=centre"}) {
      for (double floor : {0.01, 0.1}) {
        for (int states : {6, 10, 14}) {
          for (int mix : {1, 2}) {
            Config c;
            c.features = parse_features(f).value();
            c.hmm.topology.num_states = states;
            c.hmm.mixtures = mix;
            c.hmm.train.var_floor_fraction = floor;
            c.hmm.train.threads = threads;
            grid.push_back(c);
          }
        }
      }
    }
    double best_acc = -1;
    for (const Config& c : grid) {
      auto a = cross_validate(c, tr, fold, folds, classes);
      if (!a) {
        std::fprintf(stderr, "pbi-bench-natops: %s: %s\n", c.str().c_str(), a.error().message().c_str());
        return 1;
      }
      std::printf("  cv %.3f  %s\n", *a, c.str().c_str());
      std::fflush(stdout);
      if (*a > best_acc) {
        best_acc = *a;
        best = c;
      }
    }
    search_time = now() - t0;
    std::printf("chosen by %d-fold cross-validation on the training split (cv accuracy %.3f, %zu configurations, %.1f s):\n  %s\n",
                folds, best_acc, grid.size(), search_time, best.str().c_str());
  }

  const double t0 = now();
  auto ms = train_classes(make_features(tr, best.features), best.hmm);
  const double train_time = now() - t0;
  if (!ms) {
    std::fprintf(stderr, "pbi-bench-natops: %s\n", ms.error().message().c_str());
    return 1;
  }
  auto e = train_and_score(best, tr, te, classes);
  if (!e) {
    std::fprintf(stderr, "pbi-bench-natops: %s\n", e.error().message().c_str());
    return 1;
  }
  std::printf("test split, scored once: accuracy %.3f (%d of %zu)\n", e->accuracy, e->confusion.trace(), te.size());
  print_confusion(e->confusion, classes);
  std::printf("classes: 1 I have command, 2 All clear, 3 Not clear, 4 Spread wings, 5 Fold wings, 6 Lock wings\n");
  std::printf("published on this split (UEA bake-off, Ruiz et al. 2021):\n");
  for (const auto& p : kPublished) std::printf("  %-30s %.3f%s\n", p.method, p.accuracy, e->accuracy > p.accuracy ? "  (below ours)" : "");
  std::printf("  %-30s %.3f\n", "PBI isolated-gesture HMMs", e->accuracy);
  std::printf("BENCH natops_accuracy %.4f ratio\n", e->accuracy);
  std::printf("BENCH natops_train_time %.3f s\n", train_time);
  std::printf("BENCH natops_search_time %.2f s\n", search_time);
  if (!no_dtw) std::printf("BENCH natops_dtw_accuracy %.4f ratio\n", dtw_acc);
  return 0;
}
