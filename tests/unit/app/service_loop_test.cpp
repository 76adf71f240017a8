// app::ServiceLoop and app::EntryGate, the two pieces every service's main is built from:
// handlers on the loop's own thread, deadlines without a sample, the signal ahead of
// everything; and the gate's order of checks (valid data, finite, plausible, lane room).
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/entry_gate.hpp"
#include "base/error.hpp"
#include "app/inbox.hpp"
#include "app/log.hpp"
#include "app/service_loop.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"

namespace pbi::app {
namespace {

using namespace std::chrono_literals;

void signal_self() { ASSERT_EQ(::pthread_kill(::pthread_self(), SIGTERM), 0); }

TEST(ServiceLoop, HandlesWhatArrivesOnItsOwnThreadInOrderAndReturnsTheSignal)
{
    ShutdownSignal stop;  // blocks SIGTERM in this thread: raised below, read from the signalfd
    Inbox<int> inbox;
    ServiceLoop loop(stop);
    std::vector<int> seen;
    const auto loop_thread = std::this_thread::get_id();
    bool elsewhere = false;
    loop.watch(inbox.fd(), [&] {
        elsewhere = elsewhere || std::this_thread::get_id() != loop_thread;
        for (int i : inbox.drain()) {
            seen.push_back(i);
            if (i == 99) signal_self();
        }
    });
    std::thread producer([&] {
        for (int i = 0; i < 100; ++i) inbox.push(i);
    });
    const int sig = loop.run();
    producer.join();
    EXPECT_EQ(sig, SIGTERM);
    EXPECT_FALSE(elsewhere);
    ASSERT_EQ(seen.size(), 100u);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(ServiceLoop, TicksAtItsDeadlineWhenNothingArrives)
{
    ShutdownSignal stop;
    ServiceLoop loop(stop);
    int ticks = 0;
    const int sig = loop.run([&] {
        if (++ticks == 5) signal_self();
        return std::chrono::nanoseconds(1ms);
    });
    EXPECT_EQ(sig, SIGTERM);
    EXPECT_EQ(ticks, 5);  // the fifth raised the signal; the loop ended before a sixth
}

TEST(ServiceLoop, WithoutADeadlineItWaitsForWhatArrives)
{
    ShutdownSignal stop;
    Inbox<int> inbox;
    ServiceLoop loop(stop);
    int ticks = 0, handled = 0;
    loop.watch(inbox.fd(), [&] {
        handled += static_cast<int>(inbox.drain().size());
        signal_self();
    });
    std::thread producer([&] { inbox.push(1); });
    const int sig = loop.run([&] {
        ++ticks;
        return ServiceLoop::kNoDeadline;
    });
    producer.join();
    EXPECT_EQ(sig, SIGTERM);
    EXPECT_EQ(handled, 1);
    EXPECT_EQ(ticks, 2);  // once before waiting, once after the item
}

TEST(ServiceLoop, APendingSignalGoesBeforeWhatWaitsInTheInbox)
{
    ShutdownSignal stop;
    Inbox<int> inbox;
    inbox.push(1);
    signal_self();
    ServiceLoop loop(stop);
    bool handled = false;
    loop.watch(inbox.fd(), [&] { handled = true; });
    EXPECT_EQ(loop.run(), SIGTERM);
    EXPECT_FALSE(handled);
    EXPECT_EQ(inbox.size(), 1u);
}

TEST(ServiceLoop, FinishEndsItWithZeroOrTheSignalThatCameMeanwhile)
{
    ShutdownSignal stop;
    ServiceLoop loop(stop);
    int ticks = 0;
    EXPECT_EQ(loop.run([&] {
        if (++ticks == 3) loop.finish();  // a file read to its end
        return std::chrono::nanoseconds(0);
    }),
              0);
    EXPECT_EQ(ticks, 3);

    ServiceLoop stopped(stop);
    EXPECT_EQ(stopped.run([&] {
        signal_self();  // a blocked read that gave up for the signal
        stopped.finish();
        return ServiceLoop::kNoDeadline;
    }),
              SIGTERM);
}

TEST(ServiceLoop, AnExceptionFromAHandlerLeavesRun)
{
    ShutdownSignal stop;
    Inbox<int> inbox;
    inbox.push(1);
    ServiceLoop loop(stop);
    loop.watch(inbox.fd(), [] { throw std::runtime_error("handler failed"); });
    EXPECT_THROW(loop.run(), std::runtime_error);
}

// A sample type of the test's own: first_non_finite is found by ADL as for the IDL types.
struct Reading {
    double value = 0;
    int lane = 0;
};
std::optional<std::string> first_non_finite(const Reading& r)
{
    if (std::isfinite(r.value)) return std::nullopt;
    return std::string("value");
}
struct Info {
    bool valid_data = true;
};

TEST(EntryGate, QueuesWhatIsValidFiniteAndPlausible)
{
    Refusals refusals;
    Inbox<Reading> inbox;
    std::vector<std::string> refused;
    auto gate = EntryGate<Reading, Inbox<Reading>>("Reading", refusals, inbox)
                    .plausible([](const Reading& r) -> std::optional<std::string> {
                        if (std::abs(r.value) > 1e6) return "value = " + std::to_string(r.value) + " beyond +-1e6";
                        return std::nullopt;
                    })
                    .on_refused([&](const Reading&, const std::string& why) { refused.push_back(why); });
    EXPECT_TRUE(gate(Reading{1.5}, Info{}));
    EXPECT_FALSE(gate(Reading{2.5}, Info{false}));  // a dispose: passed over, not a refusal
    EXPECT_FALSE(gate(Reading{std::nan("")}, Info{}));
    EXPECT_FALSE(gate(Reading{1e300}, Info{}));
    const auto queued = inbox.drain();
    ASSERT_EQ(queued.size(), 1u);
    EXPECT_EQ(queued[0].value, 1.5);
    ASSERT_EQ(refused.size(), 2u);
    EXPECT_EQ(refused[0], "non-finite value");
    EXPECT_NE(refused[1].find("beyond +-1e6"), std::string::npos) << refused[1];
    EXPECT_EQ(refusals.count("Reading"), 2u);
    EXPECT_EQ(refusals.total(), 2u);
}

TEST(EntryGate, CountedPerFieldEachFieldHasItsOwnCount)
{
    Refusals refusals;
    Inbox<Reading> inbox;
    auto gate = EntryGate<Reading, Inbox<Reading>>("Reading", refusals, inbox)
                    .plausible([](const Reading& r) -> std::optional<std::string> {
                        if (r.lane < 0) return "lane " + std::to_string(r.lane) + " is negative";
                        return std::nullopt;
                    })
                    .counted_per_field();
    EXPECT_FALSE(gate.admit(Reading{std::nan("")}));
    EXPECT_FALSE(gate.admit(Reading{1, -1}));
    EXPECT_FALSE(gate.admit(Reading{1, -2}));
    EXPECT_TRUE(gate.admit(Reading{1, 0}));
    EXPECT_EQ(refusals.count("Reading.value"), 1u);
    EXPECT_EQ(refusals.count("Reading.lane"), 2u);
    EXPECT_EQ(refusals.count("Reading"), 0u);
    EXPECT_EQ(refusals.total(), 3u);
}

TEST(EntryGate, ChoosesTheLanePerSampleAndReportsAFullOne)
{
    Refusals refusals;
    Inbox<Reading> inbox({1, 4});
    int full = 0;
    auto gate = EntryGate<Reading, Inbox<Reading>>("Reading", refusals, inbox)
                    .lane_by([](const Reading& r) { return static_cast<std::size_t>(r.lane); })
                    .on_full([&](const Reading&) { ++full; });
    EXPECT_TRUE(gate.admit(Reading{1, 1}));
    EXPECT_TRUE(gate.admit(Reading{2, 0}));
    EXPECT_FALSE(gate.admit(Reading{3, 0}));  // lane 0 holds one
    EXPECT_EQ(full, 1);
    EXPECT_EQ(inbox.dropped(0), 1u);
    EXPECT_EQ(refusals.total(), 0u);  // a full lane is not a refusal of the sample
    const auto all = inbox.drain();
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].value, 2);  // lane 0 first
    EXPECT_EQ(all[1].value, 1);
}

TEST(RunService, AConfigurationErrorExitsTwoAnyOtherFailureOneAndANormalEndItsOwnCode)
{
    EXPECT_EQ(run_service("pbi-test", [] { return 0; }), 0);
    EXPECT_EQ(run_service("pbi-test", [] { return 3; }), 3);
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(run_service("pbi-test", []() -> int { throw base::ConfigError("x.yaml:3: key 'rate': expected a number"); }), 2);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "pbi-test: x.yaml:3: key 'rate': expected a number\n");
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(run_service("pbi-test", []() -> int { throw std::runtime_error("ppoll: Bad file descriptor"); }), 1);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "pbi-test: ppoll: Bad file descriptor\n");
    // A bad log level is a bad configuration: exit 2, not 1.
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(run_service("pbi-test", [] {
                  init_logging("pbi-test", "loud");
                  return 0;
              }),
              2);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(),
              "pbi-test: log level 'loud': expected trace, debug, info, warn, error or off\n");
}

}  // namespace
}  // namespace pbi::app
