// RobotNode without a bus: a recording Outputs and a hand-driven wall clock.
#include <cmath>

#include <gtest/gtest.h>

#include "robot/node.hpp"
#include "test_util.hpp"

namespace pbi::robot {
namespace {

using namespace test;  // the helpers of every robot test (test_util.hpp)

struct Recorder : Outputs {
    std::vector<msg::RobotCapabilities> caps;
    std::vector<msg::RobotState> states;
    std::vector<msg::GridMap> maps;
    std::vector<msg::PrimitiveStatus> statuses;
    std::vector<msg::SimTruth> truths;
    void capabilities(const msg::RobotCapabilities& c) override { caps.push_back(c); }
    void state(const msg::RobotState& s) override { states.push_back(s); }
    void map(const msg::GridMap& m) override { maps.push_back(m); }
    void status(const msg::PrimitiveStatus& s) override { statuses.push_back(s); }
    void truth(const msg::SimTruth& t) override { truths.push_back(t); }
    std::optional<msg::PrimitiveStatus> last(const std::string& id) const
    {
        std::optional<msg::PrimitiveStatus> f;
        for (const auto& s : statuses) {
            if (s.command_id() == id) {
                f = s;
            }
        }
        return f;
    }
};

class Node : public ::testing::Test {
protected:
    Node()
    {
        auto w = parse_world("room -1 -3 7 3\n", "n.world");
        MobileParams p;
        p.map = {.resolution = 0.05, .origin = {-1, -3}, .width = 160, .height = 120};
        config_.robot_id = "cye";
        config_.deadman_timeout = 1.0;
        config_.time_scale = 2.0;  // 50 Hz simulated = 100 ticks per wall second
        node_ = std::make_unique<RobotNode>(config_, make_simulated_executor(*w, {}, p), out_, [this] { return now_; },
                                            1'000'000'000'000);
        node_->activate();
    }
    // Ticks for `seconds` of wall time at the node's period.
    void run_wall(double seconds, const std::function<void()>& each = {})
    {
        const int64_t end = now_ + static_cast<int64_t>(seconds * 1e9);
        while (now_ < end) {
            now_ += node_->tick_period_wall_ns();
            if (each) {
                each();
            }
            node_->tick();
        }
    }
    msg::PrimitiveCommand command(const std::string& id, msg::PrimitiveCall c, const std::string& robot = "cye")
    {
        msg::PrimitiveCommand m;
        m.robot_id(robot);
        m.command_id(id);
        m.call(std::move(c));
        return m;
    }
    msg::ArbitrationStatus heartbeat(const std::string& robot = "cye")
    {
        msg::ArbitrationStatus s;
        s.robot_id(robot);
        return s;
    }

    NodeConfig config_;
    Recorder out_;
    int64_t now_ = 5'000'000'000;
    std::unique_ptr<RobotNode> node_;
};

TEST_F(Node, ActivationAdvertisesAndPublishes)
{
    ASSERT_EQ(out_.caps.size(), 1u);
    EXPECT_EQ(out_.caps[0].robot_id(), "cye");
    EXPECT_EQ(out_.caps[0].robot_kind(), "mobile-vacuum");
    ASSERT_EQ(out_.maps.size(), 1u);
    EXPECT_EQ(out_.maps[0].width(), 160u);
    EXPECT_EQ(out_.maps[0].occupancy().size(), 160u * 120u);
    ASSERT_EQ(out_.states.size(), 1u);
    EXPECT_EQ(out_.states[0].stamp(), 1'000'000'000'000);
    EXPECT_EQ(node_->tick_period_wall_ns(), 10'000'000);  // 1 / (50 Hz * 2)
}

TEST_F(Node, StatesEveryTickStampedInSimulatedTime)
{
    run_wall(1.0);
    EXPECT_EQ(out_.states.size(), 101u);  // 100 ticks + the first
    // 100 ticks of 20 ms simulated: 2 s after the epoch.
    EXPECT_EQ(out_.states.back().stamp(), 1'000'000'000'000 + 2'000'000'000);
}

TEST_F(Node, DeadmanStopsAMovingRobotWithoutHeartbeats)
{
    node_->on_command(command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)})));
    run_wall(0.9);
    EXPECT_FALSE(node_->deadman_tripped());
    EXPECT_GT(out_.states.back().velocity().vx(), 0.2);
    run_wall(0.2);
    ASSERT_TRUE(node_->deadman_tripped());
    const auto s = out_.last("m");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->state(), msg::PRIMITIVE_FAILED);
    EXPECT_NE(s->message().find("deadman: no PrimitiveCommand or ArbitrationStatus heartbeat for 1.0"), std::string::npos)
        << s->message();
    run_wall(0.2);  // 0.4 s simulated: braking from 0.3 m/s at 1 m/s^2 takes 0.3 s
    EXPECT_EQ(out_.states.back().velocity().vx(), 0.0);
}

TEST_F(Node, HeartbeatsKeepItGoingAndOtherRobotsDoNotCount)
{
    node_->on_command(command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)})));
    int n = 0;
    run_wall(3.0, [&] {
        if (++n % 50 == 0) {  // every 0.5 s of wall time
            EXPECT_TRUE(node_->on_heartbeat(heartbeat()));
        }
    });
    EXPECT_FALSE(node_->deadman_tripped());
    EXPECT_EQ(out_.last("m")->state(), msg::PRIMITIVE_RUNNING);
    run_wall(3.0, [&] { EXPECT_FALSE(node_->on_heartbeat(heartbeat("yellow"))); });
    EXPECT_TRUE(node_->deadman_tripped());
    EXPECT_EQ(out_.last("m")->state(), msg::PRIMITIVE_FAILED);
}

TEST_F(Node, OnlyAStatusThatStillRunsTheTaskKeepsItGoing)
{
    auto move = command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)}));
    move.request_id("req-1");
    node_->on_command(move);
    auto beat = [&](std::vector<std::string> running, std::vector<std::string> suspended) {
        msg::ArbitrationStatus s = heartbeat();
        std::vector<msg::TaskSummary> r, p;
        for (const auto& id : running) r.emplace_back().request_id(id);
        for (const auto& id : suspended) p.emplace_back().request_id(id);
        s.running(r);
        s.suspended(p);
        return s;
    };
    int n = 0;
    // The arbiter that sent it runs it, then suspends it under another task: kept going.
    run_wall(2.0, [&] {
        if (++n % 20 == 0) node_->on_heartbeat(n < 100 ? beat({"req-1"}, {}) : beat({"waive"}, {"req-1"}));
    });
    EXPECT_FALSE(node_->deadman_tripped());
    EXPECT_EQ(out_.last("m")->state(), msg::PRIMITIVE_RUNNING);
    // A restarted arbiter knows nothing of req-1: its heartbeats do not count, and the
    // deadman stops the orphaned primitive one deadman time after the last real contact.
    run_wall(1.2, [&] {
        if (++n % 20 == 0) node_->on_heartbeat(beat({}, {}));
    });
    EXPECT_TRUE(node_->deadman_tripped());
    EXPECT_EQ(out_.last("m")->state(), msg::PRIMITIVE_FAILED);
    EXPECT_EQ(out_.states.back().velocity().vx(), 0.0);
}

TEST_F(Node, AnIdleRobotNeedsNoHeartbeat)
{
    run_wall(5.0);
    EXPECT_FALSE(node_->deadman_tripped());
    EXPECT_TRUE(out_.statuses.empty());
}

TEST_F(Node, ANewCommandAfterTheDeadmanRunsAgain)
{
    node_->on_command(command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)})));
    run_wall(1.5);
    ASSERT_TRUE(node_->deadman_tripped());
    node_->on_command(command("g", call("Goto", {point("position", 0.5, 0.0)})));
    EXPECT_FALSE(node_->deadman_tripped());
    run_wall(0.5);
    EXPECT_EQ(out_.last("g")->state(), msg::PRIMITIVE_RUNNING);
}

TEST_F(Node, CommandsForAnotherRobotAreIgnored)
{
    EXPECT_FALSE(node_->on_command(command("x", call("Move", {scalar("velocity", 0.3)}), "yellow")));
    run_wall(0.5);
    EXPECT_TRUE(out_.statuses.empty());
    EXPECT_EQ(out_.states.back().pose().x(), 0.0);
}

// The Stop ends every primitive in the cycle it arrives and a state says so at once; the
// robot then brakes to rest (0.3 m/s at 1 m/s^2: 0.3 s, 4.5 cm) instead of stopping dead.
TEST_F(Node, StopEndsThePrimitivesAtOnceAndTheRobotBrakesToRest)
{
    node_->on_command(command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)})));
    run_wall(0.5, [&] { node_->on_heartbeat(heartbeat()); });
    ASSERT_GT(out_.states.back().velocity().vx(), 0.2);
    const auto before = out_.states.size();
    const double x0 = out_.states.back().pose().x();
    node_->on_command(command("s", call("Stop")));
    ASSERT_EQ(out_.states.size(), before + 1);  // published with the Stop, not at the next tick
    EXPECT_EQ(out_.states.back().active_primitive(), "");
    EXPECT_GT(out_.states.back().velocity().vx(), 0.2);  // still coasting
    EXPECT_EQ(out_.last("m")->state(), msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(out_.last("s")->state(), msg::PRIMITIVE_SUCCEEDED);
    run_wall(0.2, [&] { node_->on_heartbeat(heartbeat()); });  // 0.4 s simulated
    EXPECT_EQ(out_.states.back().velocity().vx(), 0.0);
    EXPECT_NEAR(out_.states.back().pose().x() - x0, 0.045, 0.01);
}

TEST_F(Node, DeactivationBrakesFirstAndRefusesLaterCommands)
{
    node_->on_command(command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)})));
    run_wall(0.5, [&] { node_->on_heartbeat(heartbeat()); });
    node_->deactivate("shutdown: test");
    EXPECT_EQ(out_.last("m")->state(), msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(out_.last("m")->message(), "shutdown: test");
    EXPECT_EQ(out_.states.back().velocity().vx(), 0.0);
    node_->on_command(command("late", call("Move", {scalar("velocity", 0.3)})));
    EXPECT_EQ(out_.last("late")->state(), msg::PRIMITIVE_REJECTED);
    const auto n = out_.states.size();
    run_wall(0.2);
    EXPECT_EQ(out_.states.size(), n);  // inactive: no more ticks
}

TEST_F(Node, MapIsPublishedWhenItChangesAtMostEveryPeriod)
{
    node_->on_command(command("m", call("Move", {scalar("velocity", 0.3), scalar("duration", 30)})));
    run_wall(3.0, [&] { node_->on_heartbeat(heartbeat()); });
    // 1 at activation, then one per second of wall time while the map changes.
    EXPECT_GE(out_.maps.size(), 3u);
    EXPECT_LE(out_.maps.size(), 4u);
}


// The simulation's ground truth goes out with every state sample: the true pose (which the
// odometry's drifts from) and the pellets the vacuum took, counted against the world file.
TEST(NodeTruth, EveryStateHasItsTruthWithTheTruePoseAndThePelletsTaken)
{
    // Two pellets on the way to (2, 0), one far off it.
    auto w = parse_world("room -1 -3 7 3\npellet 1.0 0.0\npellet 1.5 0.02\npellet 1.0 2.0\n", "t.world");
    ASSERT_TRUE(w);
    MobileParams p;
    p.map = {.resolution = 0.05, .origin = {-1, -3}, .width = 160, .height = 120};
    SimParams sim;
    sim.odometry.scale_error_left = 0.03;  // a drifting odometry: believed and true poses part
    sim.odometry.scale_error_right = -0.03;
    NodeConfig config;
    config.robot_id = "green";
    config.time_scale = 2.0;
    Recorder out;
    int64_t now = 5'000'000'000;
    RobotNode node(config, make_simulated_executor(*w, sim, p), out, [&] { return now; }, 1'000'000'000'000);
    node.activate();
    ASSERT_EQ(out.truths.size(), 1u);
    EXPECT_EQ(out.truths[0].pellets_collected(), 0u);
    EXPECT_EQ(out.truths[0].pellets_left(), 3u);
    EXPECT_FALSE(out.truths[0].vacuum_on());

    auto command = [](const std::string& id, msg::PrimitiveCall c) {
        msg::PrimitiveCommand m;
        m.robot_id("green");
        m.command_id(id);
        m.call(std::move(c));
        return m;
    };
    node.on_command(command("v", call("Vacuum", {word("state", "on")})));
    node.on_command(command("g", call("Goto", {point("position", 2.0, 0.0)})));
    for (int i = 0; i < 3000 && out.last("g")->state() != msg::PRIMITIVE_SUCCEEDED; ++i) {
        now += node.tick_period_wall_ns();
        if (i % 20 == 0) {
            msg::ArbitrationStatus beat;
            beat.robot_id("green");
            node.on_heartbeat(beat);
        }
        node.tick();
    }
    ASSERT_EQ(out.last("g")->state(), msg::PRIMITIVE_SUCCEEDED);

    ASSERT_EQ(out.truths.size(), out.states.size());  // one with every state
    const msg::SimTruth& t = out.truths.back();
    const msg::RobotState& s = out.states.back();
    EXPECT_EQ(t.robot_id(), "green");
    EXPECT_EQ(t.stamp(), s.stamp());
    EXPECT_TRUE(t.vacuum_on());
    EXPECT_EQ(t.pellets_collected(), 2u);
    EXPECT_EQ(t.pellets_left(), 1u);
    EXPECT_DOUBLE_EQ(t.collected_mass(), 2 * 0.0002);
    // The robot believes it reached the goal; the truth is off by the odometry's drift.
    EXPECT_LT(std::hypot(s.pose().x() - 2.0, s.pose().y()), 0.06);
    const double apart = std::hypot(t.pose().x() - s.pose().x(), t.pose().y() - s.pose().y());
    EXPECT_GT(apart, 0.01) << "true and believed poses should differ with a 3 % wheel scale error";
    EXPECT_LT(apart, 0.5);
}

}  // namespace
}  // namespace pbi::robot
