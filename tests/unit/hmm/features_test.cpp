// Per-sample features checked against hand computation, and the spec strings.
#include <gtest/gtest.h>

#include "hmm/features.hpp"

namespace pbi::hmm {
namespace {

TEST(HmmFeatures, DeltasFollowHtksRegressionFormulaWithRepeatedEdges) {
  Eigen::MatrixXd x(1, 5);
  x << 0, 1, 4, 9, 16;
  // window 1: d_t = (x_{t+1} - x_{t-1}) / 2, edges repeated.
  const Eigen::MatrixXd d1 = deltas(x, 1);
  Eigen::MatrixXd e1(1, 5);
  e1 << 0.5, 2, 4, 6, 3.5;
  EXPECT_TRUE(d1.isApprox(e1, 1e-12)) << d1;
  // window 2 at t = 2: (1 (9 - 1) + 2 (16 - 0)) / (2 (1 + 4)) = 4.
  EXPECT_NEAR(deltas(x, 2)(0, 2), 4.0, 1e-12);
  // t = 0: (1 (1 - 0) + 2 (4 - 0)) / 10 = 0.9.
  EXPECT_NEAR(deltas(x, 2)(0, 0), 0.9, 1e-12);
}

TEST(HmmFeatures, NormalisationAndRelativePoints) {
  // Two 3-D points over 2 frames.
  Eigen::MatrixXd x(6, 2);
  x << 1, 3,   // p0.x
       2, 2,   // p0.y
       0, 4,   // p0.z
       5, 5,   // p1.x
       0, 2,   // p1.y
       1, 1;   // p1.z
  FeatureOptions o = parse_features("pos+rel,norm=centre").value();
  ASSERT_EQ(o.output_dim(6), 9);
  const Eigen::MatrixXd f = make_features(x, o);
  ASSERT_EQ(f.rows(), 9);
  Eigen::MatrixXd expect(9, 2);
  expect << -1, 1,  0, 0,  -2, 2,  0, 0,  -1, 1,  0, 0,   // centred positions
            1, -1,  -1, 1,  2, -2;                        // (p1 - p0), centred
  EXPECT_TRUE(f.isApprox(expect, 1e-12)) << f;
  // z: a channel of +-1 stays, a constant channel stays 0.
  const Eigen::MatrixXd z = make_features(x, parse_features("pos,norm=z").value());
  EXPECT_NEAR(z(0, 0), -1, 1e-12);
  EXPECT_NEAR(z(2, 1), 1, 1e-12);
  EXPECT_EQ(z(1, 0), 0);
  // With deltas: positions, relative, then deltas of both.
  o = parse_features("pos+rel+d1,w=1").value();
  ASSERT_EQ(o.output_dim(6), 18);
  const Eigen::MatrixXd g = make_features(x, o);
  EXPECT_NEAR(g(9, 0), 1.0, 1e-12);       // d(p0.x) = (3 - 1) / 2
  EXPECT_NEAR(g(17, 0), -2.0, 1e-12);     // p1.z - p0.z is 1, -3: d = (-3 - 1) / 2
}

TEST(HmmFeatures, SpecsRoundTripAndBadSpecsAreNamed) {
  for (const char* s : {"pos,norm=none", "pos+d1,norm=centre,w=2", "pos+rel+d1+d2,norm=z,w=3", "d1,norm=none,w=2",
                        "rel+d1,norm=centre,w=2,ds=0.5"}) {
    auto o = parse_features(s);
    ASSERT_TRUE(o.ok()) << s << ": " << o.error().message();
    EXPECT_EQ(to_string(*o), s);
  }
  EXPECT_EQ(to_string(parse_features("").value()), "pos,norm=none");
  EXPECT_EQ(parse_features("pos+d3").error().message(), "features 'pos+d3': unknown stream 'd3'; expected pos, rel, d1 or d2");
  EXPECT_EQ(parse_features("norm=l2").error().message(), "features 'norm=l2': norm='l2'; expected none, centre or z");
  EXPECT_EQ(parse_features("d1,w=0").error().message(), "features 'd1,w=0': w='0'; expected a window of 1 to 20 frames");
  EXPECT_EQ(parse_features("pos,x=1").error().message(), "features 'pos,x=1': unknown key 'x'; expected norm, w or ds");
}

}  // namespace
}  // namespace pbi::hmm
