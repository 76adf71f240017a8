// Non-finite and absurd glove samples are refused where they enter pbi-gesture (its
// app::EntryGate: msg::first_non_finite, then gesture_service::absurd). pbi-gesture in its own
// process gets a NaN joint angle, a wrist at 1e300 m and a joint bent 1e9 rad, from
// this test's publisher: each is refused with a one-line warning naming the field and
// value, and counted; then pbi-glove's simulated user points and pbi-gesture still
// spots it, and its exit line counts the three refusals.
#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bus/bus.hpp"
#include "messages.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

const std::string kModels = ServiceRig::deploy("models/gesture.hmm");

msg::GloveSample sample(std::uint32_t seq)
{
    msg::GloveSample s;
    s.hand(msg::HAND_RIGHT);
    s.user_id("sim-user");
    s.stamp(now_ns());
    s.seq(seq);
    msg::Pose3 w;
    w.qw(1);
    w.position().z(1);
    s.wrist(w);
    return s;
}

TEST(GestureGate, NonFiniteAndAbsurdSamplesAreRefusedCountedAndSpottingGoesOn)
{
    ServiceRig rig("gesture-gate");
    Process& gesture = rig.start_logged("pbi-gesture", {"--models", kModels, "--echo", "--log-level", "warn"});
    ASSERT_TRUE(gesture.wait_for_line("ready", 30s));
    auto& glove = rig.publisher(bus::topics::kGlove);
    // Matched on both sides: pbi-gesture's reader has announced this writer, so the NaN
    // sample below is not lost to a reader that has not matched it yet.
    ASSERT_TRUE(glove.wait_for_matched(1, 20s));

    msg::GloveSample nan = sample(1);
    nan.joint_angles()[3] = std::numeric_limits<double>::quiet_NaN();
    ASSERT_TRUE(glove.write(nan));
    auto line = gesture.wait_for_line("refused kind=pbi::msg::GloveSample count=1", 20s);
    ASSERT_TRUE(line) << "no refusal logged";
    EXPECT_NE(line->find("non-finite joint_angles[3]"), std::string::npos) << *line;

    msg::GloveSample far = sample(2);
    far.wrist().position().x(1e300);
    ASSERT_TRUE(glove.write(far));
    msg::GloveSample bent = sample(3);
    bent.joint_angles()[5] = 1e9;
    ASSERT_TRUE(glove.write(bent));
    // Only the first refusal of a kind is logged; the others show in the exit count.

    Process& user = rig.start("pbi-glove", {"--once", "--wait-readers", "1", "--log-level", "warn", "--step", "pause 0.5",
                                            "--step", "right PTI at 2.0 1.5 hold 1.0", "--step", "pause 1.0"});
    std::optional<json> event;
    while (!event) {
        auto l = gesture.read_line(30s);
        ASSERT_TRUE(l) << "no gesture event after the refused samples";
        if (!l->empty() && l->front() == '{') event = json::parse(*l);
    }
    EXPECT_EQ((*event)["symbol"], "PTI");
    EXPECT_EQ(user.wait(30s), 0);

    EXPECT_TRUE(exit_line(gesture, "stopped refused=3")) << "pbi-gesture's exit line should count the three refusals";
    EXPECT_EQ(gesture.wait(10s), std::optional<int>(0));
}

}  // namespace
}  // namespace pbi::testing
