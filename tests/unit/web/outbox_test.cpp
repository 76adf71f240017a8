#include "web/outbox.hpp"

#include <gtest/gtest.h>

namespace pbi::web {
namespace {

Frame f(const std::string& s) { return std::make_shared<const std::string>(s); }

TEST(Outbox, StateReplacesTheWaitingFrameOfItsSlotInPlace)
{
    Outbox o(10);
    o.push_state("a", f("a1"));
    o.push_event(f("e1"));
    o.push_state("b", f("b1"));
    o.push_state("a", f("a2"));
    EXPECT_EQ(o.size(), 3u);
    EXPECT_EQ(o.coalesced(), 1u);
    EXPECT_EQ(*o.pop()->frame, "a2");  // a keeps its place, with the newest content
    EXPECT_EQ(*o.pop()->frame, "e1");
    EXPECT_EQ(*o.pop()->frame, "b1");
    EXPECT_FALSE(o.pop());
    o.push_state("a", f("a3"));  // a slot sent is a new entry again
    EXPECT_EQ(*o.pop()->frame, "a3");
}

TEST(Outbox, TooManyEventsDropTheOldestEventOnly)
{
    Outbox o(3);
    o.push_state("s", f("s"));
    for (int i = 0; i < 6; ++i) {
        o.push_event(f(std::to_string(i)));
    }
    EXPECT_EQ(o.dropped(), 3u);
    EXPECT_EQ(o.size(), 4u);
    EXPECT_EQ(*o.pop()->frame, "s");
    EXPECT_EQ(*o.pop()->frame, "3");
    EXPECT_EQ(*o.pop()->frame, "4");
    EXPECT_EQ(*o.pop()->frame, "5");
    EXPECT_TRUE(o.empty());
}

TEST(Outbox, AStreamNeverGrowsTheQueue)
{
    Outbox o(4);
    for (int i = 0; i < 100000; ++i) {
        o.push_state("robot/state\ncye", f(std::to_string(i)));
    }
    EXPECT_EQ(o.size(), 1u);
    EXPECT_EQ(*o.pop()->frame, "99999");
}

TEST(Outbox, TooManyBytesDropTheOldestEventsAndCountTheRest)
{
    Outbox o(100, 10);
    o.push_state("s", f("sssss"));  // 5 bytes of state count, never dropped
    o.push_event(f("aaa"));
    o.push_event(f("bb"), true);
    EXPECT_EQ(o.bytes(), 10u);
    o.push_event(f("cccc"));  // 14 bytes: "aaa" goes (11), then "bb" (9)
    EXPECT_EQ(o.dropped(), 2u);
    EXPECT_EQ(o.bytes(), 9u);
    o.push_state("s", f("t"));
    EXPECT_EQ(o.bytes(), 5u);
    auto s = o.pop();
    EXPECT_EQ(*s->frame, "t");
    EXPECT_FALSE(s->binary);
    EXPECT_EQ(*o.pop()->frame, "cccc");
    EXPECT_EQ(o.bytes(), 0u);
}

TEST(Outbox, AFrameKeepsWhetherItIsBinary)
{
    Outbox o(10);
    o.push_event(f("x"), true);
    o.push_state("k", f("y"), true);
    o.push_state("k", f("z"), false);
    EXPECT_TRUE(o.pop()->binary);
    EXPECT_FALSE(o.pop()->binary);
}

}  // namespace
}  // namespace pbi::web
