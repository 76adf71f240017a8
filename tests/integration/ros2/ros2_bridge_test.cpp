// Issue 14, the ROS 2 bridge: pbi-robot with `kind: ros2` and pbi-ros2-standin (a unicycle
// that speaks ROS 2's own DDS topics) in separate processes. The test drives pbi-robot as
// the arbiter would (PrimitiveCommand, heartbeats on pbi/task/status) and checks the
// stand-in's own pose (its stdout), not the bridge's belief. Each test has its own ROS
// namespace, so parallel runs never share rt/<ns>/cmd_vel.
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "bus/bus.hpp"
#include "bus/ros2.hpp"
#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr const char* kRobot = "rosbot";

// The ROS side of these tests: a domain away from PBI's (domain 0, busy with every other
// test), spread by pid; the namespace keeps runs that share a domain apart.
int ros_domain() { return 150 + static_cast<int>(::getpid() % 80); }

bool terminal(msg::PrimitiveState s)
{
    return s == msg::PRIMITIVE_SUCCEEDED || s == msg::PRIMITIVE_FAILED || s == msg::PRIMITIVE_PREEMPTED ||
           s == msg::PRIMITIVE_REJECTED;
}

struct StandinPose {
    double x = NAN, y = NAN, yaw = NAN, v = NAN, w = NAN;
};

// "pose x=.. y=.. yaw=.. v=.. w=.." or "final x=.. y=.. yaw=.."
std::optional<StandinPose> parse_pose(const std::string& line)
{
    StandinPose p;
    if (std::sscanf(line.c_str(), "pose x=%lf y=%lf yaw=%lf v=%lf w=%lf", &p.x, &p.y, &p.yaw, &p.v, &p.w) == 5 ||
        std::sscanf(line.c_str(), "final x=%lf y=%lf yaw=%lf", &p.x, &p.y, &p.yaw) == 3) {
        return p;
    }
    return std::nullopt;
}

class Ros2Bridge : public ::testing::Test {
protected:
    void SetUp() override
    {
        const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        ns_ = "/pbi_test_" + std::to_string(::getpid()) + "_" + std::to_string(++counter_);
        dir_ = fs::temp_directory_path() / ("pbi-ros2-test-" + std::to_string(::getpid()) + "-" + name);
        fs::create_directories(dir_);
        std::ofstream(dir_ / "robot.yaml") << "robot_id: other\nkind: ros2\nlog_level: info\ndeadman_timeout: 1.0\n"
                                              "ros2:\n  domain_id: " << ros_domain() << "\n  namespace: " << ns_ << "\n  odom_timeout: 1.0\n";
        const std::string part = unique_partition();
        env_ = {part};
        ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);
    }
    void TearDown() override
    {
        stop_heartbeats();
        robot_.reset();
        standin_.reset();
        participant_.reset();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    void start_standin(const std::string& program = "pbi-ros2-standin", std::vector<std::string> extra = {})
    {
        std::vector<std::string> argv{bin_dir() + "/" + program, "--namespace", ns_, "--domain",
                                      std::to_string(ros_domain()), "--rate", "30"};
        argv.insert(argv.end(), extra.begin(), extra.end());
        standin_ = std::make_unique<Process>(argv);
        const auto ready = standin_->wait_for_line("READY", 20s);
        ASSERT_TRUE(ready) << program << " did not start";
        EXPECT_NE(ready->find("rt" + ns_ + "/odom"), std::string::npos) << *ready;
    }

    void start_robot()
    {
        robot_ = std::make_unique<Process>(std::vector<std::string>{bin_dir() + "/pbi-robot", "--config",
                                                                    (dir_ / "robot.yaml").string(), "--robot-id", kRobot},
                                           env_);
        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("ros2-bridge-test"));
        commands_.emplace(participant_->publisher(bus::topics::kPrimitiveCommand));
        heartbeat_.emplace(participant_->publisher(bus::topics::kTaskStatus));
        statuses_.emplace(participant_->subscriber(bus::topics::kPrimitiveStatus,
                                                   [this](const msg::PrimitiveStatus& s, const bus::SampleInfo&) {
                                                       std::lock_guard lock(m_);
                                                       status_log_.push_back(s);
                                                       cv_.notify_all();
                                                   }));
        states_.emplace(participant_->subscriber(bus::topics::kRobotState,
                                                 [this](const msg::RobotState& s, const bus::SampleInfo&) {
                                                     std::lock_guard lock(m_);
                                                     if (s.robot_id() == kRobot) {
                                                         state_ = s;
                                                         ++state_count_;
                                                     }
                                                 }));
        auto caps = participant_->subscriber(bus::topics::kRobotCapabilities);
        auto c = caps.wait_for_sample(60s);  // generous: a loaded 2-core CI machine once took > 20 s
        // (pbi-robot logs at info here: its "active" line shows whether it got that far.)
        ASSERT_TRUE(c) << "no RobotCapabilities from pbi-robot, which "
                       << (robot_->wait(0ms) ? "has exited" : "is still running");
        caps_ = *c;
        ASSERT_TRUE(commands_->wait_for_matched(1, 20s));
        ASSERT_TRUE(statuses_->wait_for_matched(1, 20s));
        start_heartbeats();
    }

    void send(const std::string& id, const std::string& primitive, std::vector<msg::Parameter> params = {})
    {
        msg::PrimitiveCommand c;
        c.robot_id(kRobot);
        c.command_id(id);
        c.request_id("test");
        msg::PrimitiveCall call;
        call.primitive(primitive);
        call.parameters(std::move(params));
        c.call(call);
        ASSERT_TRUE(commands_->write(c));
    }

    std::optional<msg::PrimitiveStatus> wait_status(const std::string& id,
                                                    std::function<bool(const msg::PrimitiveStatus&)> pred,
                                                    std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        std::optional<msg::PrimitiveStatus> found;
        cv_.wait_for(lock, timeout, [&] {
            for (const auto& s : status_log_) {
                if (s.command_id() == id && pred(s)) {
                    found = s;
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    msg::PrimitiveStatus wait_end(const std::string& id, std::chrono::milliseconds timeout = 60s)
    {
        auto s = wait_status(id, [](const msg::PrimitiveStatus& x) { return terminal(x.state()); }, timeout);
        if (!s) {
            msg::PrimitiveStatus none;
            none.message("no terminal status within the timeout");
            none.state(msg::PRIMITIVE_RUNNING);
            return none;
        }
        return *s;
    }
    // Sends a motion primitive once the bridge has odometry from the stand-in (before it
    // has, the bridge refuses motion); returns the command id that was accepted.
    std::string send_motion(const std::string& id, const std::string& primitive, std::vector<msg::Parameter> params = {})
    {
        for (int attempt = 0; attempt < 80; ++attempt) {
            const std::string cid = attempt == 0 ? id : id + "-retry" + std::to_string(attempt);
            send(cid, primitive, params);
            const auto s = wait_status(
                cid, [](const msg::PrimitiveStatus& x) { return x.state() != msg::PRIMITIVE_RUNNING; }, 10s);
            if (!s || s->state() != msg::PRIMITIVE_REJECTED || s->message().find("no odometry") == std::string::npos) {
                return cid;
            }
            std::this_thread::sleep_for(250ms);
        }
        return id;
    }
    // Polls until `id` reaches a RUNNING status (the bridge really drives).
    bool wait_running(const std::string& id)
    {
        return wait_status(id, [](const msg::PrimitiveStatus& x) { return x.state() == msg::PRIMITIVE_RUNNING; }, 20s)
            .has_value();
    }
    // The stand-in's next pose line that satisfies `pred`.
    std::optional<StandinPose> standin_pose(std::function<bool(const StandinPose&)> pred, std::chrono::milliseconds timeout)
    {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left <= 0ms) {
                return std::nullopt;
            }
            const auto line = standin_->read_line(left);
            if (!line) {
                return std::nullopt;
            }
            if (auto p = parse_pose(*line); p && pred(*p)) {
                return p;
            }
        }
    }
    // Ends the stand-in and returns its final pose.
    std::optional<StandinPose> standin_final()
    {
        standin_->signal(SIGTERM);
        auto p = standin_pose([](const StandinPose& s) { return std::isnan(s.v); }, 10s);
        EXPECT_EQ(standin_->wait(10s), 0);
        return p;
    }
    msg::RobotState state()
    {
        std::lock_guard lock(m_);
        return state_;
    }

    void start_heartbeats()
    {
        beating_ = true;
        beat_thread_ = std::thread([this] {
            std::unique_lock lock(beat_m_);
            while (beating_) {
                msg::ArbitrationStatus s;
                s.robot_id(kRobot);
                msg::TaskSummary task;  // the commands' request: a heartbeat counts only for it
                task.request_id("test");
                s.running({task});
                heartbeat_->write(s);
                beat_cv_.wait_for(lock, 100ms, [&] { return !beating_; });
            }
        });
    }
    void stop_heartbeats()
    {
        {
            std::lock_guard lock(beat_m_);
            beating_ = false;
        }
        beat_cv_.notify_all();
        if (beat_thread_.joinable()) {
            beat_thread_.join();
        }
    }

    // Goto a point, then check where the stand-in really is.
    void goto_reaches_its_point()
    {
        const std::string id = send_motion("g1", "Goto", {msg::point_parameter("position", 0.6, 0.3)});
        const auto t0 = std::chrono::steady_clock::now();
        const auto end = wait_end(id, 40s);
        const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_EQ(end.state(), msg::PRIMITIVE_SUCCEEDED) << end.message();
        // The bridge's state comes from the stand-in's odometry.
        std::this_thread::sleep_for(200ms);
        const msg::RobotState s = state();
        EXPECT_NEAR(s.pose().x(), 0.6, 0.06);
        EXPECT_NEAR(s.pose().y(), 0.3, 0.06);
        // The end of motion sent a zero Twist: the stand-in stands still.
        const auto still = standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s);
        ASSERT_TRUE(still) << "the stand-in never stopped";
        const auto fin = standin_final();
        ASSERT_TRUE(fin);
        // The bridge stops within goal_tolerance (0.05 m) on odometry, then the robot coasts
        // at ~0.05 m/s until the zero Twist arrives: 3 cm allow 0.6 s of that on a loaded host.
        EXPECT_LE(std::hypot(fin->x - 0.6, fin->y - 0.3), 0.08);
        // 0.67 m at no more than 0.22 m/s, after turning 0.46 rad: at least 3 s.
        EXPECT_GE(took, std::hypot(0.6, 0.3) / 0.22 - 0.1);
        std::printf("ros2 Goto (0.6, 0.3) from the origin: %.2f s, the stand-in ends %.3f m from the goal\n", took,
                    std::hypot(fin->x - 0.6, fin->y - 0.3));
    }

    static inline int counter_ = 0;
    std::string ns_;
    fs::path dir_;
    std::vector<std::string> env_;
    std::unique_ptr<Process> standin_;
    std::unique_ptr<Process> robot_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Publisher<msg::PrimitiveCommand>> commands_;
    std::optional<bus::Publisher<msg::ArbitrationStatus>> heartbeat_;
    std::optional<bus::Subscriber<msg::PrimitiveStatus>> statuses_;
    std::optional<bus::Subscriber<msg::RobotState>> states_;
    msg::RobotCapabilities caps_;

    std::mutex m_;
    std::condition_variable cv_;
    std::vector<msg::PrimitiveStatus> status_log_;  // guarded by m_
    msg::RobotState state_;                         // guarded by m_
    long state_count_ = 0;                          // guarded by m_

    std::mutex beat_m_;
    std::condition_variable beat_cv_;
    bool beating_ = false;  // guarded by beat_m_
    std::thread beat_thread_;
};

TEST_F(Ros2Bridge, AdvertisesTheRos2PrimitivesAndRefusesMotionWithoutARobot)
{
    start_robot();
    EXPECT_EQ(caps_.robot_kind(), "ros2");
    std::vector<std::string> names;
    for (const auto& p : caps_.primitives()) {
        names.push_back(p.name());
    }
    EXPECT_EQ(names, (std::vector<std::string>{"Goto", "GoHome", "Move", "Turn", "Stop"}));
    send("g0", "Goto", {msg::point_parameter("position", 1, 0)});
    const auto end = wait_end("g0", 20s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_REJECTED);
    EXPECT_NE(end.message().find("no odometry"), std::string::npos) << end.message();
    EXPECT_NE(end.message().find("rt" + ns_ + "/odom"), std::string::npos) << end.message();
}

TEST_F(Ros2Bridge, GotoReachesItsPointOnTheStandin)
{
    start_standin();
    start_robot();
    goto_reaches_its_point();
}

TEST_F(Ros2Bridge, StopStopsTheStandin)
{
    start_standin();
    start_robot();
    const std::string m1 =
        send_motion("m1", "Move", {msg::scalar_parameter("velocity", 0.1), msg::scalar_parameter("duration", 20.0)});
    ASSERT_TRUE(wait_running(m1));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.v > 0.09; }, 5s)) << "the stand-in never moved";
    send("s1", "Stop");
    EXPECT_EQ(wait_end(m1, 10s).state(), msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(wait_end("s1", 10s).state(), msg::PRIMITIVE_SUCCEEDED);
    const auto still = standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s);
    ASSERT_TRUE(still) << "the stand-in still moves after Stop";
    const auto later = standin_pose([](const StandinPose&) { return true; }, 5s);
    ASSERT_TRUE(later);
    EXPECT_EQ(later->x, still->x);  // it stays where it stopped
    EXPECT_GT(still->x, 0.0);  // it had moved forward
}

TEST_F(Ros2Bridge, OdometrySilenceHaltsTheBridge)
{
    start_standin();
    start_robot();
    const std::string g2 = send_motion("g2", "Goto", {msg::point_parameter("position", 3.0, 0.0)});
    ASSERT_TRUE(wait_running(g2));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.v > 0.1; }, 10s)) << "the stand-in never moved";
    standin_->signal(SIGSTOP);  // the robot's odometry goes silent (and it hears nothing)
    const auto end = wait_end(g2, 10s);
    standin_->signal(SIGCONT);
    ASSERT_EQ(end.state(), msg::PRIMITIVE_FAILED) << end.message();
    EXPECT_NE(end.message().find("odometry silent"), std::string::npos) << end.message();
    // The zero Twist sent on halt is reliable: the stand-in gets it once it runs again.
    EXPECT_TRUE(standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s))
        << "the stand-in kept driving after the halt";
}

// A base that takes TwistStamped on cmd_vel (ros2_control's diff drive on Jazzy) and
// publishes odom best-effort.
TEST_F(Ros2Bridge, StampedCmdVelAndBestEffortOdometry)
{
    std::ofstream(dir_ / "robot.yaml", std::ios::app) << "  cmd_vel_stamped: true\n";
    start_standin("pbi-ros2-standin", {"--stamped", "--odom-qos", "best_effort"});
    start_robot();
    goto_reaches_its_point();
}

// The PBI deadman (no arbiter heartbeat) and pbi-robot's own exit both end in a zero Twist.
TEST_F(Ros2Bridge, DeadmanAndShutdownStopTheStandin)
{
    start_standin();
    start_robot();
    const std::string m1 =
        send_motion("m1", "Move", {msg::scalar_parameter("velocity", 0.1), msg::scalar_parameter("duration", 30.0)});
    ASSERT_TRUE(wait_running(m1));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.v > 0.09; }, 5s)) << "the stand-in never moved";
    stop_heartbeats();
    const auto end = wait_end(m1, 10s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_FAILED);
    EXPECT_NE(end.message().find("deadman"), std::string::npos) << end.message();
    EXPECT_TRUE(standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s))
        << "the stand-in kept driving after the deadman";

    start_heartbeats();
    const std::string t1 =
        send_motion("t1", "Turn", {msg::scalar_parameter("angular_velocity", 0.5), msg::scalar_parameter("duration", 30.0)});
    ASSERT_TRUE(wait_running(t1));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.w > 0.4; }, 5s)) << "the stand-in never turned";
    robot_->signal(SIGTERM);
    EXPECT_EQ(robot_->wait(20s), 0);
    EXPECT_TRUE(standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s))
        << "the stand-in kept turning after pbi-robot exited";
}

// A robot whose odometry is garbage (NaN pose) is treated as one without odometry: motion
// is refused with the reason, and pbi-robot goes on running.
TEST_F(Ros2Bridge, MalformedOdometryIsNoOdometry)
{
    start_robot();
    bus::Participant fake(bus::ros2::ros2_bus_config(ros_domain(), "ros2-bridge-test-fake-robot"));
    auto odom = bus::ros2::publisher<bus::ros2::Odometry>(fake, bus::ros2::dds_topic_name(ns_, "odom"),
                                                          bus::Intent::kRos2Default);
    ASSERT_TRUE(odom.wait_for_matched(1, 20s));
    bus::ros2::Odometry o;
    o.pose().pose().position().x(std::nan(""));
    o.pose().pose().orientation().w(1);
    for (int i = 0; i < 10; ++i) {
        ASSERT_TRUE(odom.write(o));
        std::this_thread::sleep_for(20ms);
    }
    send("g3", "Goto", {msg::point_parameter("position", 1, 0)});
    const auto end = wait_end("g3", 20s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_REJECTED);
    EXPECT_NE(end.message().find("no odometry"), std::string::npos) << end.message();
    EXPECT_FALSE(robot_->wait(200ms)) << "pbi-robot exited";
}

#ifdef PBI_ROS2_CROSS_VENDOR
// The bridge on this build's vendor, the stand-in on the other one: what a ROS 2 robot on
// another rmw (rmw_fastrtps_cpp or rmw_cyclonedds_cpp) sees.
TEST_F(Ros2Bridge, CrossVendorGotoReachesItsPoint)
{
    const std::string other = std::string(bus::Participant::vendor()) == "fastdds" ? "cyclonedds" : "fastdds";
    start_standin("pbi-ros2-standin-" + other);
    start_robot();
    goto_reaches_its_point();
}
#endif

}  // namespace
}  // namespace pbi::testing
