#include <gtest/gtest.h>

#include <random>

#include "hmm/chain.hpp"
#include "hmm/emission.hpp"
#include "hmm/io.hpp"
#include "hmm/mllr.hpp"
#include "hmm/synth.hpp"

namespace pbi::hmm {
namespace {

// Generates sentences from `models` transformed by mu' = A mu + b and var' = h var.
std::vector<Sentence> shifted_data(const ModelSet& base, const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                   const Eigen::VectorXd& h, int n, std::mt19937_64& rng) {
  ModelSet user = base;
  for (int s = 0; s < user.num_states(); ++s) {
    State& st = user.mutable_state(s);
    for (int m = 0; m < st.num_mixtures(); ++m) {
      st.means.col(m) = a * st.means.col(m) + b;
      st.vars.col(m) = st.vars.col(m).cwiseProduct(h);
    }
  }
  std::vector<Sentence> out;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(base.words().size()) - 1);
  for (int i = 0; i < n; ++i) {
    std::vector<std::string> labels;
    for (int k = 0; k < 3; ++k) labels.push_back(base.words()[pick(rng)].name);
    Sample s = sample(user, labels, rng);
    s.sentence.name = numbered("adapt", i);
    out.push_back(std::move(s.sentence));
  }
  return out;
}

double total_log_likelihood(const ModelSet& ms, const std::vector<Sentence>& data) {
  const EmissionTable table(ms);
  double total = 0;
  for (const auto& s : data) {
    const Chain c(ms, *units_of_words(ms, s.labels));
    Eigen::MatrixXd g, ll;
    table.compute(s.frames, c.emission_states(), g, ll);
    total += forward(c, ll, nullptr);
  }
  return total;
}

TEST(Mllr, RecoversAKnownAffineTransformAndRaisesLikelihood) {
  std::mt19937_64 rng(61);
  const ModelSet base = random_model_set(3, 6, Topology{.num_states = 3}, 3.0, rng);
  Eigen::Matrix3d a;
  a << 1.1, 0.1, 0.0, -0.05, 0.9, 0.1, 0.0, 0.2, 1.0;
  const Eigen::Vector3d b(1.5, -1.0, 0.5);
  const Eigen::Vector3d h(1.5, 1.0, 0.7);
  const auto adapt = shifted_data(base, a, b, h, 150, rng);
  const auto test = shifted_data(base, a, b, h, 30, rng);
  MllrAdapter ad(base, MllrOptions{.max_classes = 1});
  // Alignments under the base are poor for shifted data; a second pass aligned with the
  // adapted models sharpens them.
  for (int pass = 0; pass < 2; ++pass) {
    ad.restart();
    for (const auto& s : adapt) ASSERT_TRUE(ad.add(s).ok());
    ad.update();
  }
  MllrTransform t = ad.estimate();
  ASSERT_EQ(t.classes.size(), 1u);
  Eigen::MatrixXd want(3, 4);
  want.col(0) = b;
  want.rightCols(3) = a;
  EXPECT_LT((t.classes[0].w - want).cwiseAbs().maxCoeff(), 0.08) << t.classes[0].w;
  EXPECT_LT((t.classes[0].h - h).cwiseAbs().maxCoeff(), 0.12) << t.classes[0].h.transpose();
  auto adapted = apply(base, t);
  ASSERT_TRUE(adapted.ok());
  EXPECT_GT(total_log_likelihood(*adapted, test), total_log_likelihood(base, test) + 100.0);
  // Transform files carry the base signature.
  auto back = parse_transform(serialize_transform(t), "t");
  ASSERT_TRUE(back.ok());
  const ModelSet other = random_model_set(3, 5, Topology{.num_states = 3}, 3.0, rng);
  auto mismatch = apply(other, *back);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.error().message().find("adapt again from these models"), std::string::npos);
}

TEST(Mllr, RegressionClassesFitTwoDifferentShifts) {
  std::mt19937_64 rng(67);
  // Units 0-2 live left (x ~ -10), units 3-5 right (x ~ +10). The user moves the left ones
  // by +3 in x and mirrors the right ones in y: no single affine map does both.
  ModelSet base = random_model_set(2, 6, Topology{.num_states = 2}, 1.5, rng);
  for (int s = 0; s < base.num_states(); ++s) base.mutable_state(s).means(0, 0) += s < 6 ? -10 : 10;
  ModelSet user = base;
  for (int s = 0; s < user.num_states(); ++s) {
    if (s < 6) user.mutable_state(s).means(0, 0) += 3;
    else user.mutable_state(s).means(1, 0) *= -1;
  }
  std::vector<Sentence> data;
  for (int i = 0; i < 120; ++i) {
    Sample s = sample(user, {base.words()[i % 6].name, base.words()[(i * 7 + 1) % 6].name}, rng);
    data.push_back(std::move(s.sentence));
  }
  MllrAdapter one(base, MllrOptions{.max_classes = 1, .adapt_variances = false});
  MllrAdapter two(base, MllrOptions{.max_classes = 2, .adapt_variances = false});
  for (int pass = 0; pass < 5; ++pass) {
    one.restart();
    two.restart();
    for (const auto& s : data) {
      ASSERT_TRUE(one.add(s).ok());
      ASSERT_TRUE(two.add(s).ok());
    }
    one.update();
    two.update();
  }
  EXPECT_EQ(two.num_tree_leaves(), 2);
  const MllrTransform t2 = two.estimate();
  ASSERT_EQ(t2.classes.size(), 2u);
  const double l1 = total_log_likelihood(*apply(base, one.estimate()), data);
  const double l2 = total_log_likelihood(*apply(base, t2), data);
  EXPECT_GT(l2, l1 + 50);
  const auto& left = t2.classes[t2.gaussian_class[0]];
  const auto& right = t2.classes[t2.gaussian_class[base.num_gaussians() - 1]];
  EXPECT_NE(&left, &right);
  // The adapted means land on the user's means (the parameters themselves are poorly
  // conditioned: each class's means sit in a small patch far from the origin).
  const ModelSet adapted = *apply(base, t2);
  for (int s = 0; s < base.num_states(); ++s) {
    EXPECT_LT((adapted.state(s).means - user.state(s).means).norm(), 0.4)
        << "state " << s << ": " << adapted.state(s).means.transpose() << " vs " << user.state(s).means.transpose();
  }

  // Too little data for two classes: both leaves fall back to the root transform.
  MllrAdapter few(base, MllrOptions{.max_classes = 2, .min_occupancy = 1e9});
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(few.add(data[i]).ok());
  const MllrTransform tf = few.estimate();
  ASSERT_EQ(tf.classes.size(), 1u);
  EXPECT_TRUE(tf.classes[0].w.rightCols(2).isIdentity());
}

TEST(Mllr, UnsupervisedAndIncrementalAdaptation) {
  std::mt19937_64 rng(71);
  const ModelSet base = random_model_set(3, 4, Topology{.num_states = 3}, 4.0, rng);
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d b(0.8, 0.8, -0.8);
  const auto data = shifted_data(base, a, b, Eigen::Vector3d::Ones(), 40, rng);
  auto net = Network::word_loop(base);
  ASSERT_TRUE(net.ok());
  MllrAdapter ad(base);
  double before = total_log_likelihood(ad.adapted(), data);
  for (size_t i = 0; i < data.size(); ++i) {
    auto words = ad.add_unsupervised(data[i].frames, *net);
    ASSERT_TRUE(words.ok()) << words.error().message();
    if (i % 10 == 9) ad.update();  // incremental, while recognising
  }
  const double after = total_log_likelihood(ad.adapted(), data);
  EXPECT_GT(after, before + 50);
  const MllrTransform t = ad.estimate();
  EXPECT_LT((t.classes[0].w.col(0) - b).cwiseAbs().maxCoeff(), 0.2) << t.classes[0].w;
  Sentence bad{"bad", Eigen::MatrixXd::Zero(3, 2), {"u0", "u1", "u2"}};
  Status st = ad.add(bad);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), "bad: 2 frames cannot pass through its 3 labels; not used for adaptation");
}

}  // namespace
}  // namespace pbi::hmm
