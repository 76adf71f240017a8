// pbi-gesture's loop without DDS: what arrives goes through the core, stamped when it
// arrived; on_idle comes every 50 ms while nothing arrives (the cadence of the loop that
// waited 50 ms on its queue), and finishes a gesture whose samples stopped.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "gesture_service/service.hpp"
#include "hand/msg.hpp"
#include "hand/script.hpp"

namespace pbi::gesture_service {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kMs = 1'000'000;

class GestureLoopTest : public ::testing::Test {
protected:
    GestureLoopTest()
    {
        GestureConfig c;
        c.models = std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm";
        core = GestureCore::create(c);
        loop = std::make_unique<GestureLoop>(
            *core, [this](const msg::GestureEvent& e) { events.push_back(e.symbol()); }, [this] { return clock; });
    }
    // A right-hand sample stamped `stamp_ns`, pushed now.
    void arrive(std::int64_t stamp_ns)
    {
        hand::HandSample s;
        s.side = hand::Side::kRight;
        s.stamp_ns = stamp_ns;
        ASSERT_TRUE(loop->inbox().push(hand::to_msg(s)));
    }

    std::int64_t clock = 5'000'000'000'000;
    std::unique_ptr<GestureCore> core;
    std::unique_ptr<GestureLoop> loop;
    std::vector<std::string> events;
};

TEST_F(GestureLoopTest, OnIdleComesEvery50msWhileNothingArrives)
{
    EXPECT_EQ(loop->tick(), 50ms);  // the first wait, as the loop starts
    clock += 49 * kMs;
    EXPECT_EQ(loop->tick(), 1ms);
    EXPECT_EQ(core->counters().idle, 0);
    clock += 1 * kMs;
    EXPECT_EQ(loop->tick(), 50ms);
    EXPECT_EQ(core->counters().idle, 1);
    clock += 50 * kMs;
    EXPECT_EQ(loop->tick(), 50ms);
    clock += 70 * kMs;  // a late wake: due at once, then 50 ms from then
    EXPECT_EQ(loop->tick(), 50ms);
    EXPECT_EQ(core->counters().idle, 3);
}

TEST_F(GestureLoopTest, ASampleArrivingPutsTheIdleCallOff)
{
    (void)loop->tick();
    clock += 40 * kMs;
    arrive(clock);
    loop->drain();
    EXPECT_EQ(loop->tick(), 50ms);  // restarted by the arrival
    clock += 40 * kMs;
    EXPECT_EQ(loop->tick(), 10ms);
    EXPECT_EQ(core->counters().idle, 0);
    EXPECT_EQ(core->counters().samples, 1);
    clock += 10 * kMs;
    (void)loop->tick();
    EXPECT_EQ(core->counters().idle, 1);
}

TEST_F(GestureLoopTest, ASampleIsAgedAtItsArrivalNotWhenTheLoopGetsToIt)
{
    arrive(clock - 400 * kMs);  // 0.4 s old on arrival: within max_age (0.5 s)
    clock += 300 * kMs;         // the loop gets to it 0.3 s later
    loop->drain();
    EXPECT_EQ(core->counters().samples, 1);
    EXPECT_EQ(core->counters().dropped, 0);
    arrive(clock - 600 * kMs);  // 0.6 s old on arrival: stale
    loop->drain();
    EXPECT_EQ(core->counters().dropped, 1);
}

TEST_F(GestureLoopTest, AGestureWhoseSamplesStopIsReportedByTheIdleCall)
{
    auto steps = hand::parse_script({"pause 0.5", "right PTI at 2 1.5 hold 1.0"});
    ASSERT_TRUE(steps.ok());
    const hand::ScriptRun run = hand::perform_script(hand::UserProfile::random("u", 5), *steps, hand::SimulatedWorld{}, 1);
    int last = -1;  // the pointing's last frame: the glove stops there, in the middle of the hold
    for (const hand::TruthWord& w : run.truth[1]) {
        if (w.symbol == "PTI") last = w.end;
    }
    ASSERT_GT(last, 0);
    for (int k = 0; k <= last; ++k) {
        hand::HandSample x;
        x.side = hand::Side::kRight;
        x.stamp_ns = clock;
        x.angles = run.readings[1][static_cast<size_t>(k)].angles;
        x.wrist = run.readings[1][static_cast<size_t>(k)].wrist;
        ASSERT_TRUE(loop->inbox().push(hand::to_msg(x)));
        loop->drain();
        (void)loop->tick();
        clock += 16'666'667;
    }
    ASSERT_TRUE(events.empty()) << "the pointing was reported before its samples stopped";
    const long idle_before = core->counters().idle;
    // The glove stopped: nothing arrives, the loop wakes every 50 ms.
    const std::int64_t stopped = clock - 16'666'667;  // the last sample's stamp
    for (int i = 0; i < 40 && events.empty(); ++i) {
        clock += 50 * kMs;
        (void)loop->tick();
    }
    EXPECT_EQ(events, std::vector<std::string>{"PTI"});
    // Finished once the hand has been quiet for idle_timeout (1 s), at the next idle call.
    EXPECT_GT(clock - stopped, 1000 * kMs);
    EXPECT_LE(clock - stopped, 1100 * kMs);
    EXPECT_GT(core->counters().idle, idle_before);
}

}  // namespace
}  // namespace pbi::gesture_service
