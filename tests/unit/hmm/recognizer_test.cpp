#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "hmm/recognizer.hpp"
#include "hmm/synth.hpp"
#include "test_util.hpp"

namespace pbi::hmm {
namespace {

ModelSet word_set(int dim, double spread, std::mt19937_64& rng) {
  ModelSet ms = random_model_set(dim, 4, Topology{.num_states = 3, .self_loop = 0.6}, spread, rng);
  return ms;
}

double viterbi_of(const ModelSet& ms, const std::vector<int>& words, const Eigen::MatrixXd& f) {
  std::vector<int> units;
  for (int w : words) for (int u : ms.words()[w].units) units.push_back(u);
  const Chain c(ms, units);
  EmissionTable table(ms);
  Eigen::MatrixXd g, ll;
  table.compute(f, c.emission_states(), g, ll);
  return viterbi(c, ll).log_likelihood;
}

TEST(Recognizer, EqualsExhaustiveSearchOverWordSequences) {
  std::mt19937_64 rng(41);
  ModelSet ms(2);
  ms.add_unit("a", Topology{.num_states = 1, .self_loop = 0.5});
  ms.add_unit("b", Topology{.num_states = 2, .self_loop = 0.3});
  ms.add_unit("sp", Topology{.num_states = 1, .self_loop = 0.2, .tee = 0.5});
  testing::randomise(ms, rng, 0.7);
  ASSERT_TRUE(ms.add_word("A", {"a"}).ok());
  ASSERT_TRUE(ms.add_word("B", {"sp", "b"}).ok());  // a leading tee unit
  ASSERT_TRUE(ms.add_word("C", {"b", "sp"}).ok());
  auto net = Network::word_loop(ms);
  ASSERT_TRUE(net.ok());
  for (double penalty : {0.0, -2.0, 3.0}) {
    for (int trial = 0; trial < 6; ++trial) {
      const Eigen::MatrixXd f = testing::random_frames(2, 7, rng, 0.8);
      double best = -1e300;
      std::vector<int> best_seq;
      std::vector<int> seq;
      std::function<void()> rec = [&] {
        if (!seq.empty()) {
          const double v = viterbi_of(ms, seq, f);
          if (!is_log_zero(v) && v + penalty * seq.size() > best) {
            best = v + penalty * seq.size();
            best_seq = seq;
          }
        }
        if (seq.size() == 7) return;
        for (int w = 0; w < 3; ++w) {
          seq.push_back(w);
          rec();
          seq.pop_back();
        }
      };
      rec();
      RecognizerOptions o;
      o.beam = 0;
      o.word_insertion_penalty = penalty;
      auto words = recognise(ms, *net, f, o);
      ASSERT_TRUE(words.ok()) << words.error().message();
      std::vector<int> got;
      double total = 0;
      for (const auto& w : *words) {
        got.push_back(w.word);
        total += w.score + penalty;
      }
      // The recognised sequence is a best one (B = sp b and C = b sp can tie exactly when the
      // tee is taken), and its reported scores add up to its independent Viterbi score.
      ASSERT_FALSE(got.empty());
      EXPECT_NEAR(viterbi_of(ms, got, f) + penalty * got.size(), best, 1e-9)
          << "penalty " << penalty << " trial " << trial << " got " << ::testing::PrintToString(got)
          << " best " << ::testing::PrintToString(best_seq);
      EXPECT_NEAR(total, best, 1e-9);
      // Segments tile the frames.
      int next = 0;
      for (const auto& w : *words) {
        EXPECT_EQ(w.start, next);
        next = w.end + 1;
      }
      EXPECT_EQ(next, 7);
    }
  }
}

struct Streamed {
  std::vector<RecognisedWord> words;
  std::vector<int> decided_at;
};

Streamed stream(Recognizer& r, const Eigen::MatrixXd& f) {
  Streamed s;
  for (Eigen::Index t = 0; t < f.cols(); ++t) {
    auto w = r.push(f.col(t));
    EXPECT_TRUE(w.ok());
    for (auto& x : *w) {
      s.words.push_back(x);
      s.decided_at.push_back(static_cast<int>(t));
    }
  }
  for (auto& x : r.finish()) {
    s.words.push_back(x);
    s.decided_at.push_back(static_cast<int>(f.cols()));
  }
  return s;
}

TEST(Recognizer, StreamingDecidesWithBoundedDelayAndMatchesTheTruth) {
  std::mt19937_64 rng(43);
  const ModelSet ms = word_set(3, 3.0, rng);
  std::vector<std::string> labels;
  std::uniform_int_distribution<int> pick(0, 3);
  for (int i = 0; i < 40; ++i) labels.push_back(ms.words()[pick(rng)].name);
  const Sample truth = sample(ms, labels, rng);
  auto net = Network::word_loop(ms);
  ASSERT_TRUE(net.ok());
  for (int delay : {1000, 8}) {
    RecognizerOptions o;
    o.max_delay = delay;
    o.word_insertion_penalty = -5;
    auto rec = Recognizer::create(ms, *net, o);
    ASSERT_TRUE(rec.ok());
    const Streamed s = stream(*rec, truth.sentence.frames);
    std::vector<std::string> got;
    for (size_t i = 0; i < s.words.size(); ++i) {
      got.push_back(s.words[i].name);
      if (s.decided_at[i] < truth.sentence.frames.cols()) {
        EXPECT_LE(s.decided_at[i] - s.words[i].end, delay) << "word " << i;
        EXPECT_GE(s.decided_at[i], s.words[i].end);
      }
    }
    // Separated means: the recognised sequence is the spoken one, or nearly (delay 8 may
    // force an early wrong decision now and then).
    int match = 0;
    for (size_t i = 0; i < std::min(got.size(), labels.size()); ++i) match += got[i] == labels[i];
    if (delay == 1000) {
      EXPECT_EQ(got, labels);
      // Word ends agree with the generating path within two frames.
      for (size_t i = 0; i < got.size() && got == labels; ++i) EXPECT_NEAR(s.words[i].end, truth.word_end[i], 2);
      // Streaming decided most words before the end of the data.
      int early = 0;
      for (int d : s.decided_at) early += d < truth.sentence.frames.cols();
      EXPECT_GT(early, 30);
    } else {
      EXPECT_GE(match, 34) << "delay " << delay;
    }
  }
}

TEST(Recognizer, OptionalWordsAndInsertionPenalty) {
  std::mt19937_64 rng(47);
  const ModelSet ms = word_set(2, 4.0, rng);
  auto net = Network::sequence(ms, {"u0", "u1", "u2"}, {false, true, false});
  ASSERT_TRUE(net.ok());
  const Sample with = sample(ms, {"u0", "u1", "u2"}, rng);
  const Sample without = sample(ms, {"u0", "u2"}, rng);
  auto names = [](const std::vector<RecognisedWord>& ws) {
    std::vector<std::string> n;
    for (const auto& w : ws) n.push_back(w.name);
    return n;
  };
  auto a = recognise(ms, *net, with.sentence.frames);
  auto b = recognise(ms, *net, without.sentence.frames);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(names(*a), (std::vector<std::string>{"u0", "u1", "u2"}));
  EXPECT_EQ(names(*b), (std::vector<std::string>{"u0", "u2"}));
  // A prohibitive insertion penalty in a loop yields the fewest words that fit.
  auto loop = Network::word_loop(ms);
  RecognizerOptions o;
  o.word_insertion_penalty = -1e6;
  auto c = recognise(ms, *loop, with.sentence.frames, o);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->size(), 1u);
}

TEST(Recognizer, RefusesBadFramesAndNetworks) {
  std::mt19937_64 rng(53);
  ModelSet ms = word_set(2, 2.0, rng);
  auto net = Network::word_loop(ms);
  auto rec = Recognizer::create(ms, *net);
  ASSERT_TRUE(rec.ok());
  Eigen::VectorXd f(2);
  f << 0.5, std::numeric_limits<double>::infinity();
  auto r = rec->push(f);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message(), "recognizer: frame 1 channel 2 is inf; frame ignored");
  auto r2 = rec->push(Eigen::VectorXd::Zero(3));
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.error().message(), "recognizer: frame 1 has 3 values, the models 2");
  EXPECT_TRUE(rec->push(Eigen::VectorXd::Zero(2)).ok());
  EXPECT_EQ(rec->frames(), 1);

  ms.add_unit("sp", Topology{.num_states = 1, .tee = 0.3});
  ASSERT_TRUE(ms.add_word("SIL", {"sp"}).ok());
  auto bad = Network::word_loop(ms);
  ASSERT_TRUE(bad.ok());
  auto rb = Recognizer::create(ms, *bad);
  ASSERT_FALSE(rb.ok());
  EXPECT_EQ(rb.error().message(),
            "network: word 'SIL' can be passed without a frame (all its units are tees); give it an emitting unit");
  auto unknown = Network::word_loop(ms, {"u0", "nope"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().message(), "word loop: 'nope' is not a word of the model set");
}

TEST(ForcedAlignment, FindsTheGeneratingBoundaries) {
  std::mt19937_64 rng(59);
  const ModelSet ms = word_set(3, 4.0, rng);
  const std::vector<std::string> labels = {"u1", "u3", "u0", "u1"};
  const Sample s = sample(ms, labels, rng);
  auto al = force_align(ms, labels, s.sentence.frames);
  ASSERT_TRUE(al.ok()) << al.error().message();
  ASSERT_EQ(al->words.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(al->words[i].end, s.word_end[i], 1) << i;
  int same = 0;
  for (size_t t = 0; t < s.states.size(); ++t) same += al->states[t] == s.states[t];
  EXPECT_GT(same, static_cast<int>(0.95 * s.states.size()));
  auto short_one = force_align(ms, labels, s.sentence.frames.leftCols(3));
  ASSERT_FALSE(short_one.ok());
  EXPECT_EQ(short_one.error().message(), "alignment: 3 frames cannot pass through the 4 labels");
}

}  // namespace
}  // namespace pbi::hmm
