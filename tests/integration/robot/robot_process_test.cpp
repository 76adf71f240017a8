// pbi-robot in its own process takes primitive commands over DDS and is driven through
// every primitive, including refused ones and a deadman stop. The robot runs 4x faster
// than real time; heartbeats (ArbitrationStatus on pbi/task/status) come from a thread of
// this test (Heartbeats), as the arbiter's would.
#include <signal.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "heartbeats.hpp"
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

msg::Parameter point(const std::string& name, double x, double y) { return msg::point_parameter(name, x, y); }
msg::Parameter scalar(const std::string& name, double v) { return msg::scalar_parameter(name, v); }
msg::Parameter word(const std::string& name, const std::string& w) { return msg::word_parameter(name, w); }

class RobotProcess : public ::testing::Test {
protected:
    void SetUp() override
    {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\nbox 2.2 -0.3 2.6 0.3\n");
        config_ = rig_.write("robot.yaml", "robot_id: cye\nworld: test.world\ntime_scale: 4\n"
                                 "deadman_timeout: 0.6\nmap_period: 0.2\nlog_level: warn\n"
                                 "map:\n  extent: [-1, -3, 7, 3]\n");
    }

    // Starts pbi-robot and waits until its capabilities arrive and it hears commands.
    void start_robot()
    {
        robot_ = &rig_.start("pbi-robot", {"--config", config_, "--robot-id", kRobot});
        auto caps = rig_.bus().subscriber(bus::topics::kRobotCapabilities);
        auto c = caps.wait_for_sample(20s);
        ASSERT_TRUE(c) << "no RobotCapabilities from pbi-robot";
        caps_ = *c;
        ASSERT_TRUE(commands_.wait_for_matched(1, 20s));
        ASSERT_TRUE(statuses_.reader.wait_for_matched(1, 20s));
        ASSERT_TRUE(next_states(states_, kRobot, 3, 20s));
    }

    void send(const std::string& id, const std::string& primitive, std::vector<msg::Parameter> params = {})
    {
        ASSERT_TRUE(commands_.write(primitive_command(id, msg::primitive_call(primitive, std::move(params)), kRobot)));
    }

    // The first status of `id` satisfying `pred`, waiting up to `timeout`.
    std::optional<msg::PrimitiveStatus> wait_status(const std::string& id,
                                                    const std::function<bool(const msg::PrimitiveStatus&)>& pred,
                                                    std::chrono::milliseconds timeout)
    {
        return primitive_status(statuses_.log, id, pred, timeout);
    }
    msg::PrimitiveStatus wait_end(const std::string& id, std::chrono::milliseconds timeout = 60s)
    {
        return primitive_end(statuses_.log, id, timeout);
    }
    // Waits for `n` more RobotState samples; the newest is then in state().
    bool wait_states(int n, std::chrono::milliseconds timeout) { return next_states(states_, kRobot, n, timeout); }
    msg::RobotState state() { return newest(states_, kRobot); }

    // The arbiter's heartbeat for `robot` every 100 ms.
    void start_heartbeats(const std::string& robot = kRobot) { beats_.emplace(heartbeat_, robot); }

    ServiceRig rig_{"robot-process"};
    std::string config_;  // robot.yaml
    Process* robot_ = nullptr;
    bus::Publisher<msg::PrimitiveCommand>& commands_ = rig_.publisher(bus::topics::kPrimitiveCommand);
    bus::Publisher<msg::ArbitrationStatus>& heartbeat_ = rig_.publisher(bus::topics::kTaskStatus);
    // pbi/primitive/status carries events: a reader of the test's own, proven matched.
    ReaderLog<msg::PrimitiveStatus> statuses_{rig_.bus(), bus::topics::kPrimitiveStatus};
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
    msg::RobotCapabilities caps_;
    std::optional<Heartbeats> beats_;  // after the rig: it writes on heartbeat_
};

TEST_F(RobotProcess, AdvertisesTableSixWithTypedParameters)
{
    start_robot();
    EXPECT_EQ(caps_.robot_id(), kRobot);
    EXPECT_EQ(caps_.robot_kind(), "mobile-vacuum");
    std::vector<std::string> names;
    for (const auto& p : caps_.primitives()) {
        names.push_back(p.name());
    }
    EXPECT_EQ(names, (std::vector<std::string>{"Goto", "AreaCoverage", "GoHome", "Move", "Turn", "Stop", "Vacuum"}));
    const auto& vacuum = caps_.primitives().back();
    ASSERT_EQ(vacuum.parameters().size(), 1u);
    EXPECT_EQ(vacuum.parameters()[0].kind(), msg::PARAMETER_WORD);
    EXPECT_EQ(vacuum.parameters()[0].words(), (std::vector<std::string>{"on", "off"}));
    EXPECT_EQ(caps_.primitives()[3].parameters()[0].unit(), "m/s");

    auto maps = rig_.bus().subscriber(bus::topics::kRobotMap);
    const auto m = maps.wait_for_sample(20s);
    ASSERT_TRUE(m) << "no GridMap";
    EXPECT_EQ(m->robot_id(), kRobot);
    EXPECT_EQ(m->width(), 160u);  // extent [-1, -3, 7, 3] at 0.05 m
    EXPECT_EQ(m->height(), 120u);
    EXPECT_EQ(m->occupancy().size(), 160u * 120u);
}

TEST_F(RobotProcess, RunsEveryPrimitive)
{
    start_robot();
    start_heartbeats();

    send("vac-on", "Vacuum", {word("state", "on")});
    EXPECT_EQ(wait_end("vac-on").state(), msg::PRIMITIVE_SUCCEEDED);
    ASSERT_TRUE(wait_states(2, 10s));
    EXPECT_TRUE(state().vacuum_on());

    // Across the box: a bump, the map learns it, the path is replanned; ~9 s simulated,
    // longer than the deadman's 0.6 s wall, so the heartbeats keep it going.
    send("goto", "Goto", {point("position", 3.5, 0.2)});
    EXPECT_TRUE(wait_status("goto", [](const auto& s) { return s.state() == msg::PRIMITIVE_RUNNING; }, 10s));
    const auto g = wait_end("goto");
    EXPECT_EQ(g.state(), msg::PRIMITIVE_SUCCEEDED) << g.message();
    ASSERT_TRUE(wait_states(2, 10s));
    EXPECT_NEAR(state().pose().x(), 3.5, 0.06);
    EXPECT_NEAR(state().pose().y(), 0.2, 0.06);
    {
        // The bump on the box (x 2.2..2.6, y -0.3..0.3) shows in the robot's map.
        auto maps = rig_.bus().subscriber(bus::topics::kRobotMap);
        int occupied_near_box = 0;
        for (auto m = maps.wait_for_sample(10s); m && occupied_near_box == 0; m = maps.wait_for_sample(3s)) {
            for (uint32_t j = 0; j < m->height(); ++j) {
                for (uint32_t i = 0; i < m->width(); ++i) {
                    const double x = m->origin().x() + (i + 0.5) * m->resolution();
                    const double y = m->origin().y() + (j + 0.5) * m->resolution();
                    if (m->occupancy()[j * m->width() + i] > 0.65f && std::abs(x - 2.4) < 0.4 && std::abs(y) < 0.5) {
                        ++occupied_near_box;
                    }
                }
            }
        }
        EXPECT_GT(occupied_near_box, 0);
    }

    const double theta0 = state().pose().theta();
    send("turn", "Turn", {scalar("angular_velocity", 1.0), scalar("duration", 1.0)});
    EXPECT_EQ(wait_end("turn").state(), msg::PRIMITIVE_SUCCEEDED);
    ASSERT_TRUE(wait_states(25, 10s));  // settled
    EXPECT_NEAR(std::remainder(state().pose().theta() - theta0, 2 * M_PI), 1.0, 0.15);

    const auto p0 = state().pose();
    send("move", "Move", {scalar("velocity", 0.3), scalar("duration", 1.0)});
    EXPECT_EQ(wait_end("move").state(), msg::PRIMITIVE_SUCCEEDED);
    ASSERT_TRUE(wait_states(25, 10s));
    EXPECT_NEAR(std::hypot(state().pose().x() - p0.x(), state().pose().y() - p0.y()), 0.3, 0.06);

    send("cover", "AreaCoverage", {point("p0", 3.2, 0.8), point("p1", 4.2, 1.6)});
    const auto c = wait_end("cover");
    EXPECT_EQ(c.state(), msg::PRIMITIVE_SUCCEEDED) << c.message();
    EXPECT_DOUBLE_EQ(c.progress(), 1.0);

    send("vac-off", "Vacuum", {word("state", "off")});
    EXPECT_EQ(wait_end("vac-off").state(), msg::PRIMITIVE_SUCCEEDED);

    send("home", "GoHome");
    const auto h = wait_end("home");
    EXPECT_EQ(h.state(), msg::PRIMITIVE_SUCCEEDED) << h.message();
    EXPECT_NE(h.message().find("docked"), std::string::npos) << h.message();
    ASSERT_TRUE(wait_states(2, 10s));
    EXPECT_EQ(state().pose().x(), 0.0);  // recalibrated at the station
    EXPECT_EQ(state().pose().y(), 0.0);
    EXPECT_FALSE(state().vacuum_on());

    // Stop while a Goto runs: the Goto is preempted at once, and the robot brakes to rest
    // (from 0.5 m/s at robot.yaml's 1 m/s^2: 0.5 s) and stays there.
    send("far", "Goto", {point("position", 1.5, -2.0)});
    EXPECT_TRUE(wait_status("far", [](const auto& s) { return s.state() == msg::PRIMITIVE_RUNNING && s.progress() > 0.1; }, 20s));
    send("stop", "Stop");
    const auto far = wait_end("far");
    EXPECT_EQ(far.state(), msg::PRIMITIVE_PREEMPTED);
    EXPECT_NE(far.message().find("Stop"), std::string::npos) << far.message();
    EXPECT_EQ(wait_end("stop").state(), msg::PRIMITIVE_SUCCEEDED);
    EXPECT_TRUE(reaches(states_, kRobot, at_rest, 10s));
    ASSERT_TRUE(wait_states(5, 10s));
    EXPECT_TRUE(at_rest(state()));
    EXPECT_EQ(state().active_primitive(), "");
}

TEST_F(RobotProcess, RefusesBadCommandsAndDoesNotMove)
{
    start_robot();
    start_heartbeats();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        const char* id;
        std::string primitive;
        std::vector<msg::Parameter> params;
        const char* reason;
    };
    const std::vector<Case> cases = {
        {"fly", "Fly", {}, "unknown primitive 'Fly'"},
        // refused by pbi-robot's entry gate before the executor sees it (robot_gate_process_test)
        {"nan", "Goto", {point("position", nan, 1.0)}, "non-finite call.parameters[0].points[0].x"},
        {"fast", "Move", {scalar("velocity", 5.0)}, "parameter 'velocity' = 5 m/s is outside [-0.5, 0.5]"},
        {"away", "Goto", {point("position", -2.0, 0.0)}, "(-2, 0) is outside the robot's map, x [-1, 7] y [-3, 3]"},
        {"none", "Goto", {}, "parameter 'position' (a point) is missing"},
        {"maybe", "Vacuum", {word("state", "maybe")}, "'maybe' is not one of 'on', 'off'"},
        {"kind", "Turn", {word("angular_velocity", "left")}, "must be a scalar, got a word"},
    };
    for (const auto& c : cases) {
        send(c.id, c.primitive, c.params);
    }
    for (const auto& c : cases) {
        const auto s = wait_end(c.id, 20s);
        EXPECT_EQ(s.state(), msg::PRIMITIVE_REJECTED) << c.id;
        EXPECT_NE(s.message().find(c.reason), std::string::npos) << c.id << ": " << s.message();
    }
    ASSERT_TRUE(wait_states(25, 10s));
    EXPECT_EQ(state().pose().x(), 0.0);
    EXPECT_EQ(state().pose().y(), 0.0);
    EXPECT_EQ(state().pose().theta(), 0.0);
    EXPECT_EQ(state().velocity().vx(), 0.0);
    EXPECT_EQ(state().active_primitive(), "");
}

TEST_F(RobotProcess, DeadmanStopsTheRobotWhenHeartbeatsStop)
{
    start_robot();
    start_heartbeats("someone-else");  // another robot's heartbeat does not count
    send("long", "Goto", {point("position", 5.5, -1.5)});
    EXPECT_TRUE(wait_status("long", [](const auto& s) { return s.state() == msg::PRIMITIVE_RUNNING; }, 10s));
    const auto s = wait_end("long", 20s);
    EXPECT_EQ(s.state(), msg::PRIMITIVE_FAILED);
    EXPECT_NE(s.message().find("deadman"), std::string::npos) << s.message();
    EXPECT_TRUE(reaches(states_, kRobot, at_rest, 10s));
    ASSERT_TRUE(wait_states(5, 10s));
    EXPECT_TRUE(at_rest(state()));
    const auto stopped = state().pose();
    EXPECT_GT(std::hypot(stopped.x(), stopped.y()), 0.05);  // it had started
    EXPECT_LT(std::hypot(stopped.x() - 5.5, stopped.y() + 1.5), 5.0);
    ASSERT_TRUE(wait_states(25, 10s));
    EXPECT_EQ(state().pose().x(), stopped.x());  // and stays put
    EXPECT_EQ(state().pose().y(), stopped.y());
}

TEST_F(RobotProcess, SignalStopsTheRunningPrimitiveAndExitsCleanly)
{
    start_robot();
    start_heartbeats();
    send("long", "Goto", {point("position", 5.5, -1.5)});
    EXPECT_TRUE(wait_status("long", [](const auto& s) { return s.state() == msg::PRIMITIVE_RUNNING; }, 10s));
    robot_->signal(SIGTERM);
    const auto s = wait_end("long", 20s);
    EXPECT_EQ(s.state(), msg::PRIMITIVE_PREEMPTED);
    EXPECT_NE(s.message().find("shutdown"), std::string::npos) << s.message();
    EXPECT_EQ(robot_->wait(20s), 0);
}

TEST_F(RobotProcess, BadWorldFileIsRefusedWithItsLine)
{
    rig_.write("bad.world", "room -1 -1 5 5\nbox 1 1 2\n");
    Process p(logged_command("pbi-robot", {"--config", rig_.write("bad.yaml", "world: bad.world\n")}), rig_.env());
    const auto line = p.read_line(20s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find("bad.world:2: 'box' takes 4 numbers (XMIN YMIN XMAX YMAX), got 3"), std::string::npos) << *line;
    EXPECT_EQ(p.wait(20s), 2);
}

TEST_F(RobotProcess, KindFlagOverridesTheConfigAndUnknownKindsAreNamed)
{
    const std::string config = ServiceRig::deploy("robot.yaml");
    Process unknown(logged_command("pbi-robot", {"--config", config, "--kind", "hovercraft"}), rig_.env());
    const auto line = unknown.read_line(20s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find("hovercraft"), std::string::npos) << *line;
    EXPECT_NE(line->find("arm"), std::string::npos) << "names the known kinds: " << *line;
    EXPECT_EQ(unknown.wait(20s), 2);

    // The arm's factory reads the arm's keys: the Cye's config has none of them and its
    // world key is not the arm's, so the override is really used.
    Process arm(logged_command("pbi-robot", {"--config", config, "--kind", "arm"}), rig_.env());
    const auto refused = arm.read_line(20s);
    ASSERT_TRUE(refused);
    EXPECT_NE(refused->find("robot.yaml"), std::string::npos) << *refused;
    EXPECT_EQ(arm.wait(20s), 2);
}

}  // namespace
}  // namespace pbi::testing
