// Non-finite and absurd values are refused where they enter pbi-robot
// (services/robot/include/robot_service/entry_gate.hpp). pbi-robot in its own process: a
// Goto to NaN, a Move at 1e9 m/s and a Goto to 1e300 are refused at its subscriber
// (counted, the first refusal of each kind logged with the field path and value) and
// answered with PRIMITIVE_REJECTED naming the field; an obstacle with a 1e300 corner is
// refused and never placed; the robot does not move for any of them, then drives a sane
// Goto to its goal, and its exit line counts every refusal.
#include <cmath>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "log_reads.hpp"
#include "messages.hpp"
#include "primitive_watch.hpp"
#include "reader_log.hpp"
#include "robot_watch.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

constexpr const char* kRobot = "yellow";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class RobotGate : public ::testing::Test {
protected:
    void SetUp() override
    {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\n");
        // A long deadman: the test sends no heartbeats.
        const std::string config = rig_.write("robot.yaml", "world: test.world\ntime_scale: 4\ndeadman_timeout: 30\n"
                                                            "map_period: 0.5\nlog_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n");
        // The robot's log (stderr) on the pipe the test reads.
        robot_.emplace(logged_command("pbi-robot", {"--config", config, "--robot-id", kRobot}), rig_.env());
        auto caps = rig_.bus().subscriber(bus::topics::kRobotCapabilities);
        ASSERT_TRUE(caps.wait_for_sample(30s)) << "no RobotCapabilities from pbi-robot";
        ASSERT_TRUE(commands_.wait_for_matched(1, 20s));
        ASSERT_TRUE(obstacles_.wait_for_matched(1, 20s));
        ASSERT_TRUE(statuses_.reader.wait_for_matched(1, 20s));
    }

    void send(const std::string& id, const msg::PrimitiveCall& call)
    {
        ASSERT_TRUE(commands_.write(primitive_command(id, call, kRobot)));
    }
    msg::PrimitiveStatus wait_end(const std::string& id, std::chrono::milliseconds timeout = 30s)
    {
        return primitive_end(statuses_.log, id, timeout);
    }

    ServiceRig rig_{"robot-gate"};
    bus::Publisher<msg::PrimitiveCommand>& commands_ = rig_.publisher(bus::topics::kPrimitiveCommand);
    bus::Publisher<msg::SimObstacle>& obstacles_ = rig_.publisher(bus::topics::kSimObstacle);
    // pbi/primitive/status carries events: a reader of the test's own, proven matched.
    ReaderLog<msg::PrimitiveStatus> statuses_{rig_.bus(), bus::topics::kPrimitiveStatus};
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
    std::optional<Process> robot_;  // after the rig's logs: it goes first
};

TEST_F(RobotGate, NonFiniteAndAbsurdSamplesAreRefusedCountedAndTheRobotCarriesOn)
{
    // A NaN Goto: refused at the gate, answered REJECTED naming the field.
    send("nan-goto", msg::primitive_call("Goto", {msg::point_parameter("position", kNaN, 0)}));
    auto line = robot_->wait_for_line("refused kind=pbi::msg::PrimitiveCommand count=1", 20s);
    ASSERT_TRUE(line) << "no refusal logged";
    EXPECT_NE(line->find("non-finite call.parameters[0].points[0].x"), std::string::npos) << *line;
    msg::PrimitiveStatus s = wait_end("nan-goto");
    EXPECT_EQ(s.state(), msg::PRIMITIVE_REJECTED) << s.message();
    EXPECT_NE(s.message().find("non-finite call.parameters[0].points[0].x"), std::string::npos) << s.message();

    // Finite but absurd: a velocity of 1e9 m/s, a Goto to 1e300.
    send("fast-move", msg::primitive_call("Move", {msg::scalar_parameter("velocity", 1e9),
                                                   msg::scalar_parameter("duration", 1)}));
    s = wait_end("fast-move");
    EXPECT_EQ(s.state(), msg::PRIMITIVE_REJECTED) << s.message();
    EXPECT_NE(s.message().find("call.parameters[0].values[0] (velocity) = 1e+09 beyond +-1e+06"), std::string::npos)
        << s.message();
    send("far-goto", msg::primitive_call("Goto", {msg::point_parameter("position", 1, 1e300)}));
    s = wait_end("far-goto");
    EXPECT_EQ(s.state(), msg::PRIMITIVE_REJECTED) << s.message();
    EXPECT_NE(s.message().find("call.parameters[0].points[0].y (position) = 1e+300 beyond +-1e+06"), std::string::npos)
        << s.message();

    // An obstacle with an absurd corner: refused with its field, never placed.
    msg::SimObstacle o;
    o.obstacle_id("huge");
    o.robot_id(kRobot);
    o.present(true);
    o.x_min(3);
    o.y_min(-1);
    o.x_max(1e300);
    o.y_max(1);
    ASSERT_TRUE(obstacles_.write(o));
    line = robot_->wait_for_line("refused kind=pbi::msg::SimObstacle count=1", 20s);
    ASSERT_TRUE(line) << "no obstacle refusal logged";
    EXPECT_NE(line->find("x_max = 1e+300 beyond"), std::string::npos) << *line;

    // Nothing ran, nothing moved. The refusals can all come back before this reader has
    // its first RobotState (DDS matches it apart from the command and status readers; a
    // clean-clone run on Cyclone got here in 0.26 s without one), so it waits for one.
    const auto first = states_.find([](const msg::RobotState& x) { return x.robot_id() == kRobot; }, 20s);
    for (const auto& x : take_all(statuses_.log)) {
        if (x.robot_id() == kRobot) {
            EXPECT_NE(x.state(), msg::PRIMITIVE_RUNNING) << x.command_id();
        }
    }
    ASSERT_TRUE(first) << "no RobotState within 20 s";
    EXPECT_LT(distance(newest(states_, kRobot), 0, 0), 0.01);

    // Still working: a sane Goto reaches its goal (the refused obstacle would block it:
    // its box spans x 3 .. 1e300, y -1 .. 1).
    send("good-goto", msg::primitive_call("Goto", {msg::point_parameter("position", 4.5, 0)}));
    s = wait_end("good-goto", 60s);
    EXPECT_EQ(s.state(), msg::PRIMITIVE_SUCCEEDED) << s.message();
    const auto st = states_.last([](const msg::RobotState& x) { return x.robot_id() == kRobot; });
    ASSERT_TRUE(st);
    EXPECT_LT(distance(*st, 4.5, 0), 0.2) << st->pose().x() << ", " << st->pose().y();

    // The exit line counts the four refusals.
    EXPECT_TRUE(exit_line(*robot_, "stopped refused=4")) << "pbi-robot's exit line should count the four refusals";
    EXPECT_EQ(robot_->wait(10s), std::optional<int>(0));
}

}  // namespace
}  // namespace pbi::testing
