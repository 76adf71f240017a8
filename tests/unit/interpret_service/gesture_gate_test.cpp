// pbi-interpret's GestureGate: a token bucket per user, users beyond max_users sharing one,
// the drops counted and their log line at most once a second.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "interpret_service/gesture_gate.hpp"

namespace pbi::interpret_service {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(GestureGate, EachUserHasARateAndABurstAndTheRestShareOne)
{
    GestureGateConfig c;
    c.rate = 10;
    c.burst = 5;
    c.max_users = 2;
    GestureGate g(c);
    const auto t0 = Clock::now();
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(g.admit("flooder", t0)) << i;
    EXPECT_FALSE(g.admit("flooder", t0)) << "the burst is spent";
    EXPECT_TRUE(g.admit("person", t0)) << "another user has its own allowance";
    EXPECT_FALSE(g.admit("flooder", t0 + 50ms)) << "half a token back";
    EXPECT_TRUE(g.admit("flooder", t0 + 100ms)) << "10 a second: one token per 0.1 s";
    EXPECT_FALSE(g.admit("flooder", t0 + 100ms));
    // Users beyond max_users share one bucket.
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(g.admit(std::string("u").append(std::to_string(i)), t0)) << i;
    EXPECT_FALSE(g.admit("u5", t0)) << "the shared bucket is spent";
    EXPECT_EQ(g.users(), 3u);
    EXPECT_EQ(g.received(), 16u);
    EXPECT_EQ(g.dropped_rate(), 4u);
    g.lane_full();
    EXPECT_EQ(g.dropped(), 5u);
    EXPECT_TRUE(g.log_due(t0));
    EXPECT_FALSE(g.log_due(t0 + 10s)) << "no new drop";
    EXPECT_FALSE(g.admit("flooder", t0 + 100ms));
    EXPECT_FALSE(g.log_due(t0 + 500ms));
    EXPECT_TRUE(g.log_due(t0 + 1s));
    // 60 s later the bucket is full again, not beyond the burst.
    int admitted = 0;
    for (int i = 0; i < 20; ++i) admitted += g.admit("flooder", t0 + 60s) ? 1 : 0;
    EXPECT_EQ(admitted, 5);
}

}  // namespace
}  // namespace pbi::interpret_service
