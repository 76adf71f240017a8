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
    EXPECT_EQ(**o.pop(), "a2");  // a keeps its place, with the newest content
    EXPECT_EQ(**o.pop(), "e1");
    EXPECT_EQ(**o.pop(), "b1");
    EXPECT_FALSE(o.pop());
    o.push_state("a", f("a3"));  // a slot sent is a new entry again
    EXPECT_EQ(**o.pop(), "a3");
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
    EXPECT_EQ(**o.pop(), "s");
    EXPECT_EQ(**o.pop(), "3");
    EXPECT_EQ(**o.pop(), "4");
    EXPECT_EQ(**o.pop(), "5");
    EXPECT_TRUE(o.empty());
}

TEST(Outbox, AStreamNeverGrowsTheQueue)
{
    Outbox o(4);
    for (int i = 0; i < 100000; ++i) {
        o.push_state("robot/state\ncye", f(std::to_string(i)));
    }
    EXPECT_EQ(o.size(), 1u);
    EXPECT_EQ(**o.pop(), "99999");
}

}  // namespace
}  // namespace pbi::web
