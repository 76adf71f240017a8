// `pbi model train --ts` and `pbi model evaluate --ts` on a synthetic UEA .ts dataset.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include "hmm/io.hpp"
#include "hmm/synth.hpp"
#include "hmm/uea_ts.hpp"
#include "model_verbs_run.hpp"

namespace {

namespace fs = std::filesystem;
using namespace pbi::hmm;

using pbi::cli::testing::run;

// Classes "1.0", "2.0", "3.0" drawn from random 3-state models, offset so that the sample
// mean differs (norm=centre would remove that) but the shape carries the class too.
TsDataset synthetic(int per_class, unsigned long long seed) {
  std::mt19937_64 model_rng(11), rng(seed);
  const ModelSet truth = random_model_set(6, 3, Topology{.num_states = 3, .self_loop = 0.7}, 1.0, model_rng);
  TsDataset d;
  d.problem_name = "Synthetic";
  d.dimensions = 6;
  d.class_labels = {"1.0", "2.0", "3.0"};
  for (int i = 0; i < per_class; ++i) {
    for (int c = 0; c < 3; ++c) {
      d.series.push_back(sample(truth, {numbered("u", c)}, rng).sentence.frames);
      d.labels.push_back(d.class_labels[static_cast<size_t>(c)]);
    }
  }
  return d;
}

double accuracy_of(const std::string& out) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(out, m, std::regex("accuracy ([0-9.]+) \\("))) << out;
  return m.size() > 1 ? std::stod(m[1]) : -1;
}

TEST(ModelVerbsTs, TrainAndEvaluateFromTsFiles) {
  const fs::path d = fs::temp_directory_path() / ("pbi_model_ts_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string tr = (d / "S_TRAIN.ts").string(), te = (d / "S_TEST.ts").string(), m = (d / "m.pbhmm").string();
  ASSERT_TRUE(write_ts(synthetic(20, 1), tr).ok());
  ASSERT_TRUE(write_ts(synthetic(20, 2), te).ok());
  ASSERT_EQ(run({"model", "train", "--ts", tr, "--out", m, "--states", "3", "--iterations", "5", "--features",
                 "pos+d1,norm=none", "--threads", "1"}), 0);
  ASSERT_TRUE(fs::exists(m));
  const std::string hyp = (d / "hyp.txt").string();
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run({"model", "evaluate", "--model", m, "--ts", te, "--out", hyp}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_GT(accuracy_of(out), 0.9) << out;
  EXPECT_NE(out.find("Confusion"), std::string::npos) << out;
  // One hypothesis per sample, named file:line.
  std::ifstream h(hyp);
  std::string first;
  std::getline(h, first);
  EXPECT_EQ(first.rfind(te + ":", 0), 0u) << first;
  int lines = 1;
  for (std::string l; std::getline(h, l);) ++lines;
  EXPECT_EQ(lines, 60);

  // The features are saved in the model: evaluate needs no --features and applies them.
  const auto models = load_models(m);
  ASSERT_TRUE(models.ok());
  EXPECT_EQ(models->front_end(), "pos+d1,norm=none,w=2");
  EXPECT_EQ(models->dim(), 12);

  // A bad .ts file: one line naming file:line and the value.
  { std::ofstream(d / "bad.ts") << "@classLabel true 1.0\n@data\n1,2:3,x:1.0\n"; }
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"model", "train", "--ts", (d / "bad.ts").string(), "--out", m}), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "pbi model train: " + (d / "bad.ts").string() + ":3: dimension 2 value 2 'x' is not a number\n");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"model", "evaluate", "--model", m, "--ts", (d / "bad.ts").string()}), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "pbi model evaluate: " + (d / "bad.ts").string() + ":3: dimension 2 value 2 'x' is not a number\n");
  // Mixing the two input kinds is refused.
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"model", "train", "--ts", tr, "--data", d.string(), "--out", m}), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "pbi model train: --ts replaces --data, --manifest and --dict\n");
  // A manifest corpus: each file must hold one labelled example.
  const std::string g = (d / "gen").string();
  ASSERT_EQ(run({"model", "generate", "--out", g, "--sentences", "3", "--dim", "2", "--seed", "1"}), 0);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"model", "evaluate", "--model", m, "--data", g, "--manifest", g + "/manifest.txt"}), 1);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("isolated evaluation needs one label per file, found"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  fs::remove_all(d);
}

}  // namespace
