#include "arbitration/arbiter.hpp"

#include <algorithm>

#include <gtest/gtest.h>
#include <pbi_idl/parameters.hpp>

namespace pbi::arbitration {
namespace {

constexpr const char* kRobot = "cye";

struct Recorder : Outputs {
    std::vector<msg::PrimitiveCommand> commands;
    std::vector<msg::ArbitrationStatus> statuses;
    std::vector<msg::Program> programs;
    std::vector<std::pair<msg::ArbitrationOutcome, std::string>> decisions;  // outcome, request id
    void command(const msg::PrimitiveCommand& c) override { commands.push_back(c); }
    void status(const msg::ArbitrationStatus& s) override { statuses.push_back(s); }
    void program(const msg::Program& p) override { programs.push_back(p); }
    void decision(const std::string&, msg::ArbitrationOutcome o, const std::string& id, const std::string&) override
    {
        decisions.emplace_back(o, id);
    }
    std::vector<std::string> primitives() const
    {
        std::vector<std::string> v;
        for (const auto& c : commands) v.push_back(c.call().primitive());
        return v;
    }
};

msg::PrimitiveSpec spec(const std::string& name, const std::string& post, std::vector<msg::ParameterSpec> params = {})
{
    msg::PrimitiveSpec s;
    s.name(name);
    s.postcondition(post);
    s.parameters(std::move(params));
    return s;
}
msg::ParameterSpec pspec(const std::string& name, msg::ParameterKind kind, double lo, double hi,
                         std::vector<std::string> words = {})
{
    msg::ParameterSpec p;
    p.name(name);
    p.kind(kind);
    p.min_value(lo);
    p.max_value(hi);
    p.words(std::move(words));
    return p;
}

msg::RobotCapabilities caps()
{
    msg::RobotCapabilities c;
    c.robot_id(kRobot);
    c.robot_kind("mobile-vacuum");
    c.primitives({spec("Goto", "position", {pspec("position", msg::PARAMETER_POINT, -10, 10)}),
                  spec("Move", "direction",
                       {pspec("velocity", msg::PARAMETER_SCALAR, -0.5, 0.5), pspec("duration", msg::PARAMETER_SCALAR, 0, 60)}),
                  spec("Stop", "motion"), spec("Vacuum", "vacuum", {pspec("state", msg::PARAMETER_WORD, 0, 0, {"on", "off"})}),
                  spec("P1", "a"), spec("P3", "b"), spec("P5", "c"), spec("P7", "d")});
    return c;
}

msg::PrimitiveCall call(const std::string& name, std::vector<msg::Parameter> params = {})
{
    return msg::primitive_call(name, std::move(params));
}
msg::Parameter point(double x, double y) { return msg::point_parameter("position", x, y); }
msg::Parameter scalar(const std::string& name, double v) { return msg::scalar_parameter(name, v); }

msg::TaskRequest request(const std::string& id, const std::string& task, long priority, std::vector<msg::PrimitiveCall> prims,
                         std::vector<std::string> pre = {})
{
    msg::TaskRequest q;
    q.robot_id(kRobot);
    q.request_id(id);
    q.action(msg::TASK_EXECUTE);
    q.task(task);
    q.priority(priority);
    q.primitives(std::move(prims));
    q.preconditions(std::move(pre));
    return q;
}

class ArbiterTest : public ::testing::Test {
protected:
    ArbiterTest() : arbiter_(ArbiterConfig{}, PolicyTree::builtin(), out_) { arbiter_.on_capabilities(caps(), now_); }

    // Reports the state of the last command sent.
    void report(msg::PrimitiveState state, const std::string& message = "")
    {
        report_on(out_.commands.back().command_id(), state, message);
    }
    void report_on(const std::string& command_id, msg::PrimitiveState state, const std::string& message = "")
    {
        msg::PrimitiveStatus s;
        s.robot_id(kRobot);
        s.command_id(command_id);
        s.state(state);
        s.message(message);
        arbiter_.on_primitive_status(s, now_ += 1000);
    }
    msg::ArbitrationStatus status() { return *arbiter_.status(kRobot, now_); }
    void submit(const msg::TaskRequest& q) { arbiter_.on_request(q, now_ += 1000); }

    Recorder out_;
    Arbiter arbiter_;
    int64_t now_ = 1'000'000'000;
};

// Thesis Figure 11: T2 (priority 3: P1 P3 P7) is preempted by T1 (priority 5) during P3,
// then resumes at P3. Commands by hand: P1, P3, Stop (the halt), P5, P3 again, P7.
TEST_F(ArbiterTest, Figure11PreemptionByPriorityThenResume)
{
    submit(request("T2", "program", 3, {call("P1"), call("P3"), call("P7")}));
    EXPECT_EQ(status().last_outcome(), msg::ARBITRATION_START);
    report(msg::PRIMITIVE_SUCCEEDED);  // P1
    ASSERT_EQ(out_.commands.back().call().primitive(), "P3");
    report(msg::PRIMITIVE_RUNNING);
    submit(request("T1", "P5", 5, {call("P5")}));
    auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_PREEMPTION);
    EXPECT_EQ(s.last_reason().rfind("rule higher-priority:", 0), 0u) << s.last_reason();
    ASSERT_EQ(s.running().size(), 1u);
    EXPECT_EQ(s.running()[0].request_id(), "T1");
    ASSERT_EQ(s.suspended().size(), 1u);
    EXPECT_EQ(s.suspended()[0].request_id(), "T2");
    EXPECT_EQ(s.suspended()[0].next_primitive(), 1u);
    const std::string p3 = out_.commands[1].command_id();
    report_on(p3, msg::PRIMITIVE_PREEMPTED, "Stop");  // the halted P3: ignored
    EXPECT_EQ(status().running()[0].request_id(), "T1");
    report(msg::PRIMITIVE_SUCCEEDED);  // P5
    s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_RESUME);
    EXPECT_EQ(s.last_request_id(), "T2");
    EXPECT_TRUE(s.suspended().empty());
    report(msg::PRIMITIVE_SUCCEEDED);  // P3 again
    report(msg::PRIMITIVE_SUCCEEDED);  // P7
    EXPECT_EQ(out_.primitives(), (std::vector<std::string>{"P1", "P3", "Stop", "P5", "P3", "P7"}));
    EXPECT_EQ(out_.commands[2].command_id(), "T1/halt");
    s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_COMPLETE);
    EXPECT_TRUE(s.running().empty());
    const std::vector<std::pair<msg::ArbitrationOutcome, std::string>> expected{
        {msg::ARBITRATION_START, "T2"},  {msg::ARBITRATION_PREEMPTION, "T1"}, {msg::ARBITRATION_COMPLETE, "T1"},
        {msg::ARBITRATION_RESUME, "T2"}, {msg::ARBITRATION_COMPLETE, "T2"}};
    EXPECT_EQ(out_.decisions, expected);
}

// Thesis Figure 13, the three outcomes of Goto(P1) followed by a second request.
TEST_F(ArbiterTest, Figure13TwoGotoOverride)
{
    submit(request("g1", "Goto", 5, {call("Goto", {point(1, 0)})}));
    submit(request("g2", "Goto", 5, {call("Goto", {point(2, 1)})}));
    const auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_OVERRIDE);
    EXPECT_EQ(s.last_reason().rfind("rule same-postcondition:", 0), 0u) << s.last_reason();
    EXPECT_EQ(s.running()[0].request_id(), "g2");
    EXPECT_TRUE(s.suspended().empty());
    EXPECT_TRUE(s.queued().empty());
    report(msg::PRIMITIVE_SUCCEEDED);
    EXPECT_TRUE(status().running().empty());  // g1 does not come back
    EXPECT_EQ(out_.primitives(), (std::vector<std::string>{"Goto", "Stop", "Goto"}));
    EXPECT_DOUBLE_EQ(out_.commands.back().call().parameters()[0].points()[0].x(), 2.0);
}

TEST_F(ArbiterTest, Figure13GotoThenGoThisWayPreempts)
{
    submit(request("g1", "Goto", 5, {call("Goto", {point(1, 0)})}));
    submit(request("m1", "Move", 5, {call("Move", {scalar("velocity", 0.2), scalar("duration", 2)})}));
    auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_PREEMPTION);
    EXPECT_EQ(s.last_reason().rfind("rule different-postcondition:", 0), 0u) << s.last_reason();
    report(msg::PRIMITIVE_SUCCEEDED);  // the Move
    s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_RESUME);
    EXPECT_EQ(s.running()[0].request_id(), "g1");
    EXPECT_EQ(out_.primitives(), (std::vector<std::string>{"Goto", "Stop", "Move", "Goto"}));
}

TEST_F(ArbiterTest, Figure13SecondGotoWithAPreconditionIsQueued)
{
    submit(request("g1", "Goto", 5, {call("Goto", {point(1, 0)})}));
    submit(request("g2", "Goto", 5, {call("Goto", {point(2, 0)})}, {"vacuum_off"}));
    auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_FIFO);
    EXPECT_EQ(s.last_reason().rfind("rule precondition-met:", 0), 0u) << s.last_reason();
    ASSERT_EQ(s.queued().size(), 1u);
    EXPECT_EQ(out_.commands.size(), 1u);  // nothing interrupted
    report(msg::PRIMITIVE_SUCCEEDED);
    s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_START);
    EXPECT_EQ(s.running()[0].request_id(), "g2");
}

TEST_F(ArbiterTest, StopOverridesEverythingAtOnce)
{
    submit(request("prog", "program", 3, {call("P1"), call("P3")}));
    submit(request("m1", "Move", 5, {call("Move", {scalar("velocity", 0.2)})}));   // preempts
    submit(request("later", "Goto", 1, {call("Goto", {point(1, 0)})}));            // queued
    ASSERT_EQ(status().suspended().size(), 1u);
    ASSERT_EQ(status().queued().size(), 1u);
    const std::size_t before = out_.commands.size();
    submit(request("stop", "Stop", 10, {call("Stop")}));
    const auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_OVERRIDE);
    EXPECT_EQ(s.last_reason(), "rule stop: Stop overrides everything at once");
    EXPECT_TRUE(s.suspended().empty());
    EXPECT_TRUE(s.queued().empty());
    ASSERT_EQ(out_.commands.size(), before + 1);  // the Stop itself, no extra halt
    EXPECT_EQ(out_.commands.back().call().primitive(), "Stop");
    report(msg::PRIMITIVE_SUCCEEDED);
    EXPECT_TRUE(status().running().empty());
    EXPECT_EQ(out_.commands.size(), before + 1);  // nothing resumes
}

TEST_F(ArbiterTest, TaskNamingAPrimitiveRunsIt)
{
    submit(request("stop", "Stop", 10, {}));
    ASSERT_EQ(out_.commands.size(), 1u);
    EXPECT_EQ(out_.commands[0].call().primitive(), "Stop");
}

TEST_F(ArbiterTest, BurstOfLowPriorityRequestsLosesNoneAndStopStillActsAtOnce)
{
    Arbiter a(ArbiterConfig{.heartbeat_period = 0.2, .status_list_limit = 20000}, PolicyTree::builtin(), out_);
    a.on_capabilities(caps(), 0);
    a.on_request(request("run", "Goto", 5, {call("Goto", {point(1, 0)})}), 1);
    for (int i = 0; i < 10000; ++i) {
        a.on_request(request(std::string("low").append(std::to_string(i)), "P1", 1, {call("P1")}), 2 + i);
    }
    auto s = *a.status(kRobot, 20000);
    ASSERT_EQ(s.queued().size(), 10000u);
    for (int i = 0; i < 10000; i += 997) {
        EXPECT_EQ(s.queued()[static_cast<std::size_t>(i)].request_id(), std::string("low").append(std::to_string(i)));
    }
    EXPECT_EQ(out_.commands.size(), 1u);
    a.on_request(request("stop", "Stop", 10, {call("Stop")}), 30000);
    ASSERT_EQ(out_.commands.size(), 2u);  // the very next command is the Stop
    EXPECT_EQ(out_.commands.back().call().primitive(), "Stop");
    EXPECT_TRUE(a.status(kRobot, 30001)->queued().empty());
}

TEST_F(ArbiterTest, StatusListsAreCapped)
{
    Arbiter a(ArbiterConfig{.heartbeat_period = 0.2, .status_list_limit = 3}, PolicyTree::builtin(), out_);
    a.on_capabilities(caps(), 0);
    a.on_request(request("run", "P3", 5, {call("P3")}), 1);
    for (int i = 0; i < 6; ++i) {
        a.on_request(request(std::string("r").append(std::to_string(i)), "P1", 1, {call("P1")}), 2 + i);
    }
    const auto s = *a.status(kRobot, 10);
    ASSERT_EQ(s.queued().size(), 3u);
    EXPECT_EQ(s.queued()[2].request_id(), "r2");  // the oldest three
}

// Invented robot ids (a flood, typos) are answered while few, then only logged: the
// arbiter's robots, and its status instances, stay bounded.
TEST_F(ArbiterTest, UnknownRobotsAreTrackedUpToTheLimit)
{
    ArbiterConfig config;
    config.unknown_robot_limit = 3;
    Arbiter a(config, PolicyTree::builtin(), out_);
    a.on_capabilities(caps(), 0);
    for (int i = 0; i < 10; ++i) {
        const std::string n = std::to_string(i);  // append, not +: GCC 12's -Wrestrict false positive
        msg::TaskRequest q = request(std::string("g").append(n), "Goto", 5, {call("Goto", {point(1, 0)})});
        q.robot_id(std::string("ghost-").append(n));
        a.on_request(q, 1);
    }
    EXPECT_EQ(a.robots().size(), 1u + 3u);
    EXPECT_TRUE(a.status("ghost-2", 2));
    EXPECT_FALSE(a.status("ghost-3", 2));
    ASSERT_EQ(out_.decisions.size(), 10u) << "every request is decided, tracked or not";
    for (const auto& [outcome, id] : out_.decisions) EXPECT_EQ(outcome, msg::ARBITRATION_REJECT) << id;
    // A tracked unknown robot that announces itself frees its place; a known one needs none.
    msg::RobotCapabilities ghost = caps();
    ghost.robot_id("ghost-0");
    a.on_capabilities(ghost, 3);
    msg::TaskRequest late = request("late", "Goto", 5, {call("Goto", {point(1, 0)})});
    late.robot_id("ghost-7");
    a.on_request(late, 4);
    EXPECT_TRUE(a.status("ghost-7", 5));
    a.on_request(request("known", "Goto", 5, {call("Goto", {point(1, 0)})}), 6);
    EXPECT_EQ(a.status(kRobot, 7)->last_outcome(), msg::ARBITRATION_START);
}

TEST_F(ArbiterTest, RefusesWhatTheRobotCannotDo)
{
    Arbiter a(ArbiterConfig{}, PolicyTree::builtin(), out_);
    msg::TaskRequest q = request("g", "Goto", 5, {call("Goto", {point(1, 0)})});
    a.on_request(q, 1);
    EXPECT_EQ(a.status(kRobot, 2)->last_reason(),
              "robot 'cye' has not advertised its RobotCapabilities (is its pbi-robot running?)");
    EXPECT_EQ(a.status(kRobot, 2)->last_outcome(), msg::ARBITRATION_REJECT);

    auto reason = [&](const msg::TaskRequest& r) {
        submit(r);
        EXPECT_EQ(status().last_outcome(), msg::ARBITRATION_REJECT);
        return status().last_reason();
    };
    EXPECT_EQ(reason(request("f", "Fly", 5, {call("Goto"), call("Fly")})),
              "robot 'cye' (mobile-vacuum) cannot do primitive 1 'Fly'; it can: Goto, Move, Stop, Vacuum, P1, P3, P5, P7");
    EXPECT_EQ(reason(request("g", "Goto", 5, {call("Goto", {point(11, 0)})})),
              "primitive 0 Goto: parameter 'position' x = 11 is outside [-10, 10]");
    EXPECT_EQ(reason(request("g", "Goto", 5, {call("Goto", {scalar("position", 1)})})),
              "primitive 0 Goto: parameter 'position' must be a point, got a scalar");
    EXPECT_EQ(reason(request("g", "Goto", 5, {call("Goto", {scalar("speed", 1)})})),
              "primitive 0 Goto: unknown parameter 'speed'; it takes position");
    msg::Parameter w;
    w.name("state");
    w.kind(msg::PARAMETER_WORD);
    w.word("max");
    EXPECT_EQ(reason(request("v", "Vacuum", 5, {call("Vacuum", {w})})),
              "primitive 0 Vacuum: parameter 'state' = 'max' is not one of 'on', 'off'");
    EXPECT_EQ(reason(request("x", "Dance", 5, {})),
              "task 'Dance' has no primitives and is not a primitive robot 'cye' advertises");
    EXPECT_EQ(reason(request("p", "P1", 5, {call("P1")}, {"sunny"})),
              "unknown precondition 'sunny' (known: idle, vacuum_on, vacuum_off)");
    EXPECT_EQ(reason(request("p", "P1", 5, {call("P1")}, {"vacuum_on"})), "task 'P1': its preconditions do not hold");
    msg::TaskRequest prog = request("e", "", 3, {});
    prog.action(msg::TASK_EXECUTE_PROGRAM);
    prog.program_name("one");
    EXPECT_EQ(reason(prog), "no program 'one' in the library (it has: none)");
    EXPECT_TRUE(out_.commands.empty());
}

TEST_F(ArbiterTest, FailedPrimitiveEndsTheTaskWithTheRobotsReason)
{
    submit(request("t", "program", 3, {call("P1"), call("P3")}));
    report(msg::PRIMITIVE_FAILED, "stalled");
    const auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_COMPLETE);
    EXPECT_EQ(s.last_reason(), "task 'program' ended: primitive 0 (P1) failed: stalled");
    EXPECT_EQ(out_.commands.size(), 1u);
}

// pbi-robot killed and restarted: its new capabilities (a newer stamp) end the task whose
// primitive died with it, and the suspended task resumes on the new executor. The same
// announcement again (a late-joining reader's copy) changes nothing.
TEST_F(ArbiterTest, RestartedRobotEndsTheTaskWhosePrimitiveWasLost)
{
    submit(request("long", "program", 3, {call("P1"), call("P3")}));
    submit(request("urgent", "P5", 5, {call("P5")}));
    ASSERT_EQ(status().running()[0].request_id(), "urgent");
    auto again = caps();
    arbiter_.on_capabilities(again, now_ += 1000);  // the same stamp: not a restart
    EXPECT_EQ(status().running()[0].request_id(), "urgent");
    const std::size_t sent = out_.commands.size();
    again.stamp(5);
    arbiter_.on_capabilities(again, now_ += 1000);
    const auto s = status();
    EXPECT_EQ(s.last_outcome(), msg::ARBITRATION_RESUME);
    EXPECT_EQ(s.last_request_id(), "long");
    ASSERT_EQ(out_.commands.size(), sent + 1);
    EXPECT_EQ(out_.commands.back().call().primitive(), "P1") << "the suspended task resumes at its primitive";
    const auto ended = std::find_if(out_.decisions.begin(), out_.decisions.end(), [](const auto& d) {
        return d.first == msg::ARBITRATION_COMPLETE && d.second == "urgent";
    });
    EXPECT_NE(ended, out_.decisions.end()) << "the lost task was not ended";
    // Idle, a restart ends nothing.
    report(msg::PRIMITIVE_SUCCEEDED);
    report(msg::PRIMITIVE_SUCCEEDED);
    ASSERT_TRUE(status().running().empty());
    const std::size_t decided = out_.decisions.size();
    again.stamp(9);
    arbiter_.on_capabilities(again, now_ += 1000);
    EXPECT_EQ(out_.decisions.size(), decided);
}

TEST_F(ArbiterTest, LearningRecordsWhatExecutedAndTheProgramRunsLater)
{
    msg::TaskRequest start = request("s", "", 1, {});
    start.action(msg::TASK_START_PROGRAMMING);
    start.program_name("one");
    submit(start);
    EXPECT_TRUE(status().learning());
    EXPECT_EQ(status().learning_program(), "one");
    submit(request("g1", "Goto", 5, {call("Goto", {point(1, 0)})}));
    submit(request("m", "Move", 5, {call("Move", {scalar("velocity", 0.3)})}));  // preempts g1
    report(msg::PRIMITIVE_SUCCEEDED);  // Move
    report(msg::PRIMITIVE_SUCCEEDED);  // g1 resumed
    submit(request("g2", "Goto", 5, {call("Goto", {point(2, 0)})}));
    report(msg::PRIMITIVE_FAILED, "stalled");  // not recorded
    msg::TaskRequest finish = request("f", "", 1, {});
    finish.action(msg::TASK_FINISH_PROGRAMMING);
    finish.source("speech");
    submit(finish);
    ASSERT_EQ(out_.programs.size(), 1u);
    const msg::Program& p = out_.programs[0];
    EXPECT_EQ(p.name(), "one");
    EXPECT_EQ(p.robot_kind(), "mobile-vacuum");
    ASSERT_EQ(p.primitives().size(), 2u);
    EXPECT_EQ(p.primitives()[0].primitive(), "Move");
    EXPECT_EQ(p.primitives()[1].primitive(), "Goto");
    EXPECT_FALSE(status().learning());

    msg::TaskRequest exec = request("e", "", 3, {});
    exec.action(msg::TASK_EXECUTE_PROGRAM);
    exec.program_name("one");
    const std::size_t before = out_.commands.size();
    submit(exec);
    EXPECT_EQ(status().last_outcome(), msg::ARBITRATION_START);
    EXPECT_EQ(status().running()[0].program_name(), "one");
    EXPECT_EQ(status().running()[0].task(), "one");
    EXPECT_EQ(out_.commands.size(), before + 1);
    EXPECT_EQ(out_.commands.back().call().primitive(), "Move");

    msg::TaskRequest again = finish;
    submit(again);
    EXPECT_EQ(status().last_reason(), "finish programming: no program is being recorded");
}

TEST_F(ArbiterTest, HeartbeatEveryPeriodAndOnChange)
{
    arbiter_.tick(0);
    ASSERT_EQ(out_.statuses.size(), 1u);  // first sight of the robot
    arbiter_.tick(100'000'000);
    EXPECT_EQ(out_.statuses.size(), 1u);
    arbiter_.tick(200'000'000);
    EXPECT_EQ(out_.statuses.size(), 2u);  // the heartbeat period, 0.2 s
    arbiter_.on_request(request("g", "Goto", 5, {call("Goto", {point(1, 0)})}), 210'000'000);
    arbiter_.tick(220'000'000);
    ASSERT_EQ(out_.statuses.size(), 3u);  // changed
    EXPECT_EQ(out_.statuses.back().last_request_id(), "g");
    EXPECT_EQ(out_.statuses.back().stamp(), 220'000'000);
    EXPECT_EQ(out_.statuses.back().robot_id(), kRobot);
}

TEST_F(ArbiterTest, ChangesCoalesceOnlyWhileTheListsAreLong)
{
    Arbiter a(ArbiterConfig{.heartbeat_period = 0.2, .status_min_period = 0.1, .status_coalesce_above = 2},
              PolicyTree::builtin(), out_);
    a.on_capabilities(caps(), 0);
    a.tick(0);
    ASSERT_EQ(out_.statuses.size(), 1u);
    a.on_request(request("a", "P3", 5, {call("P3")}), 1'000'000);
    a.on_request(request("b", "P1", 1, {call("P1")}), 2'000'000);
    a.on_request(request("c", "P1", 1, {call("P1")}), 3'000'000);
    EXPECT_EQ(a.next_tick(3'000'000), 0);  // two queued: short lists, at once
    a.tick(3'000'000);
    ASSERT_EQ(out_.statuses.size(), 2u);
    a.on_request(request("d", "P1", 1, {call("P1")}), 4'000'000);  // three queued: long
    EXPECT_EQ(a.next_tick(4'000'000), 103'000'000);  // status_min_period after the last
    a.tick(50'000'000);
    EXPECT_EQ(out_.statuses.size(), 2u);
    a.tick(103'000'000);
    ASSERT_EQ(out_.statuses.size(), 3u);
    EXPECT_EQ(out_.statuses.back().last_request_id(), "d");
    EXPECT_EQ(out_.statuses.back().queued().size(), 3u);
    EXPECT_EQ(a.next_tick(103'000'000), 303'000'000);  // then the heartbeat
}

TEST_F(ArbiterTest, CancelDropsAllAndStopsTheRobot)
{
    submit(request("t", "program", 3, {call("P1"), call("P3")}));
    msg::TaskRequest c = request("c", "", 0, {});
    c.action(msg::TASK_CANCEL);
    submit(c);
    EXPECT_TRUE(status().running().empty());
    EXPECT_EQ(out_.primitives(), (std::vector<std::string>{"P1", "Stop"}));
    report_on(out_.commands[0].command_id(), msg::PRIMITIVE_PREEMPTED);  // ignored
    EXPECT_EQ(out_.commands.size(), 2u);
}

}  // namespace
}  // namespace pbi::arbitration
