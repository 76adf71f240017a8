// End to end through the `pbi model` verbs: generate a dataset, train, recognise, score,
// adapt to a shifted "new user", and score again.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "model_verbs_run.hpp"

namespace {

namespace fs = std::filesystem;

using pbi::cli::testing::run;

double accuracy(const std::string& report) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(report, m, std::regex("Acc=([0-9.-]+)"))) << report;
  return m.size() > 1 ? std::stod(m[1]) : -1;
}

std::string score(const std::string& ref, const std::string& hyp) {
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(run({"model", "score", "--ref", ref, "--hyp", hyp}), 0);
  return ::testing::internal::GetCapturedStdout();
}

TEST(ModelVerbs, TrainAdaptRecogniseScoreEndToEnd) {
  const fs::path d = fs::temp_directory_path() / ("pbi_model_verbs_" + std::to_string(::getpid()));
  fs::remove_all(d);
  const std::string tr = (d / "train").string(), us = (d / "user").string(), te = (d / "test").string();
  ASSERT_EQ(run({"model", "generate", "--out", tr, "--sentences", "80", "--dim", "6", "--seed", "1"}), 0);
  ASSERT_EQ(run({"model", "generate", "--out", us, "--sentences", "25", "--dim", "6", "--seed", "2", "--shift", "1.5"}), 0);
  ASSERT_EQ(run({"model", "generate", "--out", te, "--sentences", "40", "--dim", "6", "--seed", "3", "--shift", "1.5"}), 0);
  const std::string model = (d / "m.pbhmm").string(), xform = (d / "u.pbx").string();
  ASSERT_EQ(run({"model", "train", "--data", tr, "--manifest", tr + "/manifest.txt", "--dict", tr + "/dict.txt",
                 "--out", model, "--mixtures", "2", "--iterations", "4"}), 0);
  ASSERT_TRUE(fs::exists(model));
  // Trained on the training user: near perfect there.
  const std::string hyp0 = (d / "train_hyp.txt").string();
  ASSERT_EQ(run({"model", "recognise", "--model", model, "--data", tr, "--manifest", tr + "/manifest.txt", "--out", hyp0}), 0);
  EXPECT_GT(accuracy(score(tr + "/manifest.txt", hyp0)), 95.0);
  // The new user before and after adaptation.
  const std::string hyp1 = (d / "before.txt").string(), hyp2 = (d / "after.txt").string();
  ASSERT_EQ(run({"model", "recognise", "--model", model, "--data", te, "--manifest", te + "/manifest.txt", "--out", hyp1}), 0);
  ASSERT_EQ(run({"model", "adapt", "--model", model, "--data", us, "--manifest", us + "/manifest.txt", "--out", xform,
                 "--passes", "3"}), 0);
  ASSERT_EQ(run({"model", "recognise", "--model", model, "--transform", xform, "--data", te, "--manifest",
                 te + "/manifest.txt", "--out", hyp2}), 0);
  const double before = accuracy(score(te + "/manifest.txt", hyp1));
  const double after = accuracy(score(te + "/manifest.txt", hyp2));
  EXPECT_GT(after, before + 10) << "before " << before << " after " << after;
  EXPECT_GT(after, 90.0);

  // Errors are one line naming the file.
  { std::ofstream(d / "bad.pbhmm") << "garbage"; }
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"model", "recognise", "--model", (d / "bad.pbhmm").string(), "--data", te, "--manifest",
                 te + "/manifest.txt", "--out", hyp2}), 1);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "pbi model recognise: " + (d / "bad.pbhmm").string() +
                     ": not a PBI model file (bad or missing header); expected one written by 'pbi model'\n");
  fs::remove_all(d);
}

}  // namespace
