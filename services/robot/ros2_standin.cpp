// pbi-ros2-standin: a stand-in ROS 2 mobile robot, for trying and testing pbi-robot's
// "ros2" kind without ROS. It behaves on the wire as a ROS 2 base driver does (e.g.
// turtlebot3_node): subscribes geometry_msgs/msg/Twist (--stamped: TwistStamped) on <ns>/cmd_vel and publishes
// nav_msgs/msg/Odometry on <ns>/odom (frame "odom", child --child-frame, "base_footprint")
// at --rate Hz, with ROS 2's DDS topic and type names and QoS, in ROS domain --domain, no
// partition. The robot is a unicycle that integrates the newest cmd_vel (clamped to its
// limits) exactly; it keeps the last command until a new one comes, as a TurtleBot3 does.
// Its clock is the wall clock plus --clock-offset s (odometry stamps); with --stamped and
// --cmd-vel-timeout T it brakes on a command stamped more than T s before its own time, as
// ros2_control's diff drive does with cmd_vel_timeout.
//
// stdout, for tests: "READY <odom topic> <cmd_vel topic>" once, "pose x=.. y=.. yaw=.. v=.. w=.."
// twice a second, "stale cmd_vel age=.. s" on the first command it brakes on, "final x=..
// y=.. yaw=.." at exit (SIGINT / SIGTERM, exit 0; a bad domain or name exits 2,
// app::run_service).
#include <poll.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>

#include <CLI/CLI.hpp>

#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/ros2.hpp"

using namespace pbi;

namespace {

int64_t system_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

struct Unicycle {
    double x = 0, y = 0, yaw = 0;
    // Exact integration of constant (v, w) over dt: an arc, or a line when w is ~0.
    void advance(double v, double w, double dt)
    {
        if (std::abs(w) < 1e-9) {
            x += v * std::cos(yaw) * dt;
            y += v * std::sin(yaw) * dt;
        } else {
            const double yaw1 = yaw + w * dt;
            x += v / w * (std::sin(yaw1) - std::sin(yaw));
            y -= v / w * (std::cos(yaw1) - std::cos(yaw));
            yaw = yaw1;
        }
        yaw = std::remainder(yaw, 2 * M_PI);
    }
};

bus::ros2::Odometry odometry(const Unicycle& u, double v, double w, int64_t stamp_ns, const std::string& child_frame)
{
    bus::ros2::Odometry o;
    o.header().stamp().sec(static_cast<int32_t>(stamp_ns / 1'000'000'000));
    o.header().stamp().nanosec(static_cast<uint32_t>(stamp_ns % 1'000'000'000));
    o.header().frame_id("odom");
    o.child_frame_id(child_frame);
    o.pose().pose().position().x(u.x);
    o.pose().pose().position().y(u.y);
    o.pose().pose().orientation().z(std::sin(u.yaw / 2));
    o.pose().pose().orientation().w(std::cos(u.yaw / 2));
    std::array<double, 36> cov{};
    for (int i = 0; i < 6; ++i) {
        cov[static_cast<std::size_t>(i * 7)] = i < 2 || i == 5 ? 1e-3 : 1e6;  // x, y, yaw known; z, roll, pitch not
    }
    o.pose().covariance(cov);
    o.twist().twist().linear().x(v);
    o.twist().twist().angular().z(w);
    o.twist().covariance(cov);
    return o;
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-ros2-standin: a stand-in ROS 2 mobile robot (unicycle on cmd_vel, publishes odom)"};
    int domain = -1;
    std::string ns, odom_qos = "reliable", cmd_qos = "reliable";
    double rate = 30, max_linear = 0.22, max_angular = 2.84;
    bool stamped = false;
    std::string child_frame = "base_footprint";
    double clock_offset = 0, cmd_vel_timeout = 0;
    cli.add_option("--domain", domain, "ROS domain id (default ROS_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
    cli.add_option("--namespace", ns, "ROS namespace, e.g. /tb3_0 (default none)");
    cli.add_option("--rate", rate, "odometry rate, Hz")->check(CLI::Range(1.0, 1000.0));
    cli.add_option("--odom-qos", odom_qos, "odom writer: reliable (as turtlebot3_node) or best_effort (sensor data)")
        ->check(CLI::IsMember({"reliable", "best_effort"}));
    cli.add_option("--cmd-vel-qos", cmd_qos, "cmd_vel reader: reliable or best_effort")
        ->check(CLI::IsMember({"reliable", "best_effort"}));
    cli.add_flag("--stamped", stamped, "cmd_vel is geometry_msgs/TwistStamped (ros2_control's diff drive on Jazzy)");
    cli.add_option("--child-frame", child_frame, "odometry child_frame_id (default base_footprint, as a TurtleBot3)");
    cli.add_option("--clock-offset", clock_offset, "s added to the wall clock for this robot's own time (odometry stamps)");
    cli.add_option("--cmd-vel-timeout", cmd_vel_timeout,
                   "with --stamped: brake on a command stamped more than this many s before its own time (0: off)")
        ->check(CLI::NonNegativeNumber);
    cli.add_option("--max-linear", max_linear, "m/s, |linear.x| limit")->check(CLI::PositiveNumber);
    cli.add_option("--max-angular", max_angular, "rad/s, |angular.z| limit")->check(CLI::PositiveNumber);
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-ros2-standin", [&] {
        if (domain < 0) {
            domain = bus::ros2::domain_from_env(0);
        }
        const std::string odom_topic = bus::ros2::dds_topic_name(ns, "odom");
        const std::string cmd_topic = bus::ros2::dds_topic_name(ns, "cmd_vel");
        bus::Participant participant(bus::ros2::ros2_bus_config(domain, "pbi-ros2-standin"));
        std::mutex mutex;
        double v = 0, w = 0;  // guarded by mutex
        auto odom = bus::ros2::publisher<bus::ros2::Odometry>(participant, odom_topic, *bus::ros2::qos_from_name(odom_qos));
        auto on_twist = [&](const bus::ros2::Twist& t) {
            if (!std::isfinite(t.linear().x()) || !std::isfinite(t.angular().z())) {
                return;  // a base driver ignores what it cannot execute
            }
            std::lock_guard lock(mutex);
            v = std::clamp(t.linear().x(), -max_linear, max_linear);
            w = std::clamp(t.angular().z(), -max_angular, max_angular);
        };
        const bus::Intent cmd_intent = *bus::ros2::qos_from_name(cmd_qos);
        std::optional<bus::Subscriber<bus::ros2::Twist>> cmd;
        std::optional<bus::Subscriber<bus::ros2::TwistStamped>> cmd_stamped;
        const auto own_time_ns = [&] { return system_ns() + static_cast<int64_t>(clock_offset * 1e9); };
        bool told_stale = false;
        if (stamped) {
            cmd_stamped.emplace(bus::ros2::subscriber<bus::ros2::TwistStamped>(
                participant, cmd_topic, cmd_intent, [&](const bus::ros2::TwistStamped& t, const bus::SampleInfo& info) {
                    if (!info.valid_data) {
                        return;
                    }
                    const int64_t stamp = static_cast<int64_t>(t.header().stamp().sec()) * 1'000'000'000 +
                                          t.header().stamp().nanosec();
                    const double age = static_cast<double>(own_time_ns() - stamp) * 1e-9;
                    if (cmd_vel_timeout > 0 && age > cmd_vel_timeout) {
                        if (!told_stale) {
                            std::printf("stale cmd_vel age=%.3f s\n", age);
                            std::fflush(stdout);
                            told_stale = true;
                        }
                        bus::ros2::Twist zero;
                        on_twist(zero);  // brakes
                        return;
                    }
                    on_twist(t.twist());
                }));
        } else {
            cmd.emplace(bus::ros2::subscriber<bus::ros2::Twist>(
                participant, cmd_topic, cmd_intent, [&](const bus::ros2::Twist& t, const bus::SampleInfo& info) {
                    if (info.valid_data) {
                        on_twist(t);
                    }
                }));
        }
        std::cout << "READY " << odom_topic << ' ' << cmd_topic << " domain=" << domain << ' '
                  << bus::Participant::vendor() << (stamped ? " TwistStamped" : " Twist") << std::endl;

        Unicycle u;
        const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate));
        auto last = std::chrono::steady_clock::now();
        auto next = last + period;
        auto next_print = last;
        for (;;) {
            if (const int sig = stop.wait_for(std::max(next - std::chrono::steady_clock::now(),
                                                       std::chrono::steady_clock::duration::zero()));
                sig != 0) {
                break;
            }
            const auto now = std::chrono::steady_clock::now();
            double cv = 0, cw = 0;
            {
                std::lock_guard lock(mutex);
                cv = v;
                cw = w;
            }
            u.advance(cv, cw, std::chrono::duration<double>(now - last).count());
            last = now;
            next += period;
            if (next < now) {
                next = now + period;
            }
            if (auto st = odom.write(odometry(u, cv, cw, own_time_ns(), child_frame)); !st) {
                std::cerr << "pbi-ros2-standin: " << st.error().message() << '\n';
            }
            if (now >= next_print) {
                next_print = now + std::chrono::milliseconds(500);
                std::printf("pose x=%.4f y=%.4f yaw=%.4f v=%.3f w=%.3f\n", u.x, u.y, u.yaw, cv, cw);
                std::fflush(stdout);
            }
        }
        std::printf("final x=%.4f y=%.4f yaw=%.4f\n", u.x, u.y, u.yaw);
        std::fflush(stdout);
        return 0;
    });
}
