// Non-finite and absurd values are refused where they enter. pbi-arbiter and pbi-robot in
// their own processes: a TaskRequest with a NaN or infinite number is refused by the
// arbiter at its subscriber (counted, the first one logged with the field path), never
// decided or sent to the robot, and the arbiter goes on deciding; a Goto to 1e300 (finite)
// is refused by the robot (its entry gate), the robot does not move.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "log_reads.hpp"
#include "messages.hpp"
#include "reader_log.hpp"
#include "robot_watch.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

constexpr const char* kRobot = "yellow";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class Refusal : public ::testing::Test {
protected:
    void SetUp() override {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\n");
        const std::string robot = rig_.write("robot.yaml", "world: test.world\ntime_scale: 4\ndeadman_timeout: 0.6\n"
                                                           "map_period: 0.5\nlog_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n");
        const std::string arbiter = rig_.write("arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") +
                                                                   "\nheartbeat_period: 0.1\nlog_level: warn\n");
        // The arbiter's log (stderr) on the pipe the test reads.
        arbiter_.emplace(logged_command("pbi-arbiter", {"--config", arbiter}), rig_.env());
        rig_.start("pbi-robot", {"--config", robot, "--robot-id", kRobot});
        ASSERT_TRUE(statuses_.find([](const msg::ArbitrationStatus& s) { return s.robot_id() == kRobot; }, 30s))
            << "no ArbitrationStatus";
        ASSERT_TRUE(requests_.wait_for_matched(1, 20s));
        ASSERT_TRUE(commands_.reader.wait_for_matched(1, 20s)) << "the arbiter's command writer";
    }
    void TearDown() override {
        if (arbiter_) {
            arbiter_->signal(SIGTERM);
            EXPECT_EQ(arbiter_->wait(10s), std::optional<int>(0)) << "pbi-arbiter did not exit cleanly";
        }
    }
    void submit(const std::string& id, const std::vector<msg::PrimitiveCall>& prims, int32_t priority = 5) {
        ASSERT_TRUE(requests_.write(task_request(id, id).robot(kRobot).priority(priority).primitives(prims)));
    }
    // Whether the arbiter has decided request `id` (any outcome).
    bool decided(const std::string& id) {
        return statuses_.last([&](const msg::ArbitrationStatus& s) { return s.robot_id() == kRobot && s.last_request_id() == id; })
            .has_value();
    }

    ServiceRig rig_{"refusal-process"};
    bus::Publisher<msg::TaskRequest>& requests_ = rig_.publisher(bus::topics::kTaskRequest);
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
    SampleLog<msg::PrimitiveStatus>& primitives_ = rig_.log(bus::topics::kPrimitiveStatus);
    // Proven matched in SetUp: "no refused request reached the robot" must be able to fail.
    ReaderLog<msg::PrimitiveCommand> commands_{rig_.bus(), bus::topics::kPrimitiveCommand};
    std::optional<Process> arbiter_;  // after the rig: stopped before the robot
};

TEST_F(Refusal, ANonFiniteTaskRequestIsRefusedCountedAndTheArbiterCarriesOn) {
    submit("nan-goto", {msg::primitive_call("Goto", {msg::point_parameter("position", kNaN, 0)})});
    const auto line = arbiter_->wait_for_line("refused kind=pbi::msg::TaskRequest count=1", 20s);
    ASSERT_TRUE(line) << "no refusal logged";
    EXPECT_NE(line->find("non-finite primitives[0].parameters[0].points[0].x"), std::string::npos) << *line;
    for (int i = 0; i < 5; ++i) {
        submit("inf-move-" + std::to_string(i),
               {msg::primitive_call("Move", {msg::scalar_parameter("velocity", kInf), msg::scalar_parameter("duration", 1)})});
    }
    // Still deciding: a good request after the bad ones is started.
    submit("good-stop", {msg::primitive_call("Stop")}, 10);
    ASSERT_TRUE(decision(statuses_, kRobot, "good-stop", 20s));
    EXPECT_FALSE(decided("nan-goto"));
    for (int i = 0; i < 5; ++i) EXPECT_FALSE(decided("inf-move-" + std::to_string(i)));
    // The count at exit says six were refused.
    EXPECT_TRUE(exit_line(*arbiter_, "refused=6")) << "the arbiter's exit line should count the six refusals";
    EXPECT_EQ(arbiter_->wait(10s), std::optional<int>(0));
    arbiter_.reset();
    for (const auto& c : take_all(commands_.log)) {
        EXPECT_NE(c.call().primitive(), "Goto") << "a refused request reached the robot";
        EXPECT_NE(c.call().primitive(), "Move") << "a refused request reached the robot";
    }
}

TEST_F(Refusal, AGotoTo1e300IsRefusedAndTheRobotStays) {
    submit("far-goto", {msg::primitive_call("Goto", {msg::point_parameter("position", 1e300, 0)})});
    // The arbiter answers every request: a REJECT, or a START that sends the Goto to the
    // robot, whose answer is then on pbi/primitive/status.
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    const auto left = [&] {
        return std::max(0ms, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
    };
    const auto d = decision(statuses_, kRobot, "far-goto", left());
    const bool refused =
        d && (d->last_outcome() == msg::ARBITRATION_REJECT ||
              primitives_.find([](const msg::PrimitiveStatus& s) {
                  return s.robot_id() == kRobot && s.primitive() == "Goto" &&
                         (s.state() == msg::PRIMITIVE_REJECTED || s.state() == msg::PRIMITIVE_FAILED);
              }, left()));
    ASSERT_TRUE(refused) << "a Goto to 1e300 was neither rejected by the arbiter nor by the robot";
    for (const auto& s : take_all(primitives_)) {
        if (s.robot_id() != kRobot) continue;
        EXPECT_NE(s.state(), msg::PRIMITIVE_RUNNING) << "the far Goto ran: " << s.message();
        if (s.primitive() == "Goto" && s.state() == msg::PRIMITIVE_REJECTED) {
            // pbi-robot's entry gate refuses it (the coordinate is absurd); its map check would too.
            EXPECT_TRUE(s.message().find("(position) = 1e+300 beyond") != std::string::npos ||
                        s.message().find("outside the robot's map") != std::string::npos)
                << s.message();
        }
    }
}

}  // namespace
}  // namespace pbi::testing
