#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hmm/synth.hpp"
#include "hmm/train.hpp"
#include "test_util.hpp"

namespace pbi::hmm {
namespace {

// Two-dimensional set of three units with well separated means; words = units, plus a
// two-unit word.
ModelSet truth_set() {
  ModelSet ms(2);
  ms.add_unit("a", Topology{.num_states = 2, .self_loop = 0.7});
  ms.add_unit("b", Topology{.num_states = 3, .self_loop = 0.6});
  ms.add_unit("c", Topology{.num_states = 2, .self_loop = 0.5});
  const double m[7][2] = {{-6, 0}, {-3, 4}, {0, -5}, {3, 3}, {6, -1}, {0, 8}, {-8, -6}};
  for (int s = 0; s < ms.num_states(); ++s) {
    ms.mutable_state(s).means.col(0) << m[s][0], m[s][1];
    ms.mutable_state(s).vars.col(0) << 0.5 + 0.1 * s, 1.0 - 0.05 * s;
  }
  ms.add_unit_words();
  (void)ms.add_word("AC", {"a", "c"});
  return ms;
}

std::vector<Sentence> corpus(const ModelSet& truth, int n, std::mt19937_64& rng) {
  const std::vector<std::string> vocab = {"a", "b", "c", "AC"};
  std::uniform_int_distribution<int> len(1, 4), pick(0, 3);
  std::vector<Sentence> out;
  for (int i = 0; i < n; ++i) {
    std::vector<std::string> labels;
    const int k = len(rng);
    for (int j = 0; j < k; ++j) labels.push_back(vocab[pick(rng)]);
    Sample s = sample(truth, labels, rng);
    s.sentence.name = numbered("s", i);
    out.push_back(std::move(s.sentence));
  }
  return out;
}

ModelSet untrained_like(const ModelSet& truth) {
  ModelSet ms(truth.dim());
  for (const Unit& u : truth.units()) ms.add_unit(u.name, Topology{.num_states = u.num_states()});
  ms.add_unit_words();
  (void)ms.add_word("AC", {"a", "c"});
  return ms;
}

TEST(Train, OneIterationEqualsExpectationsOverEnumeratedPaths) {
  // The E step by brute force: weight every path by its posterior, average the frames and
  // count the transitions; the M step of update() must give the same numbers.
  std::mt19937_64 rng(21);
  ModelSet ms(2);
  ms.add_unit("x", Topology{.num_states = 2, .self_loop = 0.5, .skip = 0.2});
  ms.add_unit("sp", Topology{.num_states = 1, .self_loop = 0.4, .tee = 0.3});
  testing::randomise(ms, rng);
  ms.add_unit_words();
  std::vector<Sentence> data;
  data.push_back(Sentence{"one", testing::random_frames(2, 5, rng), {"x", "sp", "x"}});
  data.push_back(Sentence{"two", testing::random_frames(2, 4, rng), {"sp", "x"}});

  const int ns = ms.num_states();
  Eigen::VectorXd occ = Eigen::VectorXd::Zero(ns);
  Eigen::MatrixXd s1 = Eigen::MatrixXd::Zero(2, ns), s2 = Eigen::MatrixXd::Zero(2, ns);
  std::vector<Eigen::MatrixXd> counts;
  for (const Unit& u : ms.units()) counts.push_back(Eigen::MatrixXd::Zero(u.trans.rows(), u.trans.cols()));
  for (const Sentence& s : data) {
    const auto units = units_of_words(ms, s.labels);
    ASSERT_TRUE(units.ok());
    const auto total = testing::brute_force(ms, *units, s.frames).total;
    testing::enumerate_paths(ms, *units, s.frames,
                             [&](double lp, const std::vector<int>& st, const std::vector<testing::Transition>& tr) {
                               const double w = std::exp(lp) / total;
                               for (size_t t = 0; t < st.size(); ++t) {
                                 occ(st[t]) += w;
                                 s1.col(st[t]) += w * s.frames.col(static_cast<Eigen::Index>(t));
                                 s2.col(st[t]) += w * s.frames.col(static_cast<Eigen::Index>(t)).array().square().matrix();
                               }
                               for (const auto& x : tr) counts[x.unit](x.from, x.to) += w;
                             });
  }
  ModelSet trained = ms;
  TrainOptions o;
  o.min_gaussian_occupancy = 0;
  o.absolute_var_floor = 1e-12;
  o.threads = 1;
  auto rep = embedded_iteration(trained, data, o);
  ASSERT_TRUE(rep.ok()) << rep.error().message();
  for (int s = 0; s < ns; ++s) {
    const Eigen::VectorXd mean = s1.col(s) / occ(s);
    const Eigen::VectorXd var = s2.col(s) / occ(s) - mean.array().square().matrix();
    EXPECT_TRUE(trained.state(s).means.col(0).isApprox(mean, 1e-9)) << s;
    EXPECT_TRUE(trained.state(s).vars.col(0).isApprox(var, 1e-8)) << s;
  }
  for (size_t u = 0; u < counts.size(); ++u) {
    for (int i = 0; i < counts[u].rows() - 1; ++i) {
      const Eigen::RowVectorXd want = counts[u].row(i) / counts[u].row(i).sum();
      EXPECT_TRUE(trained.units()[u].trans.row(i).isApprox(want, 1e-9))
          << "unit " << u << " row " << i << "\n" << trained.units()[u].trans.row(i) << "\n" << want;
    }
  }
}

TEST(Train, EmbeddedBaumWelchNeverLowersLikelihoodAndRecoversParameters) {
  std::mt19937_64 rng(5);
  const ModelSet truth = truth_set();
  const auto data = corpus(truth, 300, rng);
  ModelSet ms = untrained_like(truth);
  auto g = global_stats(data);
  ASSERT_TRUE(g.ok());
  TrainOptions o;
  flat_start(ms, *g, o);
  double prev = -std::numeric_limits<double>::infinity();
  for (int it = 0; it < 12; ++it) {
    auto rep = embedded_iteration(ms, data, o);
    ASSERT_TRUE(rep.ok()) << rep.error().message();
    EXPECT_GE(rep->log_likelihood, prev - 1e-6 * std::abs(prev)) << "iteration " << it;
    prev = rep->log_likelihood;
    EXPECT_EQ(rep->skipped, 0);
  }
  ASSERT_TRUE(ms.validate().ok());
  for (int s = 0; s < truth.num_states(); ++s) {
    EXPECT_LT((ms.state(s).means - truth.state(s).means).norm(), 0.2) << "state " << s << "\n"
                                                                     << ms.state(s).means;
    EXPECT_LT((ms.state(s).vars - truth.state(s).vars).cwiseAbs().maxCoeff(), 0.15) << "state " << s;
  }
  for (size_t u = 0; u < truth.units().size(); ++u) {
    EXPECT_LT((ms.units()[u].trans - truth.units()[u].trans).cwiseAbs().maxCoeff(), 0.05) << "unit " << u;
  }
}

TEST(Train, TwoThreadsGiveTheSameModelAsOne) {
  std::mt19937_64 rng(9);
  const ModelSet truth = truth_set();
  const auto data = corpus(truth, 60, rng);
  ModelSet a = untrained_like(truth);
  flat_start(a, *global_stats(data));
  ModelSet b = a;
  TrainOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  auto r1 = embedded_iteration(a, data, o1);
  auto r2 = embedded_iteration(b, data, o2);
  ASSERT_TRUE(r1.ok() && r2.ok());
  EXPECT_NEAR(r1->log_likelihood, r2->log_likelihood, 1e-9 * std::abs(r1->log_likelihood));
  for (int s = 0; s < a.num_states(); ++s) {
    EXPECT_TRUE(a.state(s).means.isApprox(b.state(s).means, 1e-10));
    EXPECT_TRUE(a.state(s).vars.isApprox(b.state(s).vars, 1e-10));
  }
}

TEST(Train, MixtureSplittingAndIsolatedTraining) {
  // A two-mixture truth; isolated segments; uniform init, split, re-estimate.
  std::mt19937_64 rng(31);
  ModelSet truth(1);
  truth.add_unit("p", Topology{.num_states = 1, .self_loop = 0.9, .num_mixtures = 2});
  truth.add_unit("q", Topology{.num_states = 1, .self_loop = 0.9, .num_mixtures = 1});
  truth.mutable_state(0).means << -3, 3;
  truth.mutable_state(0).weights << 0.3, 0.7;
  truth.mutable_state(1).means << 10;
  truth.add_unit_words();
  std::vector<Sentence> segs;
  for (int i = 0; i < 200; ++i) {
    Sample s = sample(truth, {i % 2 ? "p" : "q"}, rng);
    s.sentence.name = numbered("seg", i);
    segs.push_back(std::move(s.sentence));
  }
  ModelSet ms(1);
  ms.add_unit("p", Topology{.num_states = 1});
  ms.add_unit("q", Topology{.num_states = 1});
  ms.add_unit_words();
  auto reps = train_isolated(ms, segs, 2);
  ASSERT_TRUE(reps.ok()) << reps.error().message();
  split_mixtures(ms, 2);
  EXPECT_EQ(ms.num_gaussians(), 4);
  double prev = -1e300;
  for (int it = 0; it < 15; ++it) {
    auto r = embedded_iteration(ms, segs);
    ASSERT_TRUE(r.ok());
    EXPECT_GE(r->log_likelihood, prev - 1e-6 * std::abs(prev));
    prev = r->log_likelihood;
  }
  const State& p = ms.state(0);
  const int lo = p.means(0, 0) < p.means(0, 1) ? 0 : 1;
  EXPECT_NEAR(p.means(0, lo), -3, 0.25);
  EXPECT_NEAR(p.means(0, 1 - lo), 3, 0.25);
  EXPECT_NEAR(p.weights(lo), 0.3, 0.06);
  EXPECT_NEAR(ms.units()[0].trans(1, 1), 0.9, 0.02);
  // q was split too: its two components together still describe N(10, 1).
  EXPECT_NEAR(ms.state(1).means.row(0).dot(ms.state(1).weights), 10, 0.1);

  std::vector<Sentence> two = {Sentence{"bad", Eigen::MatrixXd::Zero(1, 3), {"p", "q"}}};
  auto bad = train_isolated(ms, two, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message(), "bad: isolated-word training needs exactly one label per segment, found 2");
}

TEST(Train, DegenerateDataFollowsTheRules) {
  std::mt19937_64 rng(3);
  const ModelSet truth = truth_set();
  auto data = corpus(truth, 40, rng);
  // A constant channel: variance would be 0 without the floor.
  for (Sentence& s : data) s.frames.row(1).setConstant(2.5);
  data[3].frames(0, 2) = std::numeric_limits<double>::quiet_NaN();
  data[5].frames.resize(2, 0);
  data[7].frames = data[7].frames.leftCols(1).eval();  // too short for its labels?
  data[7].labels = {"b", "b", "b"};
  ModelSet ms = untrained_like(truth);
  auto g = global_stats(data);
  ASSERT_TRUE(g.ok());
  EXPECT_DOUBLE_EQ(g->var(1), 0.0);
  flat_start(ms, *g);
  EXPECT_DOUBLE_EQ(ms.var_floor()(1), 1e-6);
  IterationReport last;
  for (int it = 0; it < 3; ++it) {
    auto rep = embedded_iteration(ms, data);
    ASSERT_TRUE(rep.ok());
    last = *rep;
  }
  EXPECT_TRUE(ms.validate().ok()) << ms.validate().error().message();
  for (int s = 0; s < ms.num_states(); ++s) {
    EXPECT_DOUBLE_EQ(ms.state(s).vars(1, 0), 1e-6);
    EXPECT_TRUE(ms.state(s).means.allFinite());
  }
  EXPECT_EQ(last.skipped, 3);
  ASSERT_EQ(last.warnings.size(), 3u);
  EXPECT_EQ(last.warnings[0], "s3: frame 3 channel 1 is nan; frames must be finite numbers; sentence skipped");
  EXPECT_EQ(last.warnings[1], "s5: no frames; skipped");
  EXPECT_EQ(last.warnings[2],
            "s7: 1 frames cannot pass through its 3 labels (too short, or pruned by the beam); skipped");

  data[0].labels.push_back("zz");
  auto err = embedded_iteration(ms, data);
  ASSERT_FALSE(err.ok());
  EXPECT_EQ(err.error().message(), "s0: label 'zz' is not a word of the model set");
}

}  // namespace
}  // namespace pbi::hmm
