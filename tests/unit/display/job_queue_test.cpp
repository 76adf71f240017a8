// The bus adapter's job queue (drop-to-latest per slot, a bounded backlog, a pollable fd)
// and the worker thread that runs the ghosts' queue.
#include <gtest/gtest.h>

#include <poll.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "display_service/bus_adapter.hpp"

namespace pbi::display_service {
namespace {

bool readable(int fd)
{
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, 0) == 1 && (p.revents & POLLIN);
}

TEST(JobQueue, RunsInOrderAndIsReadableWhileJobsWait)
{
    JobQueue q;
    std::vector<std::string> ran;
    EXPECT_FALSE(readable(q.fd()));
    q.push([&] { ran.push_back("a"); });
    q.push([&] { ran.push_back("b"); });
    q.push([&] { ran.push_back("c"); });
    EXPECT_TRUE(readable(q.fd()));
    q.run(2);
    EXPECT_EQ(ran, (std::vector<std::string>{"a", "b"}));
    EXPECT_TRUE(readable(q.fd())) << "one job still waits";
    q.run(10);
    EXPECT_EQ(ran.size(), 3u);
    EXPECT_FALSE(readable(q.fd()));
}

TEST(JobQueue, ALatestJobReplacesTheWaitingOneOfItsSlotInPlace)
{
    JobQueue q;
    std::vector<std::string> ran;
    q.push_latest("state\ncye", [&] { ran.push_back("cye 1"); });
    q.push([&] { ran.push_back("event"); });
    q.push_latest("state\ncye", [&] { ran.push_back("cye 2"); });
    q.push_latest("state\nother", [&] { ran.push_back("other"); });
    q.run(10);
    EXPECT_EQ(ran, (std::vector<std::string>{"cye 2", "event", "other"}));
    q.push_latest("state\ncye", [&] { ran.push_back("cye 3"); });
    q.run(10);
    EXPECT_EQ(ran.back(), "cye 3") << "a slot that ran takes a new job";
}

TEST(JobQueue, ABacklogBeyondTheLimitDropsTheOldestEvent)
{
    JobQueue q(2);
    std::vector<int> ran;
    for (int i = 0; i < 5; ++i) q.push([&ran, i] { ran.push_back(i); });
    EXPECT_EQ(q.dropped(), 3u);
    q.run(10);
    EXPECT_EQ(ran, (std::vector<int>{3, 4}));
}

TEST(JobQueue, AJobThatThrowsIsLoggedAndTheNextRuns)
{
    JobQueue q;
    bool second = false;
    q.push([] { throw std::runtime_error("bad sample"); });
    q.push([&] { second = true; });
    q.run(10);
    EXPECT_TRUE(second);
}

TEST(Worker, RunsItsQueueOnItsOwnThread)
{
    JobQueue q;
    std::mutex m;
    std::condition_variable cv;
    std::vector<std::thread::id> ran_on;
    {
        Worker w(q);
        for (int i = 0; i < 3; ++i) {
            q.push([&] {
                std::lock_guard lock(m);
                ran_on.push_back(std::this_thread::get_id());
                cv.notify_all();
            });
        }
        std::unique_lock lock(m);
        ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return ran_on.size() == 3; }));
    }
    for (const auto& id : ran_on) EXPECT_NE(id, std::this_thread::get_id());
}

}  // namespace
}  // namespace pbi::display_service
