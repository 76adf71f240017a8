// pbi-bench-hmm [--quick]
//
// Gesture-sized models (thesis Table 2 units, 44-dim features, 38 emitting states, 4
// mixtures) and a synthetic corpus shaped like section 4.2.3 (~4,000 sentences of ~4.8
// gestures, ~1.5 M frames; --quick: 200 sentences). Prints, at the end, one line per figure:
//   BENCH hmm_decode_fps <frames/s>          token passing, word loop, one core
//   BENCH hmm_bw_embedded_seconds <s>        one embedded BW iteration, whole corpus, 2 threads
//   BENCH hmm_bw_embedded_fps <frames/s>     the same in frames per second
//   BENCH hmm_bw_fps <frames/s>              single-model BW, one core, our implementation
//   BENCH ghmm_bw_fps <frames/s>             the same model and data through GHMM
//   BENCH hmm_vs_ghmm_bw_ratio <x>           hmm_bw_fps / ghmm_bw_fps
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "ghmm_bridge.hpp"
#include "hmm/recognizer.hpp"
#include "hmm/synth.hpp"
#include "hmm/train.hpp"

using namespace pbi::hmm;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Table 2: gesture symbols and their units; one-unit gestures get 3 states, the units of
// two-unit gestures 2 states each, sp one state (a tee).
ModelSet gesture_models(int dim, int mixtures, double self_loop) {
  ModelSet ms(dim);
  const char* single[] = {"pti", "ptl", "ptx", "gpw", "gpc", "opn", "gbg"};
  const char* pairs[] = {"wvf1", "wvf2", "wvb1", "wvb2", "tno1", "tno2", "tni1", "tni2"};
  for (const char* u : single) ms.add_unit(u, Topology{.num_states = 3, .self_loop = self_loop, .num_mixtures = mixtures});
  for (const char* u : pairs) ms.add_unit(u, Topology{.num_states = 2, .self_loop = self_loop, .num_mixtures = mixtures});
  ms.add_unit("sp", Topology{.num_states = 1, .self_loop = 0.5, .tee = 0.5, .num_mixtures = mixtures});
  auto add = [&](const char* w, std::vector<std::string> u) { (void)ms.add_word(w, u); };
  add("PTI", {"pti"});
  add("PTL", {"ptl"});
  add("PTX", {"ptx"});
  add("GPW", {"gpw"});
  add("GPC", {"gpc"});
  add("WVF", {"wvf1", "wvf2", "sp"});
  add("WVB", {"wvb1", "wvb2", "sp"});
  add("TNO", {"tno1", "tno2"});
  add("TNI", {"tni1", "tni2"});
  add("OPN", {"opn", "sp"});
  add("GBG", {"gbg"});
  return ms;
}

void randomise(ModelSet& ms, std::mt19937_64& rng) {
  std::normal_distribution<double> z(0.0, 1.0);
  std::uniform_real_distribution<double> v(0.02, 0.08), w(0.5, 1.5);
  for (Unit& u : ms.mutable_units()) {
    for (State& st : u.states) {
      for (int m = 0; m < st.num_mixtures(); ++m) {
        for (int d = 0; d < st.dim(); ++d) {
          st.means(d, m) = 0.6 * z(rng);  // joint angles, radians
          st.vars(d, m) = v(rng);
        }
        st.weights(m) = w(rng);
      }
      st.weights /= st.weights.sum();
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--quick]\n", argv[0]);
      return 2;
    }
  }
  const int dim = 44, mix = 4;
  const int sentences = quick ? 200 : 4000;
  const int decode_frames = quick ? 20000 : 300000;
  const int ghmm_frames = quick ? 2000 : 12000;
  std::mt19937_64 rng(2024);
  ModelSet truth = gesture_models(dim, mix, 0.96);
  randomise(truth, rng);
  std::fprintf(stderr, "models: %d units, %d emitting states, %d Gaussians, %d dims\n",
               static_cast<int>(truth.units().size()), truth.num_states(), truth.num_gaussians(), dim);

  // Corpus: sentences of 3-7 gestures (mean ~4.8 as in 19,200 / 4,000).
  std::vector<Sentence> corpus;
  std::uniform_int_distribution<int> len(3, 7), pick(0, static_cast<int>(truth.words().size()) - 1);
  long frames = 0;
  double t0 = now();
  for (int i = 0; i < sentences; ++i) {
    std::vector<std::string> labels;
    const int k = len(rng);
    for (int j = 0; j < k; ++j) labels.push_back(truth.words()[pick(rng)].name);
    Sample s = sample(truth, labels, rng);
    s.sentence.name = numbered("s", i);
    frames += s.sentence.frames.cols();
    corpus.push_back(std::move(s.sentence));
  }
  std::fprintf(stderr, "corpus: %d sentences, %ld frames (generated in %.1f s)\n", sentences, frames, now() - t0);

  // 1. Embedded Baum-Welch, flat start, 2 threads: time the second iteration (the first
  //    one after a flat start is atypically cheap to align).
  ModelSet ms = gesture_models(dim, mix, 0.6);
  flat_start(ms, *global_stats(corpus));
  TrainOptions opt;
  opt.threads = 2;
  auto r0 = embedded_iteration(ms, corpus, opt);
  if (!r0) {
    std::fprintf(stderr, "training failed: %s\n", r0.error().message().c_str());
    return 1;
  }
  t0 = now();
  auto r1 = embedded_iteration(ms, corpus, opt);
  const double bw_seconds = now() - t0;
  if (!r1) return 1;
  std::fprintf(stderr, "embedded BW: log L/frame %.3f -> %.3f, %d skipped, %.2f s\n", r0->per_frame(), r1->per_frame(),
               r1->skipped, bw_seconds);

  // 2. Decoding with the true models, word loop over all gestures, one core.
  std::vector<std::string> labels;
  Eigen::MatrixXd stream(dim, 0);
  {
    std::vector<Eigen::MatrixXd> parts;
    long n = 0;
    while (n < decode_frames) {
      labels.push_back(truth.words()[pick(rng)].name);
      Sample s = sample(truth, {labels.back()}, rng);
      n += s.sentence.frames.cols();
      parts.push_back(std::move(s.sentence.frames));
    }
    stream.resize(dim, n);
    long at = 0;
    for (auto& p : parts) {
      stream.middleCols(at, p.cols()) = p;
      at += p.cols();
    }
  }
  auto net = Network::word_loop(truth);
  RecognizerOptions ro;
  ro.word_insertion_penalty = -20;
  auto rec = Recognizer::create(truth, *net, ro);
  if (!rec) return 1;
  std::vector<std::string> got;
  t0 = now();
  for (Eigen::Index t = 0; t < stream.cols(); ++t) {
    auto w = rec->push(stream.col(t));
    for (const auto& x : *w) got.push_back(x.name);
  }
  for (const auto& x : rec->finish()) got.push_back(x.name);
  const double decode_seconds = now() - t0;
  const double decode_fps = stream.cols() / decode_seconds;
  int same = 0;
  for (size_t i = 0; i < std::min(got.size(), labels.size()); ++i) same += got[i] == labels[i];
  std::fprintf(stderr, "decode: %ld frames in %.2f s, %zu words recognised of %zu spoken, %d in place\n",
               static_cast<long>(stream.cols()), decode_seconds, got.size(), labels.size(), same);

  // 3. Single-model Baum-Welch, ours vs GHMM, one core, same data, same model size: one
  //    left-right unit with as many states as the gesture set, every state able to exit
  //    with the same small probability (GHMM's free end; see ghmm_bridge.hpp).
  const int n_states = truth.num_states();
  ModelSet single(dim);
  {
    Unit u;
    u.name = "all";
    const double c = 0.001;
    u.trans = Eigen::MatrixXd::Zero(n_states + 2, n_states + 2);
    u.trans(0, 1) = 1.0;
    for (int i = 1; i <= n_states; ++i) {
      u.trans(i, n_states + 1) = c;
      if (i < n_states) {
        u.trans(i, i) = 0.95 * (1 - c);
        u.trans(i, i + 1) = 0.05 * (1 - c);
      } else {
        u.trans(i, i) = 1 - c;
      }
    }
    for (int s = 0; s < n_states; ++s) {
      State st;
      st.weights = Eigen::VectorXd::Constant(mix, 1.0 / mix);
      st.means = Eigen::MatrixXd::Zero(dim, mix);
      st.vars = Eigen::MatrixXd::Ones(dim, mix);
      u.states.push_back(st);
    }
    single.add_unit(std::move(u));
    single.add_unit_words();
  }
  std::vector<Sentence> subset;
  long sub_frames = 0;
  for (const Sentence& s : corpus) {
    if (sub_frames >= ghmm_frames) break;
    if (s.frames.cols() < n_states) continue;
    subset.push_back(Sentence{s.name, s.frames, {"all"}});
    sub_frames += s.frames.cols();
  }
  if (Status st = init_uniform(single, subset); !st) return 1;
  // Uniform init gives every component the same mean; spread them as mixture splitting does.
  for (int s = 0; s < single.num_states(); ++s) {
    State& st = single.mutable_state(s);
    for (int m = 1; m < mix; ++m) st.means.col(m) += (m % 2 ? 0.2 : -0.2) * ((m + 1) / 2) * st.vars.col(m).cwiseSqrt();
  }
  pbi::hmm::testing::GhmmModel gh(single, 0);
  TrainOptions one;
  one.threads = 1;
  ModelSet ours = single;
  t0 = now();
  auto rs = embedded_iteration(ours, subset, one);
  const double ours_seconds = now() - t0;
  if (!rs) return 1;
  std::vector<Eigen::MatrixXd> seqs;
  for (const Sentence& s : subset) seqs.push_back(s.frames);
  t0 = now();
  const double ghmm_logp = gh.baum_welch(seqs, 1);
  const double ghmm_seconds = now() - t0;
  std::fprintf(stderr, "single-model BW on %ld frames: ours %.3f s (log L %.1f), GHMM %.3f s (log L %.1f)\n", sub_frames,
               ours_seconds, rs->log_likelihood, ghmm_seconds, ghmm_logp);
  const double ours_fps = sub_frames / ours_seconds, ghmm_fps = sub_frames / ghmm_seconds;

  std::printf("BENCH hmm_decode_fps %.0f frames/s\n", decode_fps);
  std::printf("BENCH hmm_bw_embedded_seconds %.2f s\n", bw_seconds);
  std::printf("BENCH hmm_bw_embedded_fps %.0f frames/s\n", frames / bw_seconds);
  std::printf("BENCH hmm_bw_fps %.0f frames/s\n", ours_fps);
  std::printf("BENCH ghmm_bw_fps %.0f frames/s\n", ghmm_fps);
  std::printf("BENCH hmm_vs_ghmm_bw_ratio %.1f x\n", ours_fps / ghmm_fps);
  return 0;
}
