// Issue 14, "nothing else changes": a ROS 2 robot (pbi-robot kind ros2 + pbi-ros2-standin)
// and the simulated Cye under one pbi-arbiter, each its own process. A two-Goto task for
// the ROS 2 robot runs primitive by primitive with the arbiter's heartbeats and ends
// COMPLETE with the stand-in at the last point; the Cye moves on its own task meanwhile;
// a Vacuum for the ROS 2 robot is refused by the arbiter from its capabilities.
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "bus/bus.hpp"
#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

int ros_domain() { return 150 + static_cast<int>(::getpid() % 80); }

msg::PrimitiveCall go(double x, double y) { return msg::primitive_call("Goto", {msg::point_parameter("position", x, y)}); }

class Ros2Arbiter : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() / ("pbi-ros2-arbiter-" + std::to_string(::getpid()));
        fs::create_directories(dir_);
        const std::string deploy = std::string(PBI_SOURCE_DIR) + "/deploy";
        ns_ = "/pbi_arbiter_" + std::to_string(::getpid());
        std::ofstream(dir_ / "cye.yaml") << "world: " << deploy << "/worlds/lab.world\ntime_scale: 4\nlog_level: warn\n";
        std::ofstream(dir_ / "tb3.yaml") << "kind: ros2\nlog_level: warn\nros2:\n  domain_id: " << ros_domain()
                                         << "\n  namespace: " << ns_ << "\n  odom_timeout: 1.0\n";
        std::ofstream(dir_ / "arbiter.yaml") << "policy: " << deploy << "/arbitration-policy.yaml\n"
                                             << "heartbeat_period: 0.1\nlog_level: warn\n";
        const std::string part = unique_partition();
        env_ = {part};
        ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);

        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("ros2-arbiter-test"));
        requests_.emplace(participant_->publisher(bus::topics::kTaskRequest));
        statuses_.emplace(participant_->subscriber(bus::topics::kTaskStatus,
                                                   [this](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
                                                       std::lock_guard lock(m_);
                                                       if (i.valid_data) status_log_.push_back(s);
                                                       cv_.notify_all();
                                                   }));
        states_.emplace(participant_->subscriber(bus::topics::kRobotState,
                                                 [this](const msg::RobotState& s, const bus::SampleInfo& i) {
                                                     std::lock_guard lock(m_);
                                                     if (i.valid_data) state_[s.robot_id()] = s;
                                                     cv_.notify_all();
                                                 }));
        standin_ = std::make_unique<Process>(std::vector<std::string>{
            bin_dir() + "/pbi-ros2-standin", "--namespace", ns_, "--domain", std::to_string(ros_domain())});
        ASSERT_TRUE(standin_->wait_for_line("READY", 20s));
        arbiter_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-arbiter", "--config", (dir_ / "arbiter.yaml").string()}, env_);
        cye_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-robot", "--config", (dir_ / "cye.yaml").string(), "--robot-id", "cye"},
            env_);
        tb3_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-robot", "--config", (dir_ / "tb3.yaml").string(), "--robot-id", "tb3"},
            env_);
        for (const char* id : {"cye", "tb3"}) {
            ASSERT_TRUE(wait_status([&](const msg::ArbitrationStatus& s) { return s.robot_id() == id; }, 30s)) << id;
            ASSERT_TRUE(wait_state(id, [](const msg::RobotState&) { return true; }, 20s)) << id;
        }
        ASSERT_TRUE(requests_->wait_for_matched(1, 20s));
    }
    void TearDown() override
    {
        for (auto* p : {&arbiter_, &cye_, &tb3_}) {
            if (*p) {
                (*p)->signal(SIGTERM);
                EXPECT_EQ((*p)->wait(10s), std::optional<int>(0));
            }
        }
        arbiter_.reset();
        cye_.reset();
        tb3_.reset();
        standin_.reset();
        statuses_.reset();
        states_.reset();
        requests_.reset();
        participant_.reset();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    void submit(const std::string& robot, const std::string& id, const std::string& task, std::vector<msg::PrimitiveCall> prims)
    {
        msg::TaskRequest q;
        q.robot_id(robot);
        q.request_id(id);
        q.action(msg::TASK_EXECUTE);
        q.task(task);
        q.priority(5);
        q.primitives(std::move(prims));
        q.source("test");
        ASSERT_TRUE(requests_->write(q));
    }
    std::optional<msg::ArbitrationStatus> wait_status(std::function<bool(const msg::ArbitrationStatus&)> pred,
                                                      std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        std::optional<msg::ArbitrationStatus> found;
        cv_.wait_for(lock, timeout, [&] {
            for (const auto& s : status_log_) {
                if (pred(s)) {
                    found = s;
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    bool wait_state(const std::string& robot, std::function<bool(const msg::RobotState&)> pred, std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return state_.count(robot) && pred(state_[robot]); });
    }
    msg::RobotState state(const std::string& robot)
    {
        std::lock_guard lock(m_);
        return state_[robot];
    }

    std::string ns_;
    fs::path dir_;
    std::vector<std::string> env_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Publisher<msg::TaskRequest>> requests_;
    std::optional<bus::Subscriber<msg::ArbitrationStatus>> statuses_;
    std::optional<bus::Subscriber<msg::RobotState>> states_;
    std::unique_ptr<Process> standin_, arbiter_, cye_, tb3_;

    std::mutex m_;
    std::condition_variable cv_;
    std::vector<msg::ArbitrationStatus> status_log_;  // guarded by m_
    std::map<std::string, msg::RobotState> state_;    // guarded by m_
};

double distance(const msg::RobotState& s, double x, double y) { return std::hypot(s.pose().x() - x, s.pose().y() - y); }

TEST_F(Ros2Arbiter, ARos2RobotAndTheCyeUnderOneArbiter)
{
    // The ROS 2 robot may not have odometry yet; its refusal would end the task at once, so
    // wait until its state has come from the stand-in (the pose is published either way;
    // a Vacuum refusal by the arbiter needs no odometry and comes first).
    submit("tb3", "v1", "Vacuum", {msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")})});
    auto d = wait_status([](const msg::ArbitrationStatus& s) { return s.robot_id() == "tb3" && s.last_request_id() == "v1"; }, 30s);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->last_outcome(), msg::ARBITRATION_REJECT);
    EXPECT_NE(d->last_reason().find("robot 'tb3' (ros2) cannot do primitive 0 'Vacuum'"), std::string::npos)
        << d->last_reason();
    std::this_thread::sleep_for(1s);  // the bridge's first odometry (30 Hz) is in

    const msg::RobotState cye0 = state("cye");
    submit("tb3", "t1", "Goto", {go(0.5, 0.2), go(0.2, -0.3)});
    submit("cye", "c1", "Goto", {go(1.0, 0.5)});
    const auto done = wait_status([](const msg::ArbitrationStatus& s) {
        return s.robot_id() == "tb3" && s.last_request_id() == "t1" && s.last_outcome() == msg::ARBITRATION_COMPLETE;
    }, 60s);
    ASSERT_TRUE(done) << "the ROS 2 robot's task did not complete";
    EXPECT_TRUE(wait_state("cye", [](const msg::RobotState& s) { return distance(s, 1.0, 0.5) < 0.1; }, 60s));
    EXPECT_GT(distance(cye0, 1.0, 0.5), 0.5);
    // Where the stand-in really is, from its own integration.
    standin_->signal(SIGTERM);
    std::optional<std::string> fin = standin_->wait_for_line("final", 10s);
    ASSERT_TRUE(fin);
    double x = NAN, y = NAN, yaw = NAN;
    ASSERT_EQ(std::sscanf(fin->c_str(), "final x=%lf y=%lf yaw=%lf", &x, &y, &yaw), 3) << *fin;
    EXPECT_LE(std::hypot(x - 0.2, y + 0.3), 0.08) << *fin;
}

}  // namespace
}  // namespace pbi::testing
