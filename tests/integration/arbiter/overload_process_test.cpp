// Overload: pbi-arbiter and pbi-robot in their own processes, flooded with low-priority
// TaskRequests by this test (a misbehaving publisher).
//  - DropAll.OvertakesTheBacklog...: the arbiter's loop is held (its log pipe full, this
//    test not reading) while the flood and then a Stop (or a TASK_CANCEL) reach its inbox.
//    Let go, it decides the Stop before the backlog: its log shows the Stop's decision
//    before most of the flood's (in arrival order the Stop would come last), and no flood
//    request decided after it. Ordering only, no clock.
//  - EveryRequestIsAcceptedRefusedOrDroppedAndCounted: small bounds (4 queued tasks, an
//    inbox lane of 50, 100 requests/s per source in bursts of 1000); the flood source and a person whose request would only queue are
//    answered with an "overload:" REJECT on pbi/task/status; the arbiter's exit line
//    counts received = accepted + refused + dropped = what was sent; the Turn that was
//    accepted still runs and a Stop still stops the robot.
// Memory under a flood is measured by `pbi bench overload`, not asserted here.
#include <signal.h>

#include <functional>
#include <optional>
#include <regex>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "messages.hpp"
#include "robot_watch.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

constexpr const char* kRobot = "yellow";

msg::TaskRequest request(const std::string& id, const std::string& task, int32_t priority, const std::string& source,
                         const std::vector<msg::PrimitiveCall>& prims = {})
{
    return task_request(id, task).robot(kRobot).priority(priority).source(source).primitives(prims);
}
msg::TaskRequest turn() { return request("turn", "Turn", 5, "person", {msg::primitive_call("Turn", {msg::scalar_parameter("angular_velocity", 1.0), msg::scalar_parameter("duration", 600)})}); }
msg::TaskRequest vacuum(const std::string& id, const std::string& source)
{
    return request(id, "Vacuum", 1, source, {msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")})});
}
msg::TaskRequest stop() { return request("stop", "Stop", 10, "person"); }
// A TASK_CANCEL drops every task as a Stop does, and takes the same lane.
msg::TaskRequest cancel() { return task_request("stop", "").robot(kRobot).priority(10).source("person").action(msg::TASK_CANCEL); }

// The N of `key=N` in `line`, -1 when absent.
long field(const std::string& line, const std::string& key)
{
    std::smatch m;
    const std::regex re("(^| )" + key + "=([0-9]+)");
    return std::regex_search(line, m, re) ? std::stol(m[2]) : -1;
}

class Overload : public ::testing::Test {
protected:
    // `deadman`: pbi-robot's deadman_timeout, s.
    void start(const std::string& arbiter_yaml, double deadman = 1)
    {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\n");
        const std::string robot =
            rig_.write("robot.yaml", "world: test.world\ntime_scale: 4\nlog_level: warn\ndeadman_timeout: " +
                                         std::to_string(deadman) + "\nmap:\n  extent: [-1, -3, 7, 3]\nexecutor:\n  max_duration: 3600\n");
        const std::string arbiter = rig_.write(
            "arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") + "\nheartbeat_period: 0.1\n" + arbiter_yaml);
        // The arbiter's log (stderr) on the pipe the test reads.
        arbiter_.emplace(logged_command("pbi-arbiter", {"--config", arbiter}), rig_.env());
        rig_.start("pbi-robot", {"--config", robot, "--robot-id", kRobot});
        // The arbiter publishes a robot's status once it has its capabilities.
        ASSERT_TRUE(wait_status([](const auto&) { return true; }, 30s)) << "the arbiter never heard the robot";
        ASSERT_TRUE(requests_.wait_for_matched(1, 20s));
        ASSERT_TRUE(flood_.wait_for_matched(1, 20s));
    }
    void TearDown() override
    {
        if (arbiter_) {
            arbiter_->signal(SIGTERM);
            arbiter_->wait(10s);
        }
    }
    // The first status of the robot, in the whole log, that `pred` holds for.
    std::optional<msg::ArbitrationStatus> wait_status(const std::function<bool(const msg::ArbitrationStatus&)>& pred,
                                                      std::chrono::milliseconds timeout)
    {
        return statuses_.find([&](const msg::ArbitrationStatus& s) { return s.robot_id() == kRobot && pred(s); }, timeout);
    }
    bool wait_at_rest(std::chrono::milliseconds timeout)
    {
        return reaches(states_, kRobot, at_rest, timeout);
    }
    // SIGTERM, then the arbiter's exit summary line.
    std::string summary()
    {
        const std::string line = exit_line(*arbiter_, "stopped overload", 15s).value_or("");
        EXPECT_EQ(arbiter_->wait(10s), std::optional<int>(0)) << "pbi-arbiter did not exit cleanly";
        arbiter_.reset();
        return line;
    }

    ServiceRig rig_{"overload-process"};
    bus::Publisher<msg::TaskRequest>& requests_ = rig_.publisher(bus::topics::kTaskRequest);
    bus::Publisher<msg::TaskRequest> flood_ = rig_.bus().publisher(bus::topics::kTaskRequest);  // a writer of its own
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
    std::optional<Process> arbiter_;  // after the rig: stopped before the robot
};

class DropAll : public Overload, public ::testing::WithParamInterface<bool> {};

// The parameter: a Stop (true) or a TASK_CANCEL (false), both request id "stop".
TEST_P(DropAll, OvertakesTheBacklogAndNothingOlderStartsAfterIt)
{
    // Every decision logged (debug) on a pipe this test stops reading: once the pipe is
    // full, the arbiter's loop blocks in the middle of the flood while its middleware
    // thread goes on queueing the rest, and the Stop, in its inbox.
    // The robot's deadman would stop it while the loop is held: long enough here that only
    // the Stop does.
    start("log_level: debug\nmax_pending: 0\ninbox_requests: 100000\nrequest_rate: 0\nrobot_request_rate: 0\n", 60);
    ASSERT_TRUE(requests_.write(turn()));
    ASSERT_TRUE(wait_status([](const auto& s) { return s.last_request_id() == "turn"; }, 20s));
    while (arbiter_->read_line(200ms)) {
    }
    constexpr int kFlood = 3000;  // ~150 bytes of log each: far more than a pipe holds
    for (int i = 0; i < kFlood; ++i) ASSERT_TRUE(flood_.write(vacuum(std::string("flood-").append(std::to_string(i)), "flooder")));
    ASSERT_TRUE(flood_.wait_for_acknowledgments(20s)) << "the flood did not reach the arbiter";
    ASSERT_TRUE(requests_.write(GetParam() ? stop() : cancel()));
    ASSERT_TRUE(requests_.wait_for_acknowledgments(20s));
    // Read the log again: the loop goes on and decides the Stop before the backlog; the
    // flood requests still waiting then, all older than the Stop, are refused ("overtaken":
    // a Stop drops every task before it), so none of them runs after the Stop.
    std::vector<std::string> lines;
    std::optional<std::size_t> stop_at;
    std::size_t flood_before_stop = 0, flood_after_stop = 0;
    while (auto l = arbiter_->read_line(stop_at ? 3s : 10s)) {
        if (l->find("decision ") != std::string::npos) {
            if (!stop_at && l->find("request_id=stop outcome=override") != std::string::npos) stop_at = lines.size();
            if (l->find("request_id=flood-") != std::string::npos) ++(stop_at ? flood_after_stop : flood_before_stop);
        }
        lines.push_back(*l);
    }
    ASSERT_TRUE(stop_at) << "no Stop decision in the log";
    EXPECT_LT(flood_before_stop, static_cast<std::size_t>(kFlood) / 2) << "most of the flood came before the Stop";
    EXPECT_EQ(flood_after_stop, 0u) << "flood requests older than the Stop were decided after it";
    EXPECT_TRUE(wait_at_rest(10s)) << "the Stop did not stop the robot";
    // None lost: every request was taken or refused as overtaken (no bound, no rate limit
    // in this config).
    const std::string line = summary();
    EXPECT_EQ(field(line, "received"), kFlood + 2) << line;
    EXPECT_EQ(field(line, "accepted") + field(line, "refused"), kFlood + 2) << line;
    EXPECT_GE(field(line, "refused"), kFlood / 2) << line;
}
INSTANTIATE_TEST_SUITE_P(StopOrCancel, DropAll, ::testing::Bool(),
                         [](const auto& p) { return p.param ? "Stop" : "Cancel"; });

TEST_F(Overload, EveryRequestIsAcceptedRefusedOrDroppedAndCounted)
{
    start("log_level: warn\nmax_pending: 4\ninbox_requests: 50\nrequest_rate: 100\nrequest_burst: 1000\n");
    ASSERT_TRUE(requests_.write(turn()));
    ASSERT_TRUE(wait_status([](const auto& s) { return s.running().size() == 1 && s.running()[0].request_id() == "turn"; }, 20s));
    constexpr int kFlood = 4000;
    for (int i = 0; i < kFlood; ++i) ASSERT_TRUE(flood_.write(vacuum(std::string("flood-").append(std::to_string(i)), "flooder")));
    ASSERT_TRUE(flood_.wait_for_acknowledgments(20s)) << "the flood did not reach the arbiter";
    // The flooder hears why.
    const auto flood_answer = wait_status(
        [](const auto& s) {
            return s.last_outcome() == msg::ARBITRATION_REJECT && s.last_request_id().rfind("flood-", 0) == 0 &&
                   s.last_reason().rfind("overload: ", 0) == 0 && s.last_reason().find("source 'flooder'") != std::string::npos;
        },
        20s);
    ASSERT_TRUE(flood_answer) << "no overload answer to the flood";
    // A person's request that would only queue behind the full queue is refused and answered.
    ASSERT_TRUE(requests_.write(vacuum("person-vacuum", "person")));
    const auto person = wait_status(
        [](const auto& s) { return s.last_outcome() == msg::ARBITRATION_REJECT && s.last_request_id() == "person-vacuum"; }, 20s);
    ASSERT_TRUE(person) << "the person's refused request got no answer";
    EXPECT_NE(person->last_reason().find("source 'person'"), std::string::npos) << person->last_reason();
    EXPECT_LE(person->queued().size(), 4u + 1) << "the task bound holds (4, and one admitted before its status)";
    ASSERT_FALSE(person->running().empty());
    EXPECT_EQ(person->running()[0].request_id(), "turn") << "the accepted Turn still runs";
    ASSERT_TRUE(requests_.write(stop()));
    ASSERT_TRUE(wait_status([](const auto& s) { return s.last_request_id() == "stop"; }, 20s));
    EXPECT_TRUE(wait_at_rest(10s));
    const std::string line = summary();
    ASSERT_FALSE(line.empty()) << "no exit summary";
    const long received = field(line, "received"), accepted = field(line, "accepted");
    const long refused = field(line, "refused"), dropped = field(line, "dropped"), non_finite = field(line, "non_finite");
    const long waiting = field(line, "waiting");
    const long sent = kFlood + 3;  // the Turn, the person's Vacuum, the Stop
    EXPECT_GE(field(line, "rate_limited"), kFlood - 1000 - 100) << "the burst and what the rate refilled pass: " << line;
    EXPECT_EQ(received, sent) << line;
    EXPECT_EQ(non_finite, 0) << line;
    EXPECT_EQ(waiting, 0) << line;
    EXPECT_EQ(accepted + refused + dropped, sent) << line;
    EXPECT_GT(refused + dropped, kFlood / 2) << "a flood far beyond the bounds is mostly turned away: " << line;
    EXPECT_GE(accepted, 3) << "the Turn, the Stop and at least the first flood request: " << line;
}

}  // namespace
}  // namespace pbi::testing
