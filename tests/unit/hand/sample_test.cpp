#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hand/sample.hpp"

namespace pbi::hand {
namespace {

HandSample good(std::int64_t stamp)
{
    HandSample s;
    s.side = Side::kLeft;
    s.seq = 12;
    s.stamp_ns = stamp;
    return s;
}

constexpr std::int64_t kNow = 1'000'000'000'000;

TEST(SampleValidator, PassesAGoodSampleAndCountsIt)
{
    SampleValidator v;
    EXPECT_EQ(v.check(good(kNow), kNow), "");
    EXPECT_EQ(v.counters().accepted, 1);
}

TEST(SampleValidator, DropsNanNamingTheJoint)
{
    SampleValidator v;
    HandSample s = good(kNow);
    s.angles[kIndexPip] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(v.check(s, kNow), "left hand seq 12: joint index_pip is nan");
    EXPECT_EQ(v.counters().non_finite, 1);
}

TEST(SampleValidator, DropsAnAngleOutOfRange)
{
    SampleValidator v;
    HandSample s = good(kNow);
    s.angles[kWristYaw] = 1.5;
    EXPECT_EQ(v.check(s, kNow), "left hand seq 12: joint wrist_yaw = 1.5 rad outside [-1, 1]");
    EXPECT_EQ(v.counters().out_of_range, 1);
}

TEST(SampleValidator, DropsABrokenOrientation)
{
    SampleValidator v;
    HandSample s = good(kNow);
    s.wrist.linear() *= 2.0;
    EXPECT_NE(v.check(s, kNow).find("not a rotation"), std::string::npos);
}

TEST(SampleValidator, DropsStaleAndRepeatedStamps)
{
    SampleValidator v;
    EXPECT_NE(v.check(good(kNow - 600'000'000), kNow).find("stale time stamp"), std::string::npos);
    EXPECT_NE(v.check(good(kNow + 300'000'000), kNow).find("stale time stamp"), std::string::npos);
    EXPECT_EQ(v.check(good(kNow), kNow), "");
    EXPECT_NE(v.check(good(kNow), kNow).find("previous " + std::to_string(kNow)), std::string::npos);
    // The other hand has its own order.
    HandSample r = good(kNow);
    r.side = Side::kRight;
    EXPECT_EQ(v.check(r, kNow), "");
    EXPECT_EQ(v.counters().stale, 3);
    EXPECT_EQ(v.counters().dropped(), 3);
}

}  // namespace
}  // namespace pbi::hand
