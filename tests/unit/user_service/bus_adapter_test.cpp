// pbi-user's bus side without a bus: what the person sees of each robot (Sightings), the
// microphone's chunks stamped back to back, the obstacle message, and the --stay rest.
#include <gtest/gtest.h>

#include "user_service/bus_adapter.hpp"

namespace pbi::user_service {
namespace {

msg::RobotState state(const std::string& robot, double x, double y, bool bumper)
{
    msg::RobotState s;
    s.robot_id(robot);
    s.pose().x(x);
    s.pose().y(y);
    s.bumper(bumper);
    s.vacuum_on(true);
    return s;
}

TEST(Sightings, EachRobotIsSeenOnItsOwnAndABumpCountsWhenItBegins)
{
    Sightings seen;
    EXPECT_FALSE(seen.of("cye").robot_known);
    seen.note(state("cye", 1.5, -2, false));
    seen.note(state("cye", 1.6, -2, true));
    seen.note(state("cye", 1.6, -2, true));  // the same contact
    seen.note(state("cye", 1.7, -2, false));
    seen.note(state("cye", 1.8, -2, true));  // a second one
    seen.note(state("green", 9, 9, false));
    const user::Observation cye = seen.of("cye");
    EXPECT_TRUE(cye.robot_known);
    EXPECT_DOUBLE_EQ(cye.x, 1.8);
    EXPECT_DOUBLE_EQ(cye.y, -2);
    EXPECT_TRUE(cye.bumper);
    EXPECT_EQ(cye.bumps, 2);
    EXPECT_TRUE(cye.vacuum_on);
    EXPECT_FALSE(cye.arbiter_known);
    EXPECT_EQ(seen.of("green").bumps, 0);
    EXPECT_DOUBLE_EQ(seen.of("green").x, 9);
}

TEST(Sightings, TheArbitersStatusSaysWhichProgramRunsAndSuggestionsAreCounted)
{
    Sightings seen;
    msg::ArbitrationStatus status;
    status.robot_id("cye");
    msg::TaskSummary task;
    task.program_name("program one");
    status.running({task});
    seen.note(status);
    EXPECT_TRUE(seen.of("cye").arbiter_known);
    EXPECT_TRUE(seen.of("cye").task_running);
    EXPECT_EQ(seen.of("cye").running_program, "program one");
    status.running({});
    seen.note(status);
    EXPECT_FALSE(seen.of("cye").task_running);
    EXPECT_EQ(seen.of("cye").running_program, "");

    msg::Suggestion s;
    s.robot_id("cye");
    seen.note(s);
    seen.note(s);
    EXPECT_EQ(seen.of("cye").suggestions, 2);
    EXPECT_EQ(seen.of("green").suggestions, 0);
}

TEST(MicrophoneChunks, ChunksFollowEachOtherBySampleCountNotByTheClock)
{
    MicrophoneChunks mic("sim-mic");
    const auto a = mic.next(std::vector<int16_t>(266, 1), 1'000'000'000);
    const auto b = mic.next(std::vector<int16_t>(267, 2), 5'000'000'000);  // the clock jumped: not used
    const auto c = mic.next(std::vector<int16_t>(160), 0);
    EXPECT_EQ(a.stamp(), 1'000'000'000);
    EXPECT_EQ(b.stamp(), 1'000'000'000 + 266 * 62'500);  // 1 s / 16000 = 62.5 us per sample
    EXPECT_EQ(c.stamp(), 1'000'000'000 + (266 + 267) * 62'500);
    EXPECT_EQ(a.seq(), 0u);
    EXPECT_EQ(b.seq(), 1u);
    EXPECT_EQ(c.seq(), 2u);
    EXPECT_EQ(b.source_id(), "sim-mic");
    EXPECT_EQ(b.sample_rate_hz(), 16000u);
    EXPECT_EQ(b.channels(), 1);
    EXPECT_EQ(b.samples(), std::vector<int16_t>(267, 2));
}

TEST(ToObstacle, TheBoxAndWhetherItIsPlacedGoIntoTheMessage)
{
    user::ScenarioStep step;
    step.kind = user::ScenarioStep::Kind::kObstacle;
    step.obstacle_id = "crate";
    step.present = false;
    step.box[0] = 1;
    step.box[1] = 2;
    step.box[2] = 3;
    step.box[3] = 4;
    const msg::SimObstacle o = to_obstacle(step, 77);
    EXPECT_EQ(o.obstacle_id(), "crate");
    EXPECT_FALSE(o.present());
    EXPECT_EQ(o.stamp(), 77);
    EXPECT_DOUBLE_EQ(o.x_min(), 1);
    EXPECT_DOUBLE_EQ(o.y_min(), 2);
    EXPECT_DOUBLE_EQ(o.x_max(), 3);
    EXPECT_DOUBLE_EQ(o.y_max(), 4);
}

TEST(RestUntilSignal, IsOneWaitThatNoProgramEndsWithinAnyRun)
{
    const auto rest = rest_until_signal();
    ASSERT_EQ(rest.size(), 1u);
    EXPECT_EQ(rest[0].kind, user::ScenarioStep::Kind::kWait);
    EXPECT_EQ(rest[0].condition.kind, user::Condition::Kind::kRunning);
    EXPECT_GE(rest[0].condition.timeout, 3.0e7);  // about a year, s
    // Whatever runs, the wait does not hold.
    user::Observation o;
    o.robot_known = o.arbiter_known = o.task_running = true;
    o.running_program = "program one";
    EXPECT_FALSE(user::holds(rest[0].condition, o, user::Observation()));
}

}  // namespace
}  // namespace pbi::user_service
