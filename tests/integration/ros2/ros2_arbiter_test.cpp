// "Nothing else changes": a ROS 2 robot (pbi-robot kind ros2 + pbi-ros2-standin)
// and the simulated Cye under one pbi-arbiter, each its own process. A two-Goto task for
// the ROS 2 robot runs primitive by primitive with the arbiter's heartbeats and ends
// COMPLETE with the stand-in at the last point; the Cye moves on its own task meanwhile;
// a Vacuum for the ROS 2 robot is refused by the arbiter from its capabilities.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "messages.hpp"
#include "robot_watch.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

int ros_domain() { return 150 + static_cast<int>(::getpid() % 80); }

msg::PrimitiveCall go(double x, double y) { return msg::primitive_call("Goto", {msg::point_parameter("position", x, y)}); }

class Ros2Arbiter : public ::testing::Test {
protected:
    void SetUp() override
    {
        standin_ = &rig_.start("pbi-ros2-standin", {"--namespace", ns_, "--domain", std::to_string(ros_domain())});
        ASSERT_TRUE(standin_->wait_for_line("READY", 20s));
        rig_.start("pbi-arbiter", {"--config", rig_.write("arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") +
                                                                             "\nheartbeat_period: 0.1\nlog_level: warn\n")});
        rig_.start("pbi-robot", {"--config", rig_.write("cye.yaml", "world: " + ServiceRig::deploy("worlds/lab.world") +
                                                                        "\ntime_scale: 4\nlog_level: warn\n"),
                                 "--robot-id", "cye"});
        tb3_ = &rig_.start_logged("pbi-robot", {"--config", rig_.write("tb3.yaml", "kind: ros2\nlog_level: info\nros2:\n  domain_id: " +
                                                                                      std::to_string(ros_domain()) + "\n  namespace: " +
                                                                                      ns_ + "\n  odom_timeout: 1.0\n"),
                                                "--robot-id", "tb3"});
        for (const char* id : {"cye", "tb3"}) {
            ASSERT_TRUE(statuses_.find([&](const msg::ArbitrationStatus& s) { return s.robot_id() == id; }, 30s)) << id;
            ASSERT_TRUE(reaches(states_, id, [](const msg::RobotState&) { return true; }, 20s)) << id;
        }
        ASSERT_TRUE(requests_.wait_for_matched(1, 20s));
    }

    void submit(const std::string& robot, const std::string& id, const std::string& task, std::vector<msg::PrimitiveCall> prims)
    {
        ASSERT_TRUE(requests_.write(task_request(id, task).robot(robot).primitives(prims)));
    }

    const std::string ns_ = "/pbi_arbiter_" + std::to_string(::getpid());
    ServiceRig rig_{"ros2-arbiter"};
    Process* standin_ = nullptr;
    Process* tb3_ = nullptr;  // its log is read: it says when its first odometry is in
    bus::Publisher<msg::TaskRequest>& requests_ = rig_.publisher(bus::topics::kTaskRequest);
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
};

TEST_F(Ros2Arbiter, ARos2RobotAndTheCyeUnderOneArbiter)
{
    // A Vacuum refusal by the arbiter needs no odometry. A Goto does: before its first
    // odometry the ROS 2 robot refuses motion, which would end the task at once, so the
    // test waits for pbi-robot's "first odometry" line.
    submit("tb3", "v1", "Vacuum", {msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")})});
    auto d = decision(statuses_, "tb3", "v1");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->last_outcome(), msg::ARBITRATION_REJECT);
    EXPECT_NE(d->last_reason().find("robot 'tb3' (ros2) cannot do primitive 0 'Vacuum'"), std::string::npos)
        << d->last_reason();
    ASSERT_TRUE(tb3_->wait_for_line("first odometry", 30s)) << "pbi-robot tb3 logged no odometry from the stand-in";

    const msg::RobotState cye0 = newest(states_, "cye");
    submit("tb3", "t1", "Goto", {go(0.5, 0.2), go(0.2, -0.3)});
    submit("cye", "c1", "Goto", {go(1.0, 0.5)});
    const auto done = statuses_.find([](const msg::ArbitrationStatus& s) {
        return s.robot_id() == "tb3" && s.last_request_id() == "t1" && s.last_outcome() == msg::ARBITRATION_COMPLETE;
    }, 60s);
    ASSERT_TRUE(done) << "the ROS 2 robot's task did not complete";
    EXPECT_TRUE(reaches(states_, "cye", [](const msg::RobotState& s) { return distance(s, 1.0, 0.5) < 0.1; }, 60s));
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
