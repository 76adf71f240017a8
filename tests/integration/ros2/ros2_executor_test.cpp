// robot::Ros2Executor against a fake robot behind its VelocityPort: a unicycle integrated
// here, exactly, independently of the executor's own odometry bookkeeping. No DDS.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "robot/ros2_executor.hpp"

namespace pbi::robot {
namespace {

constexpr double kDt = 0.02;  // 50 Hz, the service's control rate

struct FakeRobot {
    double x = 0, y = 0, yaw = 0;  // odometry frame, the truth here
    double v = 0, w = 0;           // the last command
    uint64_t seq = 0;              // odometry samples published
    bool silent = false;
    std::string blocked;  // the port's command_blocked()
    std::string refused;  // the port's odometry_refused()
    int commands = 0;
    double max_abs_v = 0, max_abs_w = 0;

    void advance(double dt)
    {
        if (std::abs(w) < 1e-12) {
            x += v * std::cos(yaw) * dt;
            y += v * std::sin(yaw) * dt;
        } else {
            const double y1 = yaw + w * dt;
            x += v / w * (std::sin(y1) - std::sin(yaw));
            y -= v / w * (std::cos(y1) - std::cos(yaw));
            yaw = y1;
        }
        if (!silent) {
            ++seq;
        }
    }
};

class FakePort final : public VelocityPort {
public:
    explicit FakePort(std::shared_ptr<FakeRobot> r) : r_(std::move(r)) {}
    void command(double v, double w) override
    {
        r_->v = v;
        r_->w = w;
        ++r_->commands;
        r_->max_abs_v = std::max(r_->max_abs_v, std::abs(v));
        r_->max_abs_w = std::max(r_->max_abs_w, std::abs(w));
    }
    std::optional<std::pair<uint64_t, OdomReading>> odometry() override
    {
        if (r_->seq == 0) {
            return std::nullopt;
        }
        OdomReading o;
        o.pose = {r_->x, r_->y, std::remainder(r_->yaw, 2 * std::numbers::pi)};
        o.v = r_->v;
        o.w = r_->w;
        return std::make_pair(r_->seq, o);
    }
    std::string describe() const override { return "fake cmd_vel/odom"; }
    std::string command_blocked() override { return r_->blocked; }
    std::string odometry_refused() const override { return r_->refused; }

private:
    std::shared_ptr<FakeRobot> r_;
};

msg::PrimitiveCall call(const std::string& name, std::vector<msg::Parameter> params = {})
{
    msg::PrimitiveCall c;
    c.primitive(name);
    c.parameters(std::move(params));
    return c;
}

class Ros2ExecutorTest : public ::testing::Test {
protected:
    void make(Ros2Params p = {})
    {
        robot_ = std::make_shared<FakeRobot>();
        ex_ = std::make_unique<Ros2Executor>(std::make_unique<FakePort>(robot_), p);
    }
    // One odometry sample, as a robot that has just come up.
    void first_odometry() { robot_->advance(kDt); }
    // Steps until `id` ends or `seconds` pass; returns its last update.
    StatusUpdate run(const std::string& id, double seconds)
    {
        StatusUpdate last{id, "", msg::PRIMITIVE_RUNNING, 0, "did not end"};
        for (double t = 0; t < seconds; t += kDt) {
            robot_->advance(kDt);
            for (auto& u : ex_->step(kDt)) {
                all_.push_back(u);
                if (u.command_id == id) {
                    last = u;
                }
            }
            if (last.state != msg::PRIMITIVE_RUNNING) {
                elapsed_ = t + kDt;
                return last;
            }
        }
        elapsed_ = seconds;
        return last;
    }
    void steps(int n)
    {
        for (int i = 0; i < n; ++i) {
            robot_->advance(kDt);
            auto u = ex_->step(kDt);
            all_.insert(all_.end(), u.begin(), u.end());
        }
    }
    static msg::PrimitiveState state_of(const Updates& u, const std::string& id)
    {
        msg::PrimitiveState s = msg::PRIMITIVE_RUNNING;
        for (const auto& x : u) {
            if (x.command_id == id) {
                s = x.state;
            }
        }
        return s;
    }

    std::shared_ptr<FakeRobot> robot_;
    std::unique_ptr<Ros2Executor> ex_;
    Updates all_;
    double elapsed_ = 0;
};

TEST_F(Ros2ExecutorTest, AdvertisesTheMobilePrimitivesItCanRunFromOdometry)
{
    make();
    std::vector<std::string> names;
    for (const auto& p : ex_->primitives()) {
        names.push_back(p.name());
    }
    EXPECT_EQ(names, (std::vector<std::string>{"Goto", "GoHome", "Move", "Turn", "Stop"}));
    EXPECT_EQ(ex_->kind(), "ros2");
    msg::GridMap m;
    EXPECT_FALSE(ex_->fill_map(m));
}

TEST_F(Ros2ExecutorTest, RefusesMotionBeforeAnyOdometryAndSendsNothing)
{
    make();
    auto u = ex_->submit("c1", call("Goto", {msg::point_parameter("position", 1, 0)}));
    ASSERT_EQ(u.size(), 1u);
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_REJECTED);
    EXPECT_NE(u[0].message.find("no odometry"), std::string::npos) << u[0].message;
    EXPECT_EQ(robot_->commands, 0);
    EXPECT_FALSE(ex_->active());
}

TEST_F(Ros2ExecutorTest, NamesWhyTheOdometryWasRefusedWhenItRefusesMotion)
{
    make();
    robot_->refused = "odometry refused: child_frame_id 'base_link', expected 'base_footprint' (ros2.base_frame)";
    auto u = ex_->submit("c1", call("Goto", {msg::point_parameter("position", 1, 0)}));
    ASSERT_EQ(u.size(), 1u);
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_REJECTED);
    EXPECT_EQ(u[0].message, "Goto: no odometry from the robot yet on fake cmd_vel/odom (" + robot_->refused + ")");
}

// The port knows the robot cannot hear the commands (it reads cmd_vel as another type):
// motion is refused while it is so, and running motion fails at the next step with the
// reason and a zero Twist, not at the stall timeout.
TEST_F(Ros2ExecutorTest, ABlockedCommandLinkRefusesMotionAndFailsWhatRunsAtOnce)
{
    make();
    first_odometry();
    robot_->blocked = "rt/cmd_vel is read as geometry_msgs::msg::dds_::TwistStamped_ (robot)";
    auto u = ex_->submit("g0", call("Goto", {msg::point_parameter("position", 1, 0)}));
    ASSERT_EQ(u.size(), 1u);
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_REJECTED);
    EXPECT_EQ(u[0].message, "Goto: " + robot_->blocked);
    EXPECT_EQ(robot_->commands, 0);

    robot_->blocked.clear();
    EXPECT_EQ(state_of(ex_->submit("g1", call("Goto", {msg::point_parameter("position", 1, 0)})), "g1"),
              msg::PRIMITIVE_ACCEPTED);
    steps(10);
    ASSERT_GT(robot_->v, 0);
    robot_->blocked = "rt/cmd_vel is read as geometry_msgs::msg::dds_::TwistStamped_ (robot)";
    const StatusUpdate end = run("g1", 1);
    EXPECT_EQ(end.state, msg::PRIMITIVE_FAILED);
    EXPECT_EQ(end.message, robot_->blocked + ": stopped");
    EXPECT_NEAR(elapsed_, kDt, 1e-9);
    EXPECT_EQ(robot_->v, 0);
    EXPECT_EQ(robot_->w, 0);
    EXPECT_FALSE(ex_->active());
}

TEST_F(Ros2ExecutorTest, RefusesOutOfRangeParameters)
{
    make();
    first_odometry();
    auto u = ex_->submit("c1", call("Move", {msg::scalar_parameter("velocity", 1.0)}));  // > 0.22 m/s
    ASSERT_EQ(u.size(), 1u);
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_REJECTED);
    EXPECT_NE(u[0].message.find("velocity"), std::string::npos) << u[0].message;
    u = ex_->submit("c2", call("Goto", {msg::point_parameter("position", 80, 0)}));  // workspace 50 m
    EXPECT_EQ(u[0].state, msg::PRIMITIVE_REJECTED);
    EXPECT_EQ(robot_->commands, 0);
}

TEST_F(Ros2ExecutorTest, GotoReachesThePointWithinToleranceAndStops)
{
    make();
    first_odometry();
    auto u = ex_->submit("g", call("Goto", {msg::point_parameter("position", 1.2, 0.7)}));
    EXPECT_EQ(state_of(u, "g"), msg::PRIMITIVE_ACCEPTED);
    const StatusUpdate end = run("g", 60);
    ASSERT_EQ(end.state, msg::PRIMITIVE_SUCCEEDED) << end.message;
    // The fake robot's own pose, not the executor's belief.
    EXPECT_NEAR(robot_->x, 1.2, 0.05);
    EXPECT_NEAR(robot_->y, 0.7, 0.05);
    EXPECT_LE(std::hypot(robot_->x - 1.2, robot_->y - 0.7), ex_->params().goal_tolerance + 1e-9);
    // 1.39 m at no more than 0.22 m/s takes at least 6.3 s.
    EXPECT_GE(elapsed_, std::hypot(1.2, 0.7) / 0.22);
    EXPECT_LE(robot_->max_abs_v, 0.22 + 1e-12);
    EXPECT_LE(robot_->max_abs_w, 2.0 + 1e-12);
    steps(1);  // the end of motion sends a zero Twist
    EXPECT_EQ(robot_->v, 0);
    EXPECT_EQ(robot_->w, 0);
    EXPECT_FALSE(ex_->active());
}

TEST_F(Ros2ExecutorTest, GotoBehindTheRobotTurnsOnTheSpotFirst)
{
    make();
    first_odometry();
    ex_->submit("g", call("Goto", {msg::point_parameter("position", -1, 0.1)}));
    steps(1);
    EXPECT_EQ(robot_->v, 0);
    EXPECT_GT(robot_->w, 0);  // the goal is to the left-behind: counter-clockwise
    EXPECT_EQ(run("g", 60).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(robot_->x, -1, 0.05);
    EXPECT_NEAR(robot_->y, 0.1, 0.05);
}

TEST_F(Ros2ExecutorTest, StopPreemptsAndSendsAZeroTwistAtOnce)
{
    make();
    first_odometry();
    ex_->submit("g", call("Goto", {msg::point_parameter("position", 2, 0)}));
    steps(25);
    ASSERT_GT(robot_->v, 0);
    const auto u = ex_->submit("s", call("Stop"));
    EXPECT_EQ(state_of(u, "g"), msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(state_of(u, "s"), msg::PRIMITIVE_SUCCEEDED);
    EXPECT_EQ(robot_->v, 0);
    EXPECT_EQ(robot_->w, 0);
    const double x = robot_->x;
    steps(25);
    EXPECT_EQ(robot_->x, x);
}

TEST_F(Ros2ExecutorTest, OdometrySilenceHaltsWithTheReason)
{
    Ros2Params p;
    p.odom_timeout = 0.3;
    make(p);
    first_odometry();
    ex_->submit("g", call("Goto", {msg::point_parameter("position", 3, 0)}));
    steps(50);
    ASSERT_GT(robot_->v, 0);
    robot_->silent = true;
    const StatusUpdate end = run("g", 5);
    EXPECT_EQ(end.state, msg::PRIMITIVE_FAILED);
    EXPECT_NE(end.message.find("odometry silent"), std::string::npos) << end.message;
    EXPECT_GE(elapsed_, 0.3);
    EXPECT_LE(elapsed_, 0.3 + 3 * kDt);
    EXPECT_EQ(robot_->v, 0);
    EXPECT_EQ(robot_->w, 0);
    // Still silent: a new motion is refused.
    auto u = ex_->submit("m", call("Move", {msg::scalar_parameter("velocity", 0.1)}));
    EXPECT_EQ(state_of(u, "m"), msg::PRIMITIVE_REJECTED);
    // Odometry back: accepted again.
    robot_->silent = false;
    robot_->advance(kDt);
    u = ex_->submit("m2", call("Move", {msg::scalar_parameter("velocity", 0.1)}));
    EXPECT_EQ(state_of(u, "m2"), msg::PRIMITIVE_ACCEPTED);
}

TEST_F(Ros2ExecutorTest, SilenceWhileIdleHaltsNothing)
{
    make();
    first_odometry();
    robot_->silent = true;
    steps(100);
    EXPECT_EQ(robot_->commands, 0);  // an idle bridge leaves cmd_vel to others (teleop)
    EXPECT_TRUE(all_.empty());
}

TEST_F(Ros2ExecutorTest, MoveAndTurnAreTimedOverlays)
{
    make();
    first_odometry();
    ex_->submit("m", call("Move", {msg::scalar_parameter("velocity", 0.2), msg::scalar_parameter("duration", 2.0)}));
    const StatusUpdate end = run("m", 5);
    EXPECT_EQ(end.state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(elapsed_, 2.0, kDt + 1e-9);
    EXPECT_NEAR(robot_->x, 0.4, 0.2 * kDt + 1e-9);  // 0.2 m/s for 2 s
    steps(1);
    EXPECT_EQ(robot_->v, 0);

    ex_->submit("t", call("Turn", {msg::scalar_parameter("angular_velocity", 0.5)}));  // default 1 s
    EXPECT_EQ(run("t", 5).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(robot_->yaw, 0.5, 0.5 * kDt + 1e-9);
}

TEST_F(Ros2ExecutorTest, GoHomeReturnsToTheOdometryOriginOrTheConfiguredHome)
{
    make();
    first_odometry();
    ex_->submit("g", call("Goto", {msg::point_parameter("position", 0.8, -0.5)}));
    ASSERT_EQ(run("g", 60).state, msg::PRIMITIVE_SUCCEEDED);
    ex_->submit("h", call("GoHome"));
    ASSERT_EQ(run("h", 60).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_LE(std::hypot(robot_->x, robot_->y), 0.05 + 1e-9);

    Ros2Params p;
    p.home = Vec2{0.5, 0.5};
    make(p);
    first_odometry();
    ex_->submit("h", call("GoHome"));
    ASSERT_EQ(run("h", 60).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_LE(std::hypot(robot_->x - 0.5, robot_->y - 0.5), 0.05 + 1e-9);
}

TEST_F(Ros2ExecutorTest, GoalsAndStateAreInTheWorldFrameThroughOdomInWorld)
{
    Ros2Params p;
    p.odom_in_world = {1, 2, std::numbers::pi / 2};  // odometry x axis along world +y
    make(p);
    first_odometry();
    msg::RobotState s;
    ex_->fill_state(s);
    EXPECT_NEAR(s.pose().x(), 1, 1e-9);
    EXPECT_NEAR(s.pose().y(), 2, 1e-9);
    EXPECT_NEAR(s.pose().theta(), std::numbers::pi / 2, 1e-9);
    // World (1, 3) is odometry (1, 0): 1 m ahead in the odometry frame.
    ex_->submit("g", call("Goto", {msg::point_parameter("position", 1, 3)}));
    ASSERT_EQ(run("g", 60).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(robot_->x, 1, 0.05);
    EXPECT_NEAR(robot_->y, 0, 0.05);
    ex_->fill_state(s);
    EXPECT_NEAR(s.pose().x(), 1 - robot_->y, 1e-9);
    EXPECT_NEAR(s.pose().y(), 2 + robot_->x, 1e-9);
}

TEST_F(Ros2ExecutorTest, ANewGotoPreemptsTheRunningOne)
{
    make();
    first_odometry();
    ex_->submit("a", call("Goto", {msg::point_parameter("position", 2, 0)}));
    steps(10);
    const auto u = ex_->submit("b", call("Goto", {msg::point_parameter("position", 0, 1)}));
    EXPECT_EQ(state_of(u, "a"), msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(state_of(u, "b"), msg::PRIMITIVE_ACCEPTED);
    EXPECT_EQ(ex_->planned_path().command_id, "b");
    EXPECT_EQ(run("b", 60).state, msg::PRIMITIVE_SUCCEEDED);
}

TEST(Ros2Yaw, FromQuaternionMatchesTheAngleItWasMadeOf)
{
    for (double a : {0.0, 0.3, -1.2, 2.9, -3.1}) {
        EXPECT_NEAR(yaw_from_quaternion(0, 0, std::sin(a / 2), std::cos(a / 2)), a, 1e-12) << a;
    }
    // A quaternion with roll: yaw of rotation z(0.5) * x(0.4) is still 0.5.
    const double cz = std::cos(0.25), sz = std::sin(0.25), cx = std::cos(0.2), sx = std::sin(0.2);
    EXPECT_NEAR(yaw_from_quaternion(cz * sx, sz * sx, sz * cx, cz * cx), 0.5, 1e-12);
}

TEST(Ros2Config, BadHomeNamesTheFileLineAndKey)
{
    const auto path = std::filesystem::temp_directory_path() / ("pbi-ros2-cfg-" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path) << "kind: ros2\nros2:\n  home: [1]\n";
    app::ConfigFile f(path.string());
    try {
        read_ros2_params(f);
        FAIL() << "no error";
    } catch (const app::ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(path.string() + ":3"), std::string::npos) << m;
        EXPECT_NE(m.find("ros2.home"), std::string::npos) << m;
    }
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace pbi::robot
