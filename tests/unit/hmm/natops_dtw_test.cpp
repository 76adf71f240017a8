// An independent check of the .ts reader and the NATOPS split: 1-NN DTW (dependent, full
// window, squared Euclidean frame distance) on the test split against the training split
// must give the published 0.883 (UEA bake-off; 159 of 180). Skipped without the data.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <vector>

#include "capability.hpp"
#include "hmm/uea_ts.hpp"

namespace pbi::hmm {
namespace {

// Full cost matrix, written for clarity (not the bench's two-row version).
double dtw_d(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::Index n = a.cols(), m = b.cols();
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n + 1, m + 1, std::numeric_limits<double>::infinity());
  c(0, 0) = 0;
  for (Eigen::Index i = 1; i <= n; ++i)
    for (Eigen::Index j = 1; j <= m; ++j)
      c(i, j) = (a.col(i - 1) - b.col(j - 1)).squaredNorm() + std::min({c(i - 1, j), c(i, j - 1), c(i - 1, j - 1)});
  return c(n, m);
}

TEST(NatopsCheck, OneNearestNeighbourDtwReproducesThePublished0883) {
  const std::string dir = PBI_NATOPS_DIR;
  PBI_REQUIRE_CAPABILITY(std::filesystem::exists(dir + "/NATOPS_TRAIN.ts")) << "no NATOPS data in " << dir;
  auto train = read_ts(dir + "/NATOPS_TRAIN.ts");
  auto test = read_ts(dir + "/NATOPS_TEST.ts");
  ASSERT_TRUE(train.ok() && test.ok());
  int hits = 0;
  for (size_t i = 0; i < test->size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    size_t arg = 0;
    for (size_t j = 0; j < train->size(); ++j) {
      const double d = dtw_d(test->series[i], train->series[j]);
      if (d < best) best = d, arg = j;
    }
    hits += train->labels[arg] == test->labels[i];
  }
  EXPECT_NEAR(static_cast<double>(hits) / 180.0, 0.883, 0.003) << hits << " of 180";
}

}  // namespace
}  // namespace pbi::hmm
