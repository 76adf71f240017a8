// ControlClock: a tick per period from one period after the start; more than 50 periods
// behind, one tick and the next period counted from now.
#include <gtest/gtest.h>

#include "robot_service/control_clock.hpp"

namespace pbi::robot_service {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(ControlClock, TicksOncePerPeriodFromOnePeriodAfterTheStart)
{
    ControlClock clock(20 * kMs, 1000 * kMs);  // 50 Hz
    EXPECT_EQ(clock.next(), 1020 * kMs);
    EXPECT_EQ(clock.due(1010 * kMs).ticks, 0);
    EXPECT_EQ(clock.due(1020 * kMs).ticks, 1);  // exactly at the deadline
    EXPECT_EQ(clock.next(), 1040 * kMs);
    // 75 ms later: the deadlines at 1040 and 1060 have passed, 1080 has not.
    const ControlClock::Due d = clock.due(1075 * kMs);
    EXPECT_EQ(d.ticks, 2);
    EXPECT_EQ(d.behind, 0);
    EXPECT_EQ(clock.next(), 1080 * kMs);
}

TEST(ControlClock, FiftyPeriodsBehindItCatchesUpTickByTick)
{
    ControlClock clock(20 * kMs, 0);  // next deadline 20 ms
    // now - next = 1000 ms = 50 periods: not more than 50, so every missed tick runs.
    const ControlClock::Due d = clock.due(1020 * kMs);
    EXPECT_EQ(d.ticks, 51);  // 20, 40, ..., 1020 ms
    EXPECT_EQ(d.behind, 0);
    EXPECT_EQ(clock.next(), 1040 * kMs);
}

TEST(ControlClock, MoreThanFiftyPeriodsBehindItSkipsAheadWithOneTick)
{
    ControlClock clock(20 * kMs, 0);
    const ControlClock::Due d = clock.due(1020 * kMs + 1);  // 1000 ms + 1 ns behind
    EXPECT_EQ(d.ticks, 1);
    EXPECT_EQ(d.behind, 1000 * kMs + 1);
    EXPECT_EQ(clock.next(), 1040 * kMs + 1);  // counted from now
    EXPECT_EQ(clock.due(1040 * kMs).ticks, 0);
}

}  // namespace
}  // namespace pbi::robot_service
