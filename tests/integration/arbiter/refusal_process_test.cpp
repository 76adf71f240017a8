// Issue 15: non-finite and absurd values are refused where they enter. pbi-arbiter and
// pbi-robot in their own processes: a TaskRequest with a NaN or infinite number is
// refused by the arbiter at its subscriber (counted, the first one logged with the field
// path), never decided or sent to the robot, and the arbiter goes on deciding; a Goto to
// 1e300 (finite) is refused by the robot (its entry gate), the robot does not move.
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "bus/bus.hpp"
#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr const char* kRobot = "yellow";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class Refusal : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("pbi-refusal-test-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
        std::ofstream(dir_ / "test.world") << "room -0.6 -2.5 6.4 2.5\n";
        std::ofstream(dir_ / "robot.yaml") << "world: test.world\ntime_scale: 4\ndeadman_timeout: 0.6\n"
                                              "map_period: 0.5\nlog_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n";
        std::ofstream(dir_ / "arbiter.yaml") << "policy: " << PBI_SOURCE_DIR << "/deploy/arbitration-policy.yaml\n"
                                             << "heartbeat_period: 0.1\nlog_level: warn\n";
        const std::string part = unique_partition();
        env_ = {part};
        ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);
        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("refusal-process-test"));
        requests_.emplace(participant_->publisher(bus::topics::kTaskRequest));
        statuses_.emplace(participant_->subscriber(
            bus::topics::kTaskStatus, [this](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
                std::lock_guard lock(m_);
                if (i.valid_data && s.robot_id() == kRobot) decisions_.push_back({s.last_request_id(), s.last_outcome()});
                cv_.notify_all();
            }));
        primitive_.emplace(participant_->subscriber(
            bus::topics::kPrimitiveStatus, [this](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) {
                std::lock_guard lock(m_);
                if (i.valid_data && s.robot_id() == kRobot) primitive_log_.push_back(s);
                cv_.notify_all();
            }));
        commands_.emplace(participant_->subscriber(
            bus::topics::kPrimitiveCommand, [this](const msg::PrimitiveCommand& c, const bus::SampleInfo& i) {
                std::lock_guard lock(m_);
                if (i.valid_data) commands_log_.push_back(c);
            }));
        // The arbiter's log (stderr) on the pipe the test reads.
        arbiter_ = std::make_unique<Process>(
            std::vector<std::string>{"/bin/sh", "-c",
                                     "exec '" + bin_dir() + "/pbi-arbiter' --config '" + (dir_ / "arbiter.yaml").string() +
                                         "' 2>&1"},
            env_);
        robot_ = std::make_unique<Process>(std::vector<std::string>{bin_dir() + "/pbi-robot", "--config",
                                                                    (dir_ / "robot.yaml").string(), "--robot-id", kRobot},
                                           env_);
        ASSERT_TRUE(wait_decision([](const auto&) { return true; }, 30s)) << "no ArbitrationStatus";
        ASSERT_TRUE(requests_->wait_for_matched(1, 20s));
    }
    void TearDown() override {
        if (arbiter_) {
            arbiter_->signal(SIGTERM);
            EXPECT_EQ(arbiter_->wait(10s), std::optional<int>(0)) << "pbi-arbiter did not exit cleanly";
        }
        robot_.reset();
        arbiter_.reset();
        statuses_.reset();
        primitive_.reset();
        commands_.reset();
        requests_.reset();
        participant_.reset();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    void submit(const std::string& id, std::vector<msg::PrimitiveCall> prims, long priority = 5) {
        msg::TaskRequest q;
        q.robot_id(kRobot);
        q.request_id(id);
        q.action(msg::TASK_EXECUTE);
        q.task(id);
        q.priority(priority);
        q.primitives(std::move(prims));
        q.source("test");
        ASSERT_TRUE(requests_->write(q));
    }
    using Decision = std::pair<std::string, msg::ArbitrationOutcome>;
    bool wait_decision(const std::function<bool(const Decision&)>& pred, std::chrono::milliseconds timeout) {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return std::any_of(decisions_.begin(), decisions_.end(), pred); });
    }
    bool decided(const std::string& id) {
        std::lock_guard lock(m_);
        return std::any_of(decisions_.begin(), decisions_.end(), [&](const Decision& d) { return d.first == id; });
    }

    fs::path dir_;
    std::vector<std::string> env_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Publisher<msg::TaskRequest>> requests_;
    std::optional<bus::Subscriber<msg::ArbitrationStatus>> statuses_;
    std::optional<bus::Subscriber<msg::PrimitiveStatus>> primitive_;
    std::optional<bus::Subscriber<msg::PrimitiveCommand>> commands_;
    std::unique_ptr<Process> arbiter_, robot_;
    std::mutex m_;
    std::condition_variable cv_;
    std::vector<Decision> decisions_;                   // guarded by m_
    std::vector<msg::PrimitiveStatus> primitive_log_;   // guarded by m_
    std::vector<msg::PrimitiveCommand> commands_log_;   // guarded by m_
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
    ASSERT_TRUE(wait_decision([](const Decision& d) { return d.first == "good-stop"; }, 20s));
    EXPECT_FALSE(decided("nan-goto"));
    for (int i = 0; i < 5; ++i) EXPECT_FALSE(decided("inf-move-" + std::to_string(i)));
    // The count at exit says six were refused.
    arbiter_->signal(SIGTERM);
    bool counted = false;
    while (auto l = arbiter_->read_line(10s)) {
        counted = counted || l->find("refused=6") != std::string::npos;
    }
    EXPECT_TRUE(counted) << "the arbiter's exit line should count the six refusals";
    EXPECT_EQ(arbiter_->wait(10s), std::optional<int>(0));
    arbiter_.reset();
    std::lock_guard lock(m_);
    for (const auto& c : commands_log_) {
        EXPECT_NE(c.call().primitive(), "Goto") << "a refused request reached the robot";
        EXPECT_NE(c.call().primitive(), "Move") << "a refused request reached the robot";
    }
}

TEST_F(Refusal, AGotoTo1e300IsRefusedAndTheRobotStays) {
    submit("far-goto", {msg::primitive_call("Goto", {msg::point_parameter("position", 1e300, 0)})});
    std::unique_lock lock(m_);
    const bool refused = cv_.wait_for(lock, 20s, [&] {
        return std::any_of(decisions_.begin(), decisions_.end(),
                           [](const Decision& d) { return d.first == "far-goto" && d.second == msg::ARBITRATION_REJECT; }) ||
               std::any_of(primitive_log_.begin(), primitive_log_.end(), [](const msg::PrimitiveStatus& s) {
                   return s.primitive() == "Goto" &&
                          (s.state() == msg::PRIMITIVE_REJECTED || s.state() == msg::PRIMITIVE_FAILED);
               });
    });
    ASSERT_TRUE(refused) << "a Goto to 1e300 was neither rejected by the arbiter nor by the robot";
    for (const auto& s : primitive_log_) {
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
