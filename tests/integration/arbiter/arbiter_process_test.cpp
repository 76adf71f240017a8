// Figure 11 and Figure 13's three outcomes, Stop, a refusal and scenario 1's execution
// phase (a program of two Goto, an obstacle, a waive, resume, arrival), with pbi-arbiter
// and a real pbi-robot (simulated Cye, 4x real time) in their own processes, driven by
// TaskRequests alone. The test watches pbi/task/status, pbi/primitive/command and
// pbi/robot/state.
#include <algorithm>
#include <functional>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "log_reads.hpp"
#include "messages.hpp"
#include "reader_log.hpp"
#include "robot_watch.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

constexpr const char* kRobot = "yellow";

msg::Parameter point(double x, double y) { return msg::point_parameter("position", x, y); }
msg::Parameter scalar(const std::string& name, double v) { return msg::scalar_parameter(name, v); }
msg::Parameter word(const std::string& name, const std::string& w) { return msg::word_parameter(name, w); }
msg::PrimitiveCall call(const std::string& name, std::vector<msg::Parameter> params = {})
{
    return msg::primitive_call(name, std::move(params));
}
msg::PrimitiveCall go(double x, double y) { return call("Goto", {point(x, y)}); }
msg::PrimitiveCall move(double v, double duration) { return call("Move", {scalar("velocity", v), scalar("duration", duration)}); }

class ArbiterProcess : public ::testing::Test {
protected:
    void SetUp() override
    {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\nbox 2.2 -0.3 2.6 0.3\n");
        const std::string robot = rig_.write("robot.yaml", "world: test.world\ntime_scale: 4\ndeadman_timeout: 0.6\n"
                                                           "map_period: 0.5\nlog_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n"
                                                           "executor:\n  max_duration: 3600\n");
        const std::string arbiter =
            rig_.write("arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") +
                                           "\nheartbeat_period: 0.1\nlog_level: warn\nstatus_list_limit: 20000\n"
                                           // The burst test queues 10,000: no overload bounds (on by default).
                                           "max_pending: 0\ninbox_requests: 20000\nrequest_rate: 0\nrobot_request_rate: 0\n");
        rig_.start("pbi-arbiter", {"--config", arbiter});
        rig_.start("pbi-robot", {"--config", robot, "--robot-id", kRobot});
        // Ready when the arbiter knows the robot (its capabilities arrived: a status for
        // it) and our requests reach the arbiter.
        ASSERT_TRUE(wait_status([](const msg::ArbitrationStatus&) { return true; }, 30s)) << "no ArbitrationStatus";
        ASSERT_TRUE(requests_.wait_for_matched(1, 20s));
        ASSERT_TRUE(commands_.reader.wait_for_matched(1, 20s)) << "the arbiter's command writer";
        ASSERT_TRUE(next_states(states_, kRobot, 3, 20s));
    }

    void submit(const std::string& id, const std::string& task, int32_t priority, const std::vector<msg::PrimitiveCall>& prims,
                msg::TaskAction action = msg::TASK_EXECUTE, const std::string& program = "")
    {
        ASSERT_TRUE(requests_.write(
            task_request(id, task).robot(kRobot).action(action).priority(priority).primitives(prims).program(program)));
    }

    // The first status of the robot (from the read position on) satisfying `pred`.
    std::optional<msg::ArbitrationStatus> wait_status(const std::function<bool(const msg::ArbitrationStatus&)>& pred,
                                                      std::chrono::milliseconds timeout)
    {
        return statuses_.wait([&](const msg::ArbitrationStatus& s) { return s.robot_id() == kRobot && pred(s); }, timeout);
    }
    std::optional<msg::ArbitrationStatus> wait_decision(const std::string& id, msg::ArbitrationOutcome o,
                                                        std::chrono::milliseconds timeout = 60s)
    {
        return wait_status([&](const msg::ArbitrationStatus& s) { return s.last_request_id() == id && s.last_outcome() == o; },
                           timeout);
    }
    bool wait_state(const std::function<bool(const msg::RobotState&)>& pred, std::chrono::milliseconds timeout)
    {
        return reaches(states_, kRobot, pred, timeout);
    }
    msg::RobotState state() { return newest(states_, kRobot); }
    // The primitives commanded to the robot so far, in order.
    std::vector<std::string> commanded()
    {
        for (const auto& c : take_all(commands_.log)) {
            if (c.robot_id() == kRobot) commanded_.push_back(c.call().primitive());
        }
        return commanded_;
    }
    // Waits until the robot moves at more than `speed` m/s.
    bool wait_moving(double speed = 0.1) { return wait_state([&](const msg::RobotState& s) { return s.velocity().vx() > speed; }, 30s); }

    ServiceRig rig_{"arbiter-process"};
    bus::Publisher<msg::TaskRequest>& requests_ = rig_.publisher(bus::topics::kTaskRequest);
    bus::Publisher<msg::Program>& programs_ = rig_.publisher(bus::topics::kProgramLibrary);
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
    // An event topic: a command written before this reader matched the arbiter's writer is
    // never seen, so SetUp proves the match (a run on Cyclone DDS once lost both commands).
    ReaderLog<msg::PrimitiveCommand> commands_{rig_.bus(), bus::topics::kPrimitiveCommand};
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
    std::vector<std::string> commanded_;  // what commanded() has read of commands_
};

// Figure 11: T2 (priority 3; P1 P3 P7 = Vacuum on, Goto, Vacuum off) preempted during
// P3 by T1 (priority 5, a Turn), then resumed at P3 and completed.
TEST_F(ArbiterProcess, Figure11PreemptedDuringP3ThenResumed)
{
    submit("T2", "program", 3, {call("Vacuum", {word("state", "on")}), go(1.2, 1.0), call("Vacuum", {word("state", "off")})});
    ASSERT_TRUE(wait_status([](const msg::ArbitrationStatus& s) { return !s.running().empty() && s.running()[0].next_primitive() == 1; }, 30s));
    ASSERT_TRUE(wait_moving());
    submit("T1", "Turn", 5, {call("Turn", {scalar("angular_velocity", 1.0), scalar("duration", 1.0)})});
    const auto p = wait_decision("T1", msg::ARBITRATION_PREEMPTION);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->last_reason().rfind("rule higher-priority:", 0), 0u) << p->last_reason();
    ASSERT_EQ(p->suspended().size(), 1u);
    EXPECT_EQ(p->suspended()[0].request_id(), "T2");
    EXPECT_EQ(p->suspended()[0].next_primitive(), 1u);
    const auto r = wait_decision("T2", msg::ARBITRATION_RESUME);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->running().size(), 1u);
    EXPECT_EQ(r->running()[0].next_primitive(), 1u);
    const auto done = wait_decision("T2", msg::ARBITRATION_COMPLETE);
    ASSERT_TRUE(done);
    EXPECT_EQ(done->last_reason(), "task 'program' completed (3 primitives)");
    EXPECT_EQ(commanded(), (std::vector<std::string>{"Vacuum", "Goto", "Stop", "Turn", "Goto", "Vacuum"}));
    ASSERT_TRUE(next_states(states_, kRobot, 3, 10s));
    EXPECT_LT(distance(state(), 1.2, 1.0), 0.15);
    EXPECT_FALSE(state().vacuum_on());
}

// Figure 13: two Goto in a row, same priority and postcondition: Override.
TEST_F(ArbiterProcess, Figure13TwoGotoOverride)
{
    submit("g1", "Goto", 5, {go(1.5, 1.2)});
    ASSERT_TRUE(wait_moving());
    submit("g2", "Goto", 5, {go(1.0, -1.0)});
    const auto o = wait_decision("g2", msg::ARBITRATION_OVERRIDE);
    ASSERT_TRUE(o);
    EXPECT_EQ(o->last_reason().rfind("rule same-postcondition:", 0), 0u) << o->last_reason();
    EXPECT_TRUE(o->suspended().empty());
    ASSERT_TRUE(wait_decision("g2", msg::ARBITRATION_COMPLETE));
    ASSERT_TRUE(next_states(states_, kRobot, 3, 10s));
    EXPECT_LT(distance(state(), 1.0, -1.0), 0.15);
    EXPECT_EQ(commanded(), (std::vector<std::string>{"Goto", "Stop", "Goto"}));
}

// Figure 13: Goto then "go this way" (Move, postcondition direction): Preemption.
TEST_F(ArbiterProcess, Figure13GotoThenGoThisWayPreempts)
{
    submit("g1", "Goto", 5, {go(1.5, 1.2)});
    ASSERT_TRUE(wait_moving());
    submit("m1", "Move", 5, {move(0.3, 1.0)});
    const auto p = wait_decision("m1", msg::ARBITRATION_PREEMPTION);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->last_reason().rfind("rule different-postcondition:", 0), 0u) << p->last_reason();
    ASSERT_TRUE(wait_decision("g1", msg::ARBITRATION_RESUME));
    ASSERT_TRUE(wait_decision("g1", msg::ARBITRATION_COMPLETE));
    ASSERT_TRUE(next_states(states_, kRobot, 3, 10s));
    EXPECT_LT(distance(state(), 1.5, 1.2), 0.15);
    EXPECT_EQ(commanded(), (std::vector<std::string>{"Goto", "Stop", "Move", "Goto"}));
}

// Stop overrides at once, drops the queue, and the robot comes to rest.
TEST_F(ArbiterProcess, StopOverridesEverything)
{
    submit("g1", "Goto", 5, {go(3.5, 1.5)});
    ASSERT_TRUE(wait_moving());
    submit("later", "Goto", 1, {go(0, 1)});
    ASSERT_TRUE(wait_decision("later", msg::ARBITRATION_FIFO));
    submit("stop", "Stop", 10, {});
    const auto o = wait_decision("stop", msg::ARBITRATION_OVERRIDE);
    ASSERT_TRUE(o);
    EXPECT_EQ(o->last_reason(), "rule stop: Stop overrides everything at once");
    EXPECT_TRUE(o->queued().empty());
    ASSERT_TRUE(wait_decision("stop", msg::ARBITRATION_COMPLETE));
    EXPECT_TRUE(wait_state(at_rest, 10s));
    EXPECT_EQ(commanded(), (std::vector<std::string>{"Goto", "Stop"}));
}

// A burst of 10,000 low-priority requests behind a running task: every one is queued
// in order (none lost), and the Stop after them still overrides everything.
TEST_F(ArbiterProcess, BurstOfLowPriorityRequestsThenStop)
{
    // Long enough to outlast the burst on a loaded machine (the robot runs at 4x real time).
    submit("turn", "Turn", 5, {call("Turn", {scalar("angular_velocity", 1.0), scalar("duration", 600)})});
    ASSERT_TRUE(wait_decision("turn", msg::ARBITRATION_START));
    constexpr int kBurst = 10000;
    for (int i = 0; i < kBurst; ++i) {
        submit(std::string("low").append(std::to_string(i)), "Vacuum", 1, {call("Vacuum", {word("state", "on")})});
    }
    const auto q = wait_status([](const msg::ArbitrationStatus& s) { return s.queued().size() == kBurst; }, 60s);
    if (!q) {
        std::size_t most = 0;
        statuses_.find([&](const msg::ArbitrationStatus& x) {
            most = std::max(most, x.queued().size());
            return false;
        }, 0ms);
        const msg::ArbitrationStatus last = statuses_.last().value_or(msg::ArbitrationStatus{});
        FAIL() << "the 10,000 requests were not all queued: at most " << most << " in " << statuses_.size()
               << " statuses; last: " << last.last_request_id() << " " << last.last_reason();
    }
    for (int i = 0; i < kBurst; ++i) {
        ASSERT_EQ(q->queued()[static_cast<std::size_t>(i)].request_id(), std::string("low").append(std::to_string(i)));
    }
    EXPECT_EQ(q->running()[0].request_id(), "turn");
    submit("stop", "Stop", 10, {});
    // Right after a burst the statuses coalesce (status_min_period): the Stop's OVERRIDE
    // and its COMPLETE may show as one status.
    const auto o = wait_status([](const msg::ArbitrationStatus& s) { return s.last_request_id() == "stop"; }, 30s);
    ASSERT_TRUE(o);
    EXPECT_TRUE(o->last_outcome() == msg::ARBITRATION_OVERRIDE || o->last_outcome() == msg::ARBITRATION_COMPLETE)
        << o->last_reason();
    EXPECT_TRUE(o->queued().empty());
    EXPECT_TRUE(wait_state(at_rest, 10s));
    EXPECT_TRUE(wait_status([](const msg::ArbitrationStatus& s) { return s.running().empty() && s.queued().empty(); }, 10s));
    EXPECT_EQ(commanded(), (std::vector<std::string>{"Turn", "Stop"}));
    EXPECT_FALSE(state().vacuum_on());
}

TEST_F(ArbiterProcess, RefusesWhatTheRobotCannotDo)
{
    submit("fly", "Fly", 5, {call("Fly")});
    const auto r = wait_decision("fly", msg::ARBITRATION_REJECT, 20s);
    ASSERT_TRUE(r);
    EXPECT_NE(r->last_reason().find("robot 'yellow' (mobile-vacuum) cannot do primitive 0 'Fly'; it can: "), std::string::npos)
        << r->last_reason();
    EXPECT_TRUE(commanded().empty());
}

// Scenario 1, execution phase: "execute program one" (two Goto); on the way to the
// second position the robot meets the box it did not know; the user waives (Move, a
// higher priority) around it; when the waving ends the program resumes its interrupted
// Goto and arrives.
TEST_F(ArbiterProcess, Scenario1ProgramObstacleWaiveResumeArrival)
{
    msg::Program one;
    one.name("one");
    one.robot_kind("mobile-vacuum");
    one.revision(1);
    one.primitives({go(1.0, 0.0), go(4.0, 0.0)});
    ASSERT_TRUE(programs_.write(one));
    // The arbiter hears the library before the request: retry until the program is known.
    std::optional<msg::ArbitrationStatus> started;
    for (int attempt = 0; attempt < 50 && !started; ++attempt) {
        const std::string id = "exec" + std::to_string(attempt);
        submit(id, "", 3, {}, msg::TASK_EXECUTE_PROGRAM, "one");
        const auto s = wait_status([&](const msg::ArbitrationStatus& x) { return x.last_request_id() == id; }, 10s);
        ASSERT_TRUE(s);
        if (s->last_outcome() == msg::ARBITRATION_START) {
            started = s;
        } else {
            ASSERT_EQ(s->last_reason().rfind("no program 'one'", 0), 0u) << s->last_reason();
            programs_.wait_for_matched(1, 100ms);
        }
    }
    ASSERT_TRUE(started);
    const std::string exec = started->last_request_id();
    ASSERT_EQ(started->running().size(), 1u);
    EXPECT_EQ(started->running()[0].program_name(), "one");
    // On the second Goto, near the box (x 2.2..2.6), the user starts waiving.
    ASSERT_TRUE(wait_status([](const msg::ArbitrationStatus& s) { return !s.running().empty() && s.running()[0].next_primitive() == 1; }, 60s));
    ASSERT_TRUE(wait_state([](const msg::RobotState& s) { return s.pose().x() > 1.6 || s.bumper(); }, 60s));
    submit("waive1", "Move", 5, {move(-0.2, 0.5)});
    ASSERT_TRUE(wait_decision("waive1", msg::ARBITRATION_PREEMPTION));
    submit("waive2", "Move", 5, {move(-0.2, 0.5)});
    const auto o = wait_decision("waive2", msg::ARBITRATION_OVERRIDE);
    ASSERT_TRUE(o);
    ASSERT_EQ(o->suspended().size(), 1u);
    EXPECT_EQ(o->suspended()[0].request_id(), exec);
    EXPECT_EQ(o->suspended()[0].next_primitive(), 1u);
    const auto r = wait_decision(exec, msg::ARBITRATION_RESUME);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->running().size(), 1u);
    EXPECT_EQ(r->running()[0].next_primitive(), 1u);
    const auto done = wait_decision(exec, msg::ARBITRATION_COMPLETE, 120s);
    ASSERT_TRUE(done);
    EXPECT_EQ(done->last_reason(), "task 'one' completed (2 primitives)");
    ASSERT_TRUE(next_states(states_, kRobot, 3, 10s));
    EXPECT_LT(distance(state(), 4.0, 0.0), 0.2);
    const auto c = commanded();
    ASSERT_GE(c.size(), 6u);
    EXPECT_EQ(std::vector<std::string>(c.begin(), c.begin() + 5),
              (std::vector<std::string>{"Goto", "Goto", "Stop", "Move", "Stop"}));
}

}  // namespace
}  // namespace pbi::testing
