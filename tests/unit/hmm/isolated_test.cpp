// Isolated-class training and classification on data sampled from known models, and the
// front-end spec surviving a model file.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "hmm/io.hpp"
#include "hmm/isolated.hpp"
#include "hmm/synth.hpp"

namespace pbi::hmm {
namespace {

std::vector<Sentence> draw(const ModelSet& truth, int per_class, std::mt19937_64& rng) {
  std::vector<Sentence> out;
  for (int i = 0; i < per_class; ++i) {
    for (const Word& w : truth.words()) {
      Sample s = sample(truth, {w.name}, rng);
      s.sentence.name = w.name + "#" + std::to_string(i);
      out.push_back(std::move(s.sentence));
    }
  }
  return out;
}

TEST(Isolated, LearnsSampledClassesAndPicksTheMostLikely) {
  std::mt19937_64 rng(3);
  ModelSet truth = random_model_set(4, 4, Topology{.num_states = 4, .self_loop = 0.7}, 0.8, rng);
  truth.add_unit_words();
  const auto train = draw(truth, 25, rng), test = draw(truth, 25, rng);
  IsolatedConfig c;
  c.topology.num_states = 4;
  c.mixtures = 2;
  c.iterations = 6;
  c.train.threads = 1;
  std::vector<IterationReport> reports;
  auto ms = train_classes(train, c, &reports);
  ASSERT_TRUE(ms.ok()) << ms.error().message();
  ASSERT_EQ(ms->words().size(), 4u);
  EXPECT_EQ(ms->words()[0].name, "u0");  // sorted label order
  EXPECT_EQ(reports.size(), 12u);        // 6 before and 6 after the split to 2 mixtures
  EXPECT_EQ(ms->state(0).num_mixtures(), 2);
  // Baum-Welch does not lower the training likelihood within a stage.
  for (size_t i = 1; i < 6; ++i) EXPECT_GE(reports[i].log_likelihood, reports[i - 1].log_likelihood - 1e-6);
  const IsolatedClassifier clf(*ms);
  const IsolatedClassifier oracle(truth);
  int hits = 0, oracle_hits = 0;
  for (const Sentence& s : test) {
    auto r = clf.classify(s.frames);
    ASSERT_TRUE(r.ok()) << r.error().message();
    hits += r->name == s.labels[0];
    oracle_hits += oracle.classify(s.frames)->name == s.labels[0];
    // The chosen word is the argmax, and its score is the forward likelihood of that chain.
    for (double l : r->log_likelihood) EXPECT_LE(l, r->log_likelihood[static_cast<size_t>(r->word)]);
  }
  // Trained models come close to the true models (the Bayes-optimal classifier here).
  EXPECT_GE(hits, oracle_hits - 5) << hits << " vs oracle " << oracle_hits;
  EXPECT_GT(hits, 90);
}

TEST(Isolated, BadInputIsAnError) {
  std::mt19937_64 rng(4);
  ModelSet truth = random_model_set(2, 2, Topology{.num_states = 2}, 1.0, rng);
  truth.add_unit_words();
  auto data = draw(truth, 3, rng);
  data[1].labels.push_back("u0");
  auto r = train_classes(data, IsolatedConfig{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message(), "u1#0: isolated training needs exactly one label per segment, found 2");
  const IsolatedClassifier clf(truth);
  EXPECT_EQ(clf.classify(Eigen::MatrixXd::Zero(3, 5), "x").error().message(), "x: 3 channels, the models 2");
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 5);
  nan(1, 2) = std::nan("");
  EXPECT_FALSE(clf.classify(nan, "x").ok());
  EXPECT_EQ(clf.classify(Eigen::MatrixXd::Zero(2, 0), "x").error().message(), "x: no frames");
}

TEST(Isolated, FrontEndIsSavedWithTheModels) {
  std::mt19937_64 rng(5);
  ModelSet ms = random_model_set(3, 2, Topology{.num_states = 2}, 1.0, rng);
  ms.set_front_end("pos+rel+d1,norm=centre,w=2");
  const std::string path = (std::filesystem::temp_directory_path() / ("pbi_fe_" + std::to_string(::getpid()))).string();
  ASSERT_TRUE(save_models(ms, path).ok());
  auto back = load_models(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(back->front_end(), "pos+rel+d1,norm=centre,w=2");
  // Files without it (all earlier ones) read as raw frames.
  ms.set_front_end("");
  EXPECT_EQ(parse_models(serialize_models(ms), "m")->front_end(), "");
}

}  // namespace
}  // namespace pbi::hmm
