// app::Inbox: arrival order across threads, batches that leave the fd readable, and an
// empty inbox whose fd is not.
#include <poll.h>

#include <thread>

#include <gtest/gtest.h>

#include "app/inbox.hpp"

namespace pbi::app {
namespace {

bool readable(int fd)
{
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, 0) == 1;
}

TEST(Inbox, DrainsEverythingInArrivalOrder)
{
    Inbox<int> inbox;
    EXPECT_FALSE(readable(inbox.fd()));
    std::thread producer([&] {
        for (int i = 0; i < 1000; ++i) inbox.push(i);
    });
    producer.join();
    EXPECT_TRUE(readable(inbox.fd()));
    const auto all = inbox.drain();
    ASSERT_EQ(all.size(), 1000u);
    for (int i = 0; i < 1000; ++i) EXPECT_EQ(all[static_cast<std::size_t>(i)], i);
    EXPECT_FALSE(readable(inbox.fd()));
    EXPECT_TRUE(inbox.drain().empty());
}

TEST(Inbox, ABatchLeavesTheRestAndTheFdReadable)
{
    Inbox<int> inbox;
    for (int i = 0; i < 5; ++i) inbox.push(i);
    const auto first = inbox.drain(2);
    ASSERT_EQ(first.size(), 2u);
    EXPECT_EQ(first[0], 0);
    EXPECT_EQ(first[1], 1);
    EXPECT_TRUE(readable(inbox.fd())) << "three items still wait";
    const auto rest = inbox.drain(3);
    ASSERT_EQ(rest.size(), 3u);
    EXPECT_EQ(rest[2], 4);
    EXPECT_FALSE(readable(inbox.fd()));
}

}  // namespace
}  // namespace pbi::app
