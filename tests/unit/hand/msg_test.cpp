#include <gtest/gtest.h>

#include "hand/msg.hpp"

namespace pbi::hand {
namespace {

HandSample sample()
{
    HandSample s;
    s.side = Side::kLeft;
    s.user_id = "ann";
    s.stamp_ns = 123456789;
    s.seq = 7;
    for (int j = 0; j < kNumJoints; ++j) s.angles[j] = 0.01 * j;
    s.wrist.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    s.wrist.translation() = Eigen::Vector3d(1, -2, 1.2);
    return s;
}

TEST(Msg, GloveSampleRoundTrip)
{
    const HandSample s = sample();
    const msg::GloveSample m = to_msg(s);
    EXPECT_EQ(m.hand(), msg::HAND_LEFT);
    auto back = from_msg(m);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->angles, s.angles);
    EXPECT_TRUE(back->wrist.isApprox(s.wrist, 1e-12));
    EXPECT_EQ(back->seq, 7u);
    msg::GloveSample both = m;
    both.hand(msg::HAND_BOTH);
    EXPECT_EQ(from_msg(both).error().message(), "GloveSample field 'hand': 2 is not HAND_LEFT or HAND_RIGHT");
}

}  // namespace
}  // namespace pbi::hand
