// Overload, without a bus: app::Inbox's lanes (order, capacity, counts, the
// wake-up fd), pbi-arbiter's Overload (which lane a request takes, the per-robot task
// bound, the answers to refused requests and their rate, the once-a-second log).
#include <poll.h>

#include <algorithm>
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "app/inbox.hpp"
#include "arbiter_service/overload.hpp"
#include "messages.hpp"

namespace pbi::arbiter_service {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

bool readable(int fd)
{
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, 0) == 1;
}

// A request for robot cye (the builder's default robot).
msg::TaskRequest request(const std::string& id, const std::string& task, int32_t priority, const std::string& source = "test",
                         msg::TaskAction action = msg::TASK_EXECUTE)
{
    return pbi::testing::task_request(id, task).priority(priority).source(source).action(action);
}

msg::TaskSummary summary(const std::string& id, long priority)
{
    msg::TaskSummary t;
    t.request_id(id);
    t.priority(priority);
    return t;
}

// A status of robot cye: one running task and `queued` more, all at `priority`.
msg::ArbitrationStatus status(std::size_t queued, long priority)
{
    msg::ArbitrationStatus s;
    s.robot_id("cye");
    s.running({summary("run", priority)});
    std::vector<msg::TaskSummary> q;
    for (std::size_t i = 0; i < queued; ++i) q.push_back(summary(std::string("q").append(std::to_string(i)), priority));
    s.queued(q);
    return s;
}

TEST(InboxLanes, AnEarlierLaneOvertakesABacklogAndEachLaneKeepsItsOrder)
{
    app::Inbox<int> inbox({4, 1000});
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(inbox.push(i, 1));
    ASSERT_TRUE(inbox.push(-1, 0));
    ASSERT_TRUE(inbox.push(-2, 0));
    EXPECT_TRUE(inbox.waiting(0));
    EXPECT_EQ(inbox.size(1), 1000u);
    const auto batch = inbox.drain(10);
    ASSERT_EQ(batch.size(), 10u);
    EXPECT_EQ(batch[0], -1);
    EXPECT_EQ(batch[1], -2);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(batch[static_cast<std::size_t>(i) + 2], i);
    EXPECT_FALSE(inbox.waiting(0));
    EXPECT_TRUE(readable(inbox.fd())) << "992 items still wait";
    const auto rest = inbox.drain();
    ASSERT_EQ(rest.size(), 992u);
    EXPECT_EQ(rest.front(), 8);
    EXPECT_EQ(rest.back(), 999);
    EXPECT_FALSE(readable(inbox.fd()));
}

TEST(InboxLanes, AFullLaneRefusesAndCountsWhileTheOthersTakeMore)
{
    app::Inbox<int> inbox({2, 3});
    EXPECT_TRUE(inbox.push(1, 1));
    EXPECT_TRUE(inbox.push(2, 1));
    EXPECT_TRUE(inbox.push(3, 1));
    EXPECT_FALSE(inbox.push(4, 1));
    EXPECT_FALSE(inbox.push(5, 1));
    EXPECT_TRUE(inbox.push(10, 0));
    EXPECT_EQ(inbox.dropped(1), 2u);
    EXPECT_EQ(inbox.dropped(0), 0u);
    EXPECT_EQ(inbox.high_water(1), 3u);
    EXPECT_EQ(inbox.drain(), (std::deque<int>{10, 1, 2, 3})) << "what was queued is all there, nothing refused is";
    EXPECT_TRUE(inbox.push(6, 1)) << "room again once drained";
    EXPECT_THROW(inbox.push(7, 2), std::out_of_range);
    EXPECT_THROW(app::Inbox<int>(std::vector<std::size_t>{}), std::invalid_argument);
    EXPECT_THROW(app::Inbox<int>(std::vector<std::size_t>{0}), std::invalid_argument);
}

TEST(InboxLanes, DrainLaneTakesOnlyThatLaneAndTheFdStaysReadableForTheRest)
{
    app::Inbox<int> inbox({8, 8});
    inbox.push(1, 1);
    inbox.push(2, 0);
    EXPECT_EQ(inbox.drain_lane(0), (std::deque<int>{2}));
    EXPECT_TRUE(readable(inbox.fd()));
    EXPECT_EQ(inbox.drain(), (std::deque<int>{1}));
    EXPECT_FALSE(readable(inbox.fd()));
}

TEST(InboxLanes, EveryPushFromManyThreadsIsEitherQueuedOrCounted)
{
    app::Inbox<int> inbox({100, 500});
    std::vector<std::thread> producers;
    std::atomic<int> accepted{0};
    for (int t = 0; t < 4; ++t) {
        producers.emplace_back([&, t] {
            for (int i = 0; i < 1000; ++i) accepted += inbox.push(i, static_cast<std::size_t>(t % 2)) ? 1 : 0;
        });
    }
    for (auto& p : producers) p.join();
    EXPECT_EQ(static_cast<uint64_t>(accepted) + inbox.dropped(0) + inbox.dropped(1), 4000u);
    EXPECT_EQ(inbox.drain().size(), static_cast<std::size_t>(accepted.load()));
    EXPECT_EQ(accepted.load(), 600) << "each lane fills to its capacity and refuses the rest";
}

TEST(Overload, StopsAndOutrankingRequestsTakeTheirOwnLanes)
{
    Overload o(OverloadConfig{});
    EXPECT_EQ(o.classify(request("a", "Vacuum", 1)), Lane::kOrdinary) << "a robot with no status (an invented id?)";
    msg::ArbitrationStatus idle;
    idle.robot_id("cye");
    o.note_status(idle);
    EXPECT_EQ(o.classify(request("a", "Vacuum", 1)), Lane::kOutranking) << "an idle robot runs it at once";
    o.note_status(status(10, 5));
    EXPECT_EQ(o.classify(request("s", "Stop", 0)), Lane::kStop) << "a Stop at any priority";
    EXPECT_EQ(o.classify(request("c", "", 0, "test", msg::TASK_CANCEL)), Lane::kStop);
    EXPECT_EQ(o.classify(request("g", "Goto", 6)), Lane::kOutranking);
    EXPECT_EQ(o.classify(request("g", "Goto", 5)), Lane::kOrdinary) << "equal priority queues";
    EXPECT_EQ(o.classify(request("p", "", 9, "test", msg::TASK_START_PROGRAMMING)), Lane::kOutranking)
        << "in order with the Gotos that follow it";
}

TEST(Overload, AdmitBoundsTheQueueCountingWhatWasAdmittedSinceTheStatus)
{
    OverloadConfig c;
    c.max_pending = 3;
    Overload o(c);
    o.note_status(status(1, 5));  // 1 pending
    EXPECT_TRUE(o.admit(request("a", "Vacuum", 1)));
    EXPECT_TRUE(o.admit(request("b", "Vacuum", 1)));
    EXPECT_FALSE(o.admit(request("c", "Vacuum", 1))) << "1 + 2 admitted since the status = 3";
    EXPECT_TRUE(o.admit(request("stop", "Stop", 10)));
    EXPECT_TRUE(o.admit(request("hi", "Goto", 6))) << "above every task: it would run at once";
    EXPECT_FALSE(o.admit(request("hi2", "Goto", 6))) << "no longer above the one admitted before it";
    EXPECT_TRUE(o.admit(request("hi3", "Goto", 7)));
    o.note_status(status(0, 5));
    EXPECT_TRUE(o.admit(request("d", "Vacuum", 1))) << "the new status shows the queue drained";
    EXPECT_EQ(o.accepted(), 6u);
    EXPECT_EQ(o.refused(), 2u);
    EXPECT_EQ(o.dropped(), 0u);

    OverloadConfig off;
    off.max_pending = 0;
    Overload unbounded(off);
    unbounded.note_status(status(100000, 5));
    EXPECT_TRUE(unbounded.admit(request("x", "Vacuum", 1)));
}

TEST(Overload, RefusalsAreAnsweredPerSourceAtMostOncePerPeriod)
{
    OverloadConfig c;
    c.max_pending = 1;
    c.answer_period = 0.1;
    Overload o(c);
    o.note_status(status(5, 5));
    const auto t0 = Clock::now();
    for (int i = 0; i < 100; ++i) EXPECT_FALSE(o.admit(request(std::string("flood-").append(std::to_string(i)), "Vacuum", 1, "flooder")));
    o.refuse(request("person-1", "Goto", 5, "person"), Refusal::kInboxFull);
    auto answers = o.take_answers(t0);
    ASSERT_EQ(answers.size(), 2u);
    std::sort(answers.begin(), answers.end(), [](const Answer& a, const Answer& b) { return a.source < b.source; });
    EXPECT_EQ(answers[0].source, "flooder");
    EXPECT_EQ(answers[0].request_id, "flood-99") << "the newest";
    EXPECT_EQ(answers[0].count, 100u);
    EXPECT_EQ(answers[0].reason,
              "overload: 100 requests from source 'flooder' refused (newest flood-99): the robot has 1 or more suspended "
              "and queued tasks; only a Stop or a request above all of them is taken until they drain");
    EXPECT_EQ(answers[1].request_id, "person-1");
    EXPECT_EQ(answers[1].why, Refusal::kInboxFull);
    EXPECT_EQ(answers[1].reason.rfind("overload: 1 request from source 'person' refused (newest person-1): the arbiter's "
                                      "inbox holds 2048 waiting requests",
                                      0),
              0u)
        << answers[1].reason;
    // More refusals within the period wait for it.
    EXPECT_FALSE(o.admit(request("flood-100", "Vacuum", 1, "flooder")));
    EXPECT_TRUE(o.take_answers(t0 + 50ms).empty());
    answers = o.take_answers(t0 + 100ms);
    ASSERT_EQ(answers.size(), 1u);
    EXPECT_EQ(answers[0].request_id, "flood-100");
    EXPECT_EQ(answers[0].count, 1u);
    EXPECT_TRUE(o.take_answers(t0 + 10s).empty()) << "nothing new refused";
    EXPECT_EQ(o.refused() + o.dropped(), 102u);
}

TEST(Overload, ManySourcesShareOneAnswerBeyondTheLimit)
{
    OverloadConfig c;
    c.max_pending = 1;
    Overload o(c);
    o.note_status(status(5, 5));
    for (int i = 0; i < 1000; ++i) o.admit(request(std::string("r").append(std::to_string(i)), "Vacuum", 1, std::string("src").append(std::to_string(i))));
    const auto answers = o.take_answers(Clock::now());
    EXPECT_EQ(answers.size(), 33u) << "32 sources with their own answer, the rest under '*'";
    uint64_t counted = 0;
    for (const auto& a : answers) counted += a.count;
    EXPECT_EQ(counted, 1000u);
}

TEST(Overload, TheSummaryLineIsDueAtTheFirstRefusalThenAtMostOnceASecond)
{
    OverloadConfig c;
    c.max_pending = 1;
    Overload o(c);
    const auto t0 = Clock::now();
    EXPECT_FALSE(o.log_due(t0)) << "nothing refused yet";
    o.note_status(status(5, 5));
    o.admit(request("a", "Vacuum", 1));
    EXPECT_TRUE(o.log_due(t0));
    o.admit(request("b", "Vacuum", 1));
    EXPECT_FALSE(o.log_due(t0 + 500ms));
    EXPECT_TRUE(o.log_due(t0 + 1s));
    EXPECT_FALSE(o.log_due(t0 + 5s)) << "no new refusal since";
}

TEST(Overload, EachSourceHasARateAndABurstStopsAside)
{
    OverloadConfig c;
    c.request_rate = 10;
    c.request_burst = 3;
    Overload o(c);
    const auto t0 = Clock::now();
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(o.within_rate(request("f", "Vacuum", 1, "flooder"), t0)) << i;
    EXPECT_FALSE(o.within_rate(request("f3", "Vacuum", 1, "flooder"), t0));
    EXPECT_TRUE(o.within_rate(request("s", "Stop", 10, "flooder"), t0)) << "a Stop always passes";
    EXPECT_TRUE(o.within_rate(request("p", "Goto", 5, "person"), t0)) << "another source has its own";
    EXPECT_TRUE(o.within_rate(request("f4", "Vacuum", 1, "flooder"), t0 + 100ms)) << "one token each 0.1 s";
    EXPECT_FALSE(o.within_rate(request("f5", "Vacuum", 1, "flooder"), t0 + 150ms));
    EXPECT_EQ(o.rate_limited(), 2u);
    EXPECT_EQ(o.refused(), 2u);
    const auto answers = o.take_answers(t0 + 150ms);
    ASSERT_EQ(answers.size(), 1u);
    EXPECT_EQ(answers[0].request_id, "f5");
    EXPECT_EQ(answers[0].count, 2u);
    EXPECT_EQ(answers[0].reason, "overload: 2 requests from source 'flooder' refused (newest f5): more than 10 requests "
                                 "a second from this source (bursts of 3); a Stop always passes");
    OverloadConfig off;
    off.request_rate = 0;
    off.robot_request_rate = 0;
    Overload unlimited(off);
    for (int i = 0; i < 10000; ++i) ASSERT_TRUE(unlimited.within_rate(request("x", "Vacuum", 1), t0));
}

TEST(Overload, ARobotHasARateOverAllSourcesStopsAside)
{
    OverloadConfig c;
    c.request_rate = 10;
    c.request_burst = 3;
    c.robot_request_rate = 10;
    c.robot_request_burst = 5;
    Overload o(c);
    const auto t0 = Clock::now();
    // Five sources, two requests each: every source within its own burst of 3, the robot's
    // burst of 5 spent after the first five.
    int passed = 0;
    for (int i = 0; i < 10; ++i) {
        const std::string n = std::to_string(i);
        passed += o.within_rate(request("r" + n, "Vacuum", 1, "source" + std::to_string(i % 5)), t0) ? 1 : 0;
    }
    EXPECT_EQ(passed, 5);
    EXPECT_TRUE(o.within_rate(request("s", "Stop", 10, "source9"), t0)) << "a Stop always passes";
    EXPECT_TRUE(o.within_rate(request("late", "Goto", 5, "person"), t0 + 100ms)) << "one token each 0.1 s";
    EXPECT_FALSE(o.within_rate(request("later", "Goto", 5, "person"), t0 + 150ms));
    EXPECT_EQ(o.rate_limited(), 6u);
    const auto answers = o.take_answers(t0 + 150ms);
    bool person = false;
    for (const auto& a : answers) {
        if (a.source != "person") continue;
        person = true;
        EXPECT_EQ(a.reason, "overload: 1 request from source 'person' refused (newest later): more than 10 requests a "
                            "second for this robot from all sources (bursts of 5); a Stop always passes");
    }
    EXPECT_TRUE(person);
    // A refusal by the source's own rate does not spend the robot's allowance.
    OverloadConfig d = c;
    d.request_burst = 1;
    Overload own(d);
    EXPECT_TRUE(own.within_rate(request("a", "Vacuum", 1, "flooder"), t0));
    for (int i = 0; i < 100; ++i) EXPECT_FALSE(own.within_rate(request("b", "Vacuum", 1, "flooder"), t0));
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(own.within_rate(request("p", "Goto", 5, "person" + std::to_string(i)), t0)) << i;
}

}  // namespace
}  // namespace pbi::arbiter_service
