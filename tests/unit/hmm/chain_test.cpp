#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hmm/chain.hpp"
#include "hmm/emission.hpp"
#include "test_util.hpp"

namespace pbi::hmm {
namespace {

using testing::brute_force;

Eigen::MatrixXd densities(const ModelSet& ms, const Chain& c, const Eigen::MatrixXd& f) {
  EmissionTable table(ms);
  Eigen::MatrixXd g, ll;
  table.compute(f, c.emission_states(), g, ll);
  return ll;
}

// Three units: one with a skip, a tee unit (like sp) and a two-mixture unit.
ModelSet tiny_set(std::mt19937_64& rng) {
  ModelSet ms(2);
  ms.add_unit("a", Topology{.num_states = 3, .self_loop = 0.4, .skip = 0.25, .num_mixtures = 1});
  ms.add_unit("sp", Topology{.num_states = 1, .self_loop = 0.3, .tee = 0.35});
  ms.add_unit("b", Topology{.num_states = 2, .self_loop = 0.55, .num_mixtures = 2});
  testing::randomise(ms, rng);
  ms.add_unit_words();
  return ms;
}

TEST(Emission, MatchesDirectDensity) {
  std::mt19937_64 rng(7);
  ModelSet ms = tiny_set(rng);
  // Far from the origin, so the expansion about the centre matters.
  for (Unit& u : ms.mutable_units())
    for (State& s : u.states) s.means.array() += 50.0;
  const Eigen::MatrixXd f = testing::random_frames(2, 6, rng).array() + 50.0;
  EmissionTable table(ms);
  std::vector<int> all;
  for (int s = 0; s < ms.num_states(); ++s) all.push_back(s);
  Eigen::MatrixXd g, ll;
  table.compute(f, all, g, ll);
  Eigen::VectorXd one, scratch;
  for (int t = 0; t < 6; ++t) {
    table.compute_frame(f.col(t), one, scratch);
    for (int s = 0; s < ms.num_states(); ++s) {
      const double want = testing::direct_log_b(ms.state(s), f.col(t));
      EXPECT_NEAR(ll(s, t), want, 1e-9 * std::abs(want) + 1e-10);
      EXPECT_NEAR(one(s), want, 1e-9 * std::abs(want) + 1e-10);
    }
  }
}

TEST(Forward, EqualsBruteForceEnumeration) {
  std::mt19937_64 rng(11);
  const ModelSet ms = tiny_set(rng);
  const std::vector<std::vector<int>> sequences = {{0}, {2}, {0, 1, 2}, {1, 2}, {2, 1, 0, 1}, {1}};
  for (const auto& units : sequences) {
    for (int t_len = 1; t_len <= 6; ++t_len) {
      const Eigen::MatrixXd f = testing::random_frames(2, t_len, rng);
      const Chain c(ms, units);
      const Eigen::MatrixXd ll = densities(ms, c, f);
      const auto brute = brute_force(ms, units, f);
      Lattice beta;
      const double fw = forward(c, ll, nullptr);
      const double bw = backward(c, ll, beta);
      if (brute.paths == 0) {
        EXPECT_TRUE(is_log_zero(fw)) << "T=" << t_len;
        EXPECT_TRUE(is_log_zero(bw));
        continue;
      }
      const double want = std::log(brute.total);
      EXPECT_NEAR(fw, want, 1e-9) << "units " << units.size() << " T=" << t_len;
      EXPECT_NEAR(bw, want, 1e-9) << "units " << units.size() << " T=" << t_len;
    }
  }
}

TEST(Viterbi, EqualsExhaustiveSearch) {
  std::mt19937_64 rng(13);
  const ModelSet ms = tiny_set(rng);
  int checked = 0;
  for (const auto& units : std::vector<std::vector<int>>{{0, 1, 2}, {2, 1, 0}, {0}}) {
    for (int t_len = 2; t_len <= 7; ++t_len) {
      const Eigen::MatrixXd f = testing::random_frames(2, t_len, rng);
      const Chain c(ms, units);
      const auto brute = brute_force(ms, units, f);
      const ViterbiPath v = viterbi(c, densities(ms, c, f));
      if (brute.paths == 0) {
        EXPECT_TRUE(v.nodes.empty());
        continue;
      }
      ASSERT_EQ(v.nodes.size(), static_cast<size_t>(t_len));
      EXPECT_NEAR(v.log_likelihood, brute.best, 1e-9);
      std::vector<int> states;
      for (int n : v.nodes) states.push_back(c.emission_states()[c.nodes()[n].row]);
      EXPECT_EQ(states, brute.best_states);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

TEST(Backward, BeamPruningKeepsTheLikelihoodClose) {
  std::mt19937_64 rng(17);
  const ModelSet ms = tiny_set(rng);
  const Chain c(ms, {0, 1, 2, 1, 0});
  const Eigen::MatrixXd f = testing::random_frames(2, 40, rng);
  const Eigen::MatrixXd ll = densities(ms, c, f);
  Lattice beta, pruned;
  const double exact = backward(c, ll, beta);
  const double approx = backward(c, ll, pruned, 30.0);
  EXPECT_NEAR(approx, exact, 1e-6);
  // Forward restricted to the pruned lattice is a lower bound close to the exact value.
  const double fw = forward(c, ll, nullptr, &pruned);
  EXPECT_LE(fw, exact + 1e-9);
  EXPECT_NEAR(fw, exact, 1e-3);
}

TEST(Align, SegmentsCoverTheFramesInOrder) {
  // Two well separated one-dimensional units: frames 0-3 near -5, frames 4-8 near +5.
  ModelSet ms(1);
  ms.add_unit("L", Topology{.num_states = 2});
  ms.add_unit("sp", Topology{.num_states = 1, .tee = 0.5});
  ms.add_unit("R", Topology{.num_states = 2});
  for (State& s : ms.mutable_units()[0].states) s.means(0, 0) = -5;
  for (State& s : ms.mutable_units()[2].states) s.means(0, 0) = 5;
  ms.mutable_units()[1].states[0].means(0, 0) = 100;  // sp is never worth a frame
  ASSERT_TRUE(ms.add_word("LEFT", {"L", "sp"}).ok());
  ASSERT_TRUE(ms.add_word("RIGHT", {"R"}).ok());
  Eigen::MatrixXd f(1, 9);
  f << -5.1, -4.9, -5.0, -5.2, 4.8, 5.1, 5.0, 4.9, 5.3;
  std::vector<int> wop;
  auto units = units_of_words(ms, {"LEFT", "RIGHT"}, &wop);
  ASSERT_TRUE(units.ok());
  EXPECT_EQ(wop, (std::vector<int>{0, 0, 1}));
  const Chain c(ms, *units);
  const Alignment al = align(c, densities(ms, c, f), wop);
  ASSERT_EQ(al.units.size(), 3u);
  EXPECT_EQ(al.units[0].start, 0);
  EXPECT_EQ(al.units[0].end, 3);
  EXPECT_EQ(al.units[1].end, al.units[1].start - 1);  // the tee passed without a frame
  EXPECT_EQ(al.units[2].start, 4);
  EXPECT_EQ(al.units[2].end, 8);
  ASSERT_EQ(al.words.size(), 2u);
  EXPECT_EQ(al.words[0].start, 0);
  EXPECT_EQ(al.words[0].end, 3);
  EXPECT_EQ(al.words[1].start, 4);
  EXPECT_EQ(al.words[1].end, 8);
  EXPECT_NEAR(al.words[0].score + al.words[1].score, al.log_likelihood, 1e-9);
  const auto unknown = units_of_words(ms, {"LEFT", "JUMP"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().message(), "label 'JUMP' is not a word of the model set");
}

}  // namespace
}  // namespace pbi::hmm
