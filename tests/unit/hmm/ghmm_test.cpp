// Cross-check against GHMM: same continuous models and data, same log likelihood and Viterbi
// path (see ghmm_bridge.hpp for the mapping of our exit state onto GHMM's free end).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ghmm_bridge.hpp"
#include "hmm/chain.hpp"
#include "hmm/emission.hpp"
#include "hmm/synth.hpp"
#include "hmm/train.hpp"
#include "test_util.hpp"

namespace pbi::hmm {
namespace {

// One unit, 4 states, 2 mixtures, 3 dimensions, every state leaving with probability c.
ModelSet ghmm_compatible(double c, std::mt19937_64& rng) {
  ModelSet ms(3);
  Unit u;
  u.name = "g";
  const int n = 4;
  u.trans = Eigen::MatrixXd::Zero(n + 2, n + 2);
  u.trans(0, 1) = 0.6; u.trans(0, 2) = 0.3; u.trans(0, 3) = 0.1;
  const double inner[4][4] = {{0.5, 0.4, 0.1, 0}, {0, 0.6, 0.3, 0.1}, {0, 0.2, 0.5, 0.3}, {0.1, 0, 0, 0.9}};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) u.trans(i + 1, j + 1) = inner[i][j] * (1 - c);
    u.trans(i + 1, n + 1) = c;
  }
  for (int s = 0; s < n; ++s) {
    State st;
    st.weights = Eigen::VectorXd::Constant(2, 0.5);
    st.means = Eigen::MatrixXd::Zero(3, 2);
    st.vars = Eigen::MatrixXd::Ones(3, 2);
    u.states.push_back(st);
  }
  ms.add_unit(std::move(u));
  testing::randomise(ms, rng, 2.0);
  ms.add_unit_words();
  return ms;
}

TEST(Ghmm, SameLogLikelihoodAndViterbiPath) {
  std::mt19937_64 rng(101);
  const double c = 0.05;
  const ModelSet ms = ghmm_compatible(c, rng);
  ASSERT_TRUE(ms.validate().ok()) << ms.validate().error().message();
  testing::GhmmModel gh(ms, 0);
  const EmissionTable table(ms);
  int compared = 0;
  for (int k = 0; k < 20; ++k) {
    const Sample s = sample(ms, {"g"}, rng);
    const Eigen::MatrixXd& f = s.sentence.frames;
    const int t_len = static_cast<int>(f.cols());
    if (t_len < 2) continue;
    const Chain chain(ms, {0});
    Eigen::MatrixXd g, ll;
    table.compute(f, chain.emission_states(), g, ll);
    const double ours = forward(chain, ll, nullptr);
    double theirs = 0;
    ASSERT_TRUE(gh.log_likelihood(f, theirs)) << "GHMM forward failed, T=" << t_len;
    const double offset = (t_len - 1) * std::log(1 - c) + std::log(c);
    EXPECT_NEAR(ours, theirs + offset, 1e-8 * std::abs(ours)) << "T=" << t_len;

    const ViterbiPath v = viterbi(chain, ll);
    double their_best = 0;
    const std::vector<int> path = gh.viterbi(f, their_best);
    ASSERT_EQ(path.size(), static_cast<size_t>(t_len));
    std::vector<int> ours_path;
    for (int n : v.nodes) ours_path.push_back(chain.nodes()[n].local - 1);
    EXPECT_EQ(ours_path, path) << "T=" << t_len;
    EXPECT_NEAR(v.log_likelihood, their_best + offset, 1e-8 * std::abs(v.log_likelihood));
    ++compared;
  }
  EXPECT_GE(compared, 15);
}

TEST(Ghmm, BaumWelchStartsFromTheSameLikelihood) {
  // GHMM's Baum-Welch reports the total log likelihood of the sequences under the model it
  // starts from; ours reports the same (before its update), up to the exit-state offset.
  std::mt19937_64 rng(103);
  const double c = 0.05;
  const ModelSet ms = ghmm_compatible(c, rng);
  std::vector<Sentence> data;
  std::vector<Eigen::MatrixXd> seqs;
  double offset = 0;
  while (data.size() < 12) {
    Sample s = sample(ms, {"g"}, rng);
    if (s.sentence.frames.cols() < 3) continue;
    offset += (s.sentence.frames.cols() - 1) * std::log(1 - c) + std::log(c);
    seqs.push_back(s.sentence.frames);
    s.sentence.name = numbered("g", static_cast<long>(data.size()));
    data.push_back(std::move(s.sentence));
  }
  testing::GhmmModel gh(ms, 0);
  const double theirs = gh.baum_welch(seqs, 1);
  ModelSet ours = ms;
  TrainOptions o;
  o.threads = 1;
  auto rep = embedded_iteration(ours, data, o);
  ASSERT_TRUE(rep.ok());
  EXPECT_NEAR(rep->log_likelihood, theirs + offset, 1e-6 * std::abs(theirs));
}

}  // namespace
}  // namespace pbi::hmm
