// Non-finite and absurd values are refused where they enter pbi-robot
// (services/robot/include/robot_service/entry_gate.hpp). pbi-robot in its own process: a
// Goto to NaN, a Move at 1e9 m/s and a Goto to 1e300 are refused at its subscriber
// (counted, the first refusal of each kind logged with the field path and value) and
// answered with PRIMITIVE_REJECTED naming the field; an obstacle with a 1e300 corner is
// refused and never placed; the robot does not move for any of them, then drives a sane
// Goto to its goal, and its exit line counts every refusal.
#include <signal.h>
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

bool terminal(msg::PrimitiveState s)
{
    return s == msg::PRIMITIVE_SUCCEEDED || s == msg::PRIMITIVE_FAILED || s == msg::PRIMITIVE_PREEMPTED ||
           s == msg::PRIMITIVE_REJECTED;
}

class RobotGate : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() / ("pbi-robot-gate-test-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
        std::ofstream(dir_ / "test.world") << "room -0.6 -2.5 6.4 2.5\n";
        // A long deadman: the test sends no heartbeats.
        std::ofstream(dir_ / "robot.yaml") << "world: test.world\ntime_scale: 4\ndeadman_timeout: 30\n"
                                              "map_period: 0.5\nlog_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n";
        const std::string part = unique_partition();
        ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);
        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("robot-gate-test"));
        commands_.emplace(participant_->publisher(bus::topics::kPrimitiveCommand));
        obstacles_.emplace(participant_->publisher(bus::topics::kSimObstacle));
        statuses_.emplace(participant_->subscriber(
            bus::topics::kPrimitiveStatus, [this](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) {
                std::lock_guard lock(m_);
                if (i.valid_data && s.robot_id() == kRobot) status_log_.push_back(s);
                cv_.notify_all();
            }));
        states_.emplace(participant_->subscriber(bus::topics::kRobotState,
                                                 [this](const msg::RobotState& s, const bus::SampleInfo& i) {
                                                     std::lock_guard lock(m_);
                                                     if (i.valid_data && s.robot_id() == kRobot) state_ = s;
                                                     cv_.notify_all();
                                                 }));
        // The robot's log (stderr) on the pipe the test reads.
        robot_ = std::make_unique<Process>(
            std::vector<std::string>{"/bin/sh", "-c",
                                     "exec '" + bin_dir() + "/pbi-robot' --config '" + (dir_ / "robot.yaml").string() +
                                         "' --robot-id " + kRobot + " 2>&1"},
            std::vector<std::string>{part});
        auto caps = participant_->subscriber(bus::topics::kRobotCapabilities);
        ASSERT_TRUE(caps.wait_for_sample(30s)) << "no RobotCapabilities from pbi-robot";
        ASSERT_TRUE(commands_->wait_for_matched(1, 20s));
        ASSERT_TRUE(obstacles_->wait_for_matched(1, 20s));
        ASSERT_TRUE(statuses_->wait_for_matched(1, 20s));
    }
    void TearDown() override
    {
        robot_.reset();
        statuses_.reset();
        states_.reset();
        commands_.reset();
        obstacles_.reset();
        participant_.reset();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    void send(const std::string& id, msg::PrimitiveCall call)
    {
        msg::PrimitiveCommand c;
        c.robot_id(kRobot);
        c.command_id(id);
        c.call(std::move(call));
        ASSERT_TRUE(commands_->write(c));
    }
    msg::PrimitiveStatus wait_end(const std::string& id, std::chrono::milliseconds timeout = 30s)
    {
        std::unique_lock lock(m_);
        msg::PrimitiveStatus found;
        found.state(msg::PRIMITIVE_RUNNING);
        found.message("no terminal status within the timeout");
        cv_.wait_for(lock, timeout, [&] {
            for (const auto& s : status_log_) {
                if (s.command_id() == id && terminal(s.state())) {
                    found = s;
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    std::optional<msg::RobotState> state()
    {
        std::lock_guard lock(m_);
        return state_;
    }

    fs::path dir_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Publisher<msg::PrimitiveCommand>> commands_;
    std::optional<bus::Publisher<msg::SimObstacle>> obstacles_;
    std::optional<bus::Subscriber<msg::PrimitiveStatus>> statuses_;
    std::optional<bus::Subscriber<msg::RobotState>> states_;
    std::unique_ptr<Process> robot_;
    std::mutex m_;
    std::condition_variable cv_;
    std::vector<msg::PrimitiveStatus> status_log_;  // guarded by m_
    std::optional<msg::RobotState> state_;          // guarded by m_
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
    ASSERT_TRUE(obstacles_->write(o));
    line = robot_->wait_for_line("refused kind=pbi::msg::SimObstacle count=1", 20s);
    ASSERT_TRUE(line) << "no obstacle refusal logged";
    EXPECT_NE(line->find("x_max = 1e+300 beyond"), std::string::npos) << *line;

    // Nothing ran, nothing moved. The refusals can all come back before this reader has
    // its first RobotState (DDS matches it apart from the command and status readers; a
    // clean-clone run on Cyclone got here in 0.26 s without one), so it waits for one.
    {
        std::unique_lock lock(m_);
        cv_.wait_for(lock, 20s, [&] { return state_.has_value(); });
        for (const auto& x : status_log_) EXPECT_NE(x.state(), msg::PRIMITIVE_RUNNING) << x.command_id();
        ASSERT_TRUE(state_) << "no RobotState within 20 s";
        EXPECT_LT(std::hypot(state_->pose().x(), state_->pose().y()), 0.01);
    }

    // Still working: a sane Goto reaches its goal (the refused obstacle would block it:
    // its box spans x 3 .. 1e300, y -1 .. 1).
    send("good-goto", msg::primitive_call("Goto", {msg::point_parameter("position", 4.5, 0)}));
    s = wait_end("good-goto", 60s);
    EXPECT_EQ(s.state(), msg::PRIMITIVE_SUCCEEDED) << s.message();
    const auto st = state();
    ASSERT_TRUE(st);
    EXPECT_LT(std::hypot(st->pose().x() - 4.5, st->pose().y()), 0.2) << st->pose().x() << ", " << st->pose().y();

    // The exit line counts the four refusals.
    robot_->signal(SIGTERM);
    bool counted = false;
    while (auto l = robot_->read_line(10s)) {
        counted = counted || l->find("stopped refused=4") != std::string::npos;
    }
    EXPECT_TRUE(counted) << "pbi-robot's exit line should count the four refusals";
    EXPECT_EQ(robot_->wait(10s), std::optional<int>(0));
}

}  // namespace
}  // namespace pbi::testing
