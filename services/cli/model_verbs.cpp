#include "model_verbs.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "hmm/features.hpp"
#include "hmm/io.hpp"
#include "hmm/isolated.hpp"
#include "hmm/mllr.hpp"
#include "hmm/recognizer.hpp"
#include "hmm/score.hpp"
#include "hmm/synth.hpp"
#include "hmm/train.hpp"
#include "hmm/uea_ts.hpp"

namespace pbi::cli {

namespace {

using namespace pbi::hmm;

[[noreturn]] void fail(const std::string& verb, const std::string& why) {
  std::cerr << "pbi model " << verb << ": " << why << "\n";
  throw CLI::RuntimeError(1);
}

template <class T>
T need(const std::string& verb, Expected<T> e) {
  if (!e) fail(verb, e.error().message());
  return std::move(e.value());
}

void need(const std::string& verb, const Status& s) {
  if (!s) fail(verb, s.error().message());
}

void print_warnings(const IterationReport& r) {
  const size_t shown = std::min<size_t>(r.warnings.size(), 5);
  for (size_t i = 0; i < shown; ++i) std::cerr << "  warning: " << r.warnings[i] << "\n";
  if (r.warnings.size() > shown) std::cerr << "  (" << r.warnings.size() - shown << " more warnings)\n";
}

// Dictionary file: "WORD unit unit ..." per line; '#' comments.
Expected<std::vector<std::pair<std::string, std::vector<std::string>>>> read_dictionary(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error(path + ": cannot open");
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream is(line);
    std::string w;
    if (!(is >> w) || w[0] == '#') continue;
    std::vector<std::string> units;
    std::string u;
    while (is >> u) units.push_back(u);
    if (units.empty()) return Error(path + ":" + std::to_string(n) + ": word '" + w + "' has no units");
    out.emplace_back(w, units);
  }
  return out;
}

struct TrainArgs {
  std::string data, manifest, out, dict, ts, features;
  int states = 3, mixtures = 1, iterations = 4, threads = 2;
  double self_loop = 0.6, var_floor = 0.01;
};

// Isolated training from a UEA .ts file: one model per class, each sample one example.
void train_ts(const TrainArgs& a) {
  const std::string v = "train";
  const TsDataset ts = need(v, read_ts(a.ts));
  const FeatureOptions fo = need(v, parse_features(a.features.empty() ? "pos" : a.features));
  IsolatedConfig c;
  c.topology.num_states = a.states;
  c.topology.self_loop = a.self_loop;
  c.mixtures = a.mixtures;
  c.iterations = a.iterations;
  c.train.threads = a.threads;
  c.train.var_floor_fraction = a.var_floor;
  std::cerr << "training " << ts.class_labels.size() << " classes (" << a.states << " states, " << a.mixtures
            << " mixtures, features " << to_string(fo) << ") on " << ts.size() << " samples of " << a.ts << "\n";
  std::vector<IterationReport> reports;
  ModelSet ms = need(v, train_classes(make_features(to_sentences(ts, a.ts), fo), c, &reports));
  for (size_t i = 0; i < reports.size(); ++i) {
    std::cerr << "iteration " << i + 1 << "/" << reports.size() << ": log L/frame " << reports[i].per_frame() << ", "
              << reports[i].sentences << " samples, " << reports[i].skipped << " skipped\n";
    print_warnings(reports[i]);
  }
  ms.set_front_end(to_string(fo));
  need(v, save_models(ms, a.out));
  std::cerr << "wrote " << a.out << "\n";
}

void train(const TrainArgs& a) {
  const std::string v = "train";
  if (!a.ts.empty()) {
    if (!a.data.empty() || !a.manifest.empty() || !a.dict.empty()) fail(v, "--ts replaces --data, --manifest and --dict");
    return train_ts(a);
  }
  if (a.data.empty() || a.manifest.empty()) fail(v, "give --data and --manifest, or --ts");
  if (!a.features.empty()) fail(v, "--features is for --ts (isolated) training");
  auto corpus = need(v, load_corpus(a.data, a.manifest));
  int dim = -1;
  for (const auto& s : corpus) if (s.frames.cols() > 0) { dim = static_cast<int>(s.frames.rows()); break; }
  if (dim < 0) fail(v, a.manifest + ": no frames in any sentence");
  ModelSet ms(dim);
  const Topology topo{.num_states = a.states, .self_loop = a.self_loop};
  if (!a.dict.empty()) {
    for (const auto& [w, units] : need(v, read_dictionary(a.dict))) {
      for (const auto& u : units) {
        if (ms.find_unit(u) >= 0) continue;
        // HTK's convention: "sp" is a one-state tee unit.
        ms.add_unit(u, u == "sp" ? Topology{.num_states = 1, .self_loop = 0.5, .tee = 0.5} : topo);
      }
      need(v, ms.add_word(w, units));
    }
  } else {
    for (const auto& s : corpus)
      for (const auto& l : s.labels)
        if (ms.find_unit(l) < 0) ms.add_unit(l, topo);
    ms.add_unit_words();
  }
  TrainOptions opt;
  opt.threads = a.threads;
  opt.var_floor_fraction = a.var_floor;
  flat_start(ms, need(v, global_stats(corpus)), opt);
  std::cerr << "training " << ms.words().size() << " words, " << ms.units().size() << " units, " << ms.num_states()
            << " states on " << corpus.size() << " sentences\n";
  int mix = 1;
  int step = 0;
  const int stages = 1 + (a.mixtures > 1 ? static_cast<int>(std::ceil(std::log2(a.mixtures))) : 0);
  for (int stage = 0; stage < stages; ++stage) {
    if (stage > 0) {
      mix = std::min(a.mixtures, mix * 2);
      split_mixtures(ms, mix);
    }
    for (int it = 0; it < a.iterations; ++it) {
      auto r = need(v, embedded_iteration(ms, corpus, opt));
      ++step;
      std::cerr << "iteration " << step << "/" << stages * a.iterations << " (" << mix << " mixtures): log L/frame "
                << r.per_frame() << ", " << r.sentences << " sentences, " << r.skipped << " skipped\n";
      print_warnings(r);
    }
  }
  need(v, save_models(ms, a.out));
  std::cerr << "wrote " << a.out << "\n";
}

struct AdaptArgs {
  std::string model, data, manifest, out;
  int classes = 1, passes = 2;
  double min_occupancy = 200;
  bool unsupervised = false, no_variances = false;
  double penalty = -20;
};

void adapt(const AdaptArgs& a) {
  const std::string v = "adapt";
  const ModelSet base = need(v, load_models(a.model));
  auto corpus = need(v, load_corpus(a.data, a.manifest));
  if (!base.front_end().empty()) corpus = make_features(corpus, need(v, parse_features(base.front_end())));
  MllrOptions o;
  o.max_classes = a.classes;
  o.min_occupancy = a.min_occupancy;
  o.adapt_variances = !a.no_variances;
  MllrAdapter ad(base, o);
  const Network net = need(v, Network::word_loop(base));
  RecognizerOptions ro;
  ro.word_insertion_penalty = a.penalty;
  for (int pass = 0; pass < a.passes; ++pass) {
    ad.restart();
    int used = 0;
    for (const auto& s : corpus) {
      if (a.unsupervised) {
        auto r = ad.add_unsupervised(s.frames, net, ro);
        if (!r) std::cerr << "  warning: " << s.name << ": " << r.error().message() << "\n";
        else ++used;
      } else if (Status st = ad.add(s); !st) {
        std::cerr << "  warning: " << st.error().message() << "\n";
      } else {
        ++used;
      }
    }
    ad.update();
    std::cerr << "pass " << pass + 1 << "/" << a.passes << ": " << used << " sentences, " << ad.occupancy()
              << " frames of occupancy\n";
  }
  const MllrTransform t = ad.estimate();
  need(v, save_transform(t, a.out));
  std::cerr << "wrote " << a.out << " (" << t.classes.size() << " transform classes)\n";
}

struct RecogniseArgs {
  std::string model, transform, data, manifest, out;
  double penalty = -20, beam = 300;
};

void recognise_verb(const RecogniseArgs& a) {
  const std::string v = "recognise";
  ModelSet ms = need(v, load_models(a.model));
  if (!a.transform.empty()) ms = need(v, apply(ms, need(v, load_transform(a.transform))));
  const auto entries = need(v, read_manifest(a.manifest));
  const Network net = need(v, Network::word_loop(ms));
  const FeatureOptions front_end = ms.front_end().empty() ? FeatureOptions{}
                                                          : need(v, parse_features(ms.front_end()));
  RecognizerOptions ro;
  ro.word_insertion_penalty = a.penalty;
  ro.beam = a.beam;
  std::ostringstream out;
  size_t done = 0;
  for (const auto& e : entries) {
    const std::string path = (std::filesystem::path(a.data) / e.file).string();
    auto frames = need(v, read_frames(path));
    if (!ms.front_end().empty()) frames = make_features(frames, front_end);
    const auto words = need(v, recognise(ms, net, frames, ro));
    out << e.file;
    for (const auto& w : words) out << ' ' << w.name;
    if (words.empty()) out << " !NULL";
    out << '\n';
    if (++done % 100 == 0) std::cerr << "recognised " << done << "/" << entries.size() << "\n";
  }
  std::ofstream f(a.out);
  if (!(f << out.str())) fail(v, a.out + ": cannot write");
  std::cerr << "wrote " << a.out << " (" << entries.size() << " sentences)\n";
}

void score(const std::string& ref, const std::string& hyp) {
  const std::string v = "score";
  const auto r = need(v, read_manifest(ref));
  const auto h = need(v, read_manifest(hyp));
  std::map<std::string, std::vector<std::string>> hyps;
  for (const auto& e : h) hyps[e.file] = e.labels.size() == 1 && e.labels[0] == "!NULL" ? std::vector<std::string>{} : e.labels;
  Scorer sc;
  for (const auto& e : r) {
    auto it = hyps.find(e.file);
    if (it == hyps.end()) fail(v, hyp + ": no hypothesis for '" + e.file + "' (" + ref + ":" + std::to_string(e.line) + ")");
    sc.add(e.labels, it->second);
  }
  std::cout << sc.result().report();
}

struct EvaluateArgs {
  std::string model, ts, data, manifest, out;
};

// Isolated classification: each sample (a .ts sample, or a whole frame file of a manifest
// with one label) gets the word of highest likelihood; accuracy and confusion matrix.
void evaluate(const EvaluateArgs& a) {
  const std::string v = "evaluate";
  const ModelSet ms = need(v, load_models(a.model));
  const FeatureOptions fo = ms.front_end().empty() ? FeatureOptions{} : need(v, parse_features(ms.front_end()));
  std::vector<Sentence> data;
  if (!a.ts.empty()) {
    if (!a.data.empty() || !a.manifest.empty()) fail(v, "--ts replaces --data and --manifest");
    data = to_sentences(need(v, read_ts(a.ts)), a.ts);
  } else {
    if (a.data.empty() || a.manifest.empty()) fail(v, "give --ts, or --data and --manifest");
    data = need(v, load_corpus(a.data, a.manifest));
    for (const Sentence& s : data) {
      if (s.labels.size() != 1) fail(v, s.name + ": isolated evaluation needs one label per file, found " + std::to_string(s.labels.size()));
    }
  }
  const IsolatedClassifier clf(ms);
  Scorer sc;
  int hits = 0;
  std::ostringstream hyp;
  for (const Sentence& s : data) {
    const auto r = need(v, clf.classify(make_features(s.frames, fo), s.name));
    sc.add(s.labels, r.word < 0 ? std::vector<std::string>{} : std::vector<std::string>{r.name});
    hits += r.name == s.labels[0];
    hyp << s.name << ' ' << (r.word < 0 ? "!NULL" : r.name) << '\n';
  }
  if (!a.out.empty()) {
    std::ofstream f(a.out);
    if (!(f << hyp.str())) fail(v, a.out + ": cannot write");
  }
  std::cout << "accuracy " << static_cast<double>(hits) / static_cast<double>(data.size()) << " (" << hits << " of "
            << data.size() << ")\n"
            << sc.result().report();
}

struct GenerateArgs {
  std::string out;
  int sentences = 100, dim = 44, seed = 1;
  double shift = 0.0;
};

// A synthetic gesture dataset from random Table-2-like models: frame files, manifest.txt
// and dict.txt. --shift moves every mean by that much (a "new user").
void generate(const GenerateArgs& a) {
  const std::string v = "generate";
  std::mt19937_64 rng(static_cast<unsigned long long>(a.seed));
  // The same seed-independent vocabulary models every time (model seed fixed), so that a
  // shifted set is the same gestures performed differently.
  std::mt19937_64 model_rng(77);
  ModelSet truth = random_model_set(a.dim, 6, Topology{.num_states = 3, .self_loop = 0.8}, 1.0, model_rng);
  for (int s = 0; s < truth.num_states(); ++s) {
    truth.mutable_state(s).vars *= 0.1;
    truth.mutable_state(s).means.array() += a.shift;
  }
  const std::vector<std::string> names = {"PTI", "GPW", "WVF", "TNO", "OPN", "GBG"};
  std::filesystem::create_directories(a.out);
  std::ofstream manifest(std::filesystem::path(a.out) / "manifest.txt");
  std::ofstream dict(std::filesystem::path(a.out) / "dict.txt");
  for (size_t i = 0; i < names.size(); ++i) dict << names[i] << " u" << i << "\n";
  std::uniform_int_distribution<int> len(2, 5), pick(0, 5);
  for (int i = 0; i < a.sentences; ++i) {
    std::vector<std::string> units, labels;
    const int k = len(rng);
    for (int j = 0; j < k; ++j) {
      const int w = pick(rng);
      units.push_back(numbered("u", w));
      labels.push_back(names[w]);
    }
    const Sample s = sample(truth, units, rng);
    const std::string file = numbered("s", i) + ".txt";
    need(v, write_frames(s.sentence.frames, (std::filesystem::path(a.out) / file).string()));
    manifest << file;
    for (const auto& l : labels) manifest << ' ' << l;
    manifest << '\n';
  }
  if (!manifest || !dict) fail(v, a.out + ": cannot write manifest.txt or dict.txt");
  std::cerr << "wrote " << a.sentences << " sentences to " << a.out << "\n";
}

}  // namespace

void add_model_verbs(CLI::App& pbi) {
  CLI::App* model = pbi.add_subcommand("model", "Train, adapt, recognise and score HMM gesture models");
  model->require_subcommand(1);

  auto ta = std::make_shared<TrainArgs>();
  CLI::App* t = model->add_subcommand("train", "Embedded Baum-Welch training from unsegmented labelled sentences");
  t->add_option("--data", ta->data, "Folder of frame files (with --manifest)");
  t->add_option("--manifest", ta->manifest, "Manifest: <frame file> <label>... per line");
  t->add_option("--ts", ta->ts, "Or: a UEA archive .ts file; one isolated model per class");
  t->add_option("--features", ta->features, "With --ts: feature spec, e.g. pos+rel+d1,norm=centre (saved in the model)");
  t->add_option("--var-floor", ta->var_floor, "Variance floor as a fraction of the global variance")->check(CLI::Range(1e-6, 10.0));
  t->add_option("--out", ta->out, "Model file to write")->required();
  t->add_option("--dict", ta->dict, "Dictionary: <WORD> <unit>... per line (default: one unit per label)");
  t->add_option("--states", ta->states, "Emitting states per unit")->check(CLI::Range(1, 50));
  t->add_option("--mixtures", ta->mixtures, "Gaussians per state (split 1, 2, 4, ...)")->check(CLI::Range(1, 64));
  t->add_option("--iterations", ta->iterations, "Baum-Welch iterations per mixture stage")->check(CLI::Range(1, 100));
  t->add_option("--threads", ta->threads, "Accumulation threads")->check(CLI::Range(1, 64));
  t->callback([ta] { train(*ta); });

  auto aa = std::make_shared<AdaptArgs>();
  CLI::App* a = model->add_subcommand("adapt", "MLLR transform for a new user from a little data");
  a->add_option("--model", aa->model, "Base model file")->required();
  a->add_option("--data", aa->data, "Folder of frame files")->required();
  a->add_option("--manifest", aa->manifest, "Manifest (labels are ignored with --unsupervised)")->required();
  a->add_option("--out", aa->out, "Transform file to write")->required();
  a->add_option("--classes", aa->classes, "Regression classes (1: one global transform)")->check(CLI::Range(1, 256));
  a->add_option("--passes", aa->passes, "Alignment passes")->check(CLI::Range(1, 20));
  a->add_option("--min-occupancy", aa->min_occupancy, "Frames a class needs for its own transform");
  a->add_flag("--unsupervised", aa->unsupervised, "Use recognised instead of given labels");
  a->add_flag("--no-variances", aa->no_variances, "Adapt means only");
  a->callback([aa] { adapt(*aa); });

  auto ra = std::make_shared<RecogniseArgs>();
  CLI::App* r = model->add_subcommand("recognise", "Token-passing recognition over a loop of all words");
  r->alias("recognize");
  r->add_option("--model", ra->model, "Model file")->required();
  r->add_option("--transform", ra->transform, "MLLR transform file to apply");
  r->add_option("--data", ra->data, "Folder of frame files")->required();
  r->add_option("--manifest", ra->manifest, "Manifest naming the frame files (labels ignored)")->required();
  r->add_option("--out", ra->out, "Hypotheses to write, in manifest format")->required();
  r->add_option("--penalty", ra->penalty, "Word insertion penalty (log)");
  r->add_option("--beam", ra->beam, "Beam (log)");
  r->callback([ra] { recognise_verb(*ra); });

  auto refs = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* s = model->add_subcommand("score", "HResults-style %Correct, %Accuracy and confusion matrix");
  s->add_option("--ref", refs->first, "Reference manifest")->required();
  s->add_option("--hyp", refs->second, "Hypotheses from 'pbi model recognise'")->required();
  s->callback([refs] { score(refs->first, refs->second); });

  auto ea = std::make_shared<EvaluateArgs>();
  CLI::App* e = model->add_subcommand("evaluate", "Isolated classification: accuracy and confusion matrix");
  e->add_option("--model", ea->model, "Model file")->required();
  e->add_option("--ts", ea->ts, "UEA archive .ts file to classify");
  e->add_option("--data", ea->data, "Or: folder of frame files (with --manifest, one label per file)");
  e->add_option("--manifest", ea->manifest, "Manifest: <frame file> <label> per line");
  e->add_option("--out", ea->out, "Write '<sample> <recognised class>' per line here");
  e->callback([ea] { evaluate(*ea); });

  auto ga = std::make_shared<GenerateArgs>();
  CLI::App* g = model->add_subcommand("generate", "Write a synthetic gesture dataset (frames, manifest, dictionary)");
  g->add_option("--out", ga->out, "Folder to create")->required();
  g->add_option("--sentences", ga->sentences, "Number of sentences")->check(CLI::Range(1, 1000000));
  g->add_option("--dim", ga->dim, "Values per frame")->check(CLI::Range(1, 1000));
  g->add_option("--seed", ga->seed, "Random seed");
  g->add_option("--shift", ga->shift, "Add this to every mean (a new user)");
  g->callback([ga] { generate(*ga); });
}

}  // namespace pbi::cli
