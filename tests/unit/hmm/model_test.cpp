#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hmm/model.hpp"

namespace pbi::hmm {
namespace {

TEST(LogAdd, MatchesDirectComputation) {
  EXPECT_NEAR(log_add(std::log(0.25), std::log(0.5)), std::log(0.75), 1e-15);
  EXPECT_DOUBLE_EQ(log_add(kLogZero, -3.0), -3.0);
  EXPECT_DOUBLE_EQ(log_add(-3.0, kLogZero), -3.0);
  EXPECT_NEAR(log_add(-1000.0, -1000.0), -1000.0 + std::log(2.0), 1e-12);
}

TEST(Topology, LeftRightWithSkipAndTee) {
  ModelSet ms(2);
  const int u = ms.add_unit("wvf1", Topology{.num_states = 3, .self_loop = 0.5, .skip = 0.2, .tee = 0.1});
  const Eigen::MatrixXd& a = ms.units()[u].trans;
  // Hand-written expectation.
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(5, 5);
  e(0, 1) = 0.9; e(0, 4) = 0.1;
  e(1, 1) = 0.5; e(1, 2) = 0.3; e(1, 3) = 0.2;
  e(2, 2) = 0.5; e(2, 3) = 0.3; e(2, 4) = 0.2;
  e(3, 3) = 0.5; e(3, 4) = 0.5;
  EXPECT_TRUE(a.isApprox(e, 1e-15)) << a;
  EXPECT_TRUE(ms.validate().ok());
}

TEST(ModelSet, GlobalNumbering) {
  ModelSet ms(1);
  ms.add_unit("a", Topology{.num_states = 2, .num_mixtures = 3});
  ms.add_unit("b", Topology{.num_states = 3, .num_mixtures = 1});
  EXPECT_EQ(ms.num_states(), 5);
  EXPECT_EQ(ms.num_gaussians(), 2 * 3 + 3);
  EXPECT_EQ(ms.state_index(1, 0), 2);
  EXPECT_EQ(ms.gaussian_index(1, 2, 0), 8);
  EXPECT_EQ(ms.gaussian_index(0, 1, 2), 5);
}

TEST(ModelSet, ValidateNamesTheBadField) {
  ModelSet ms(2);
  const int u = ms.add_unit("gpw", Topology{.num_states = 2});
  ms.mutable_units()[u].states[1].vars(1, 0) = -0.5;
  Status st = ms.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), "unit 'gpw' state 2 mixture 1: variance[1] = -0.5 must be finite and > 0");

  ms.mutable_units()[u].states[1].vars(1, 0) = 1.0;
  ms.mutable_units()[u].states[0].means(0, 0) = std::numeric_limits<double>::quiet_NaN();
  st = ms.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), "unit 'gpw' state 1 mixture 1: mean[0] = nan is not finite");

  ms.mutable_units()[u].states[0].means(0, 0) = 0.0;
  ms.mutable_units()[u].trans(1, 1) = 0.7;
  st = ms.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), "unit 'gpw': transition row 1 sums to 1.1, expected 1");
}

TEST(ModelSet, WordsReferToUnits) {
  ModelSet ms(1);
  ms.add_unit("wvf1", Topology{});
  ms.add_unit("wvf2", Topology{});
  EXPECT_TRUE(ms.add_word("WVF", {"wvf1", "wvf2"}).ok());
  Status st = ms.add_word("TNO", {"tno1"});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), "word 'TNO' uses unknown unit 'tno1'");
  EXPECT_EQ(ms.find_word("WVF"), 0);
  EXPECT_EQ(ms.words()[0].units, (std::vector<int>{0, 1}));
}

TEST(ModelSet, BadTopologyThrowsAtConfiguration) {
  ModelSet ms(1);
  EXPECT_THROW(ms.add_unit("x", Topology{.num_states = 0}), std::invalid_argument);
  EXPECT_THROW(ms.add_unit("y", Topology{.self_loop = 0.7, .skip = 0.4}), std::invalid_argument);
  ms.add_unit("z", Topology{});
  EXPECT_THROW(ms.add_unit("z", Topology{}), std::invalid_argument);
}

}  // namespace
}  // namespace pbi::hmm
