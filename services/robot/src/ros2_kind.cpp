// The "ros2" executor kind of pbi-robot: robot::Ros2Executor (common/robot) driven through
// bus::ros2::Ros2Link (common/bus: ROS 2's own DDS topics, no ROS installation).
#include "robot_service/ros2_kind.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "bus/ros2.hpp"
#include "robot/ros2_executor.hpp"

namespace pbi::robot_service {

namespace {

class LinkPort final : public robot::VelocityPort {
public:
    explicit LinkPort(const bus::ros2::LinkConfig& config) : link_(config) {}

    void command(double v, double w) override
    {
        if (auto st = link_.send_velocity(v, w); !st) {
            spdlog::warn("cmd_vel write failed reason=\"{}\"", st.error().message());
        }
    }

    std::optional<std::pair<uint64_t, robot::OdomReading>> odometry() override
    {
        const auto s = link_.latest_odometry();
        if (!s) {
            return std::nullopt;
        }
        const auto& pose = s->odom.pose().pose();
        const auto& q = pose.orientation();
        robot::OdomReading r;
        r.pose = {pose.position().x(), pose.position().y(), robot::yaw_from_quaternion(q.x(), q.y(), q.z(), q.w())};
        r.v = s->odom.twist().twist().linear().x();
        r.w = s->odom.twist().twist().angular().z();
        if (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) || !std::isfinite(r.pose.theta) ||
            !std::isfinite(r.v) || !std::isfinite(r.w)) {
            return std::nullopt;  // a malformed sample is no odometry
        }
        if (!had_odometry_) {
            // Until now motion was refused ("no odometry"); a test or operator waits for this.
            spdlog::info("first odometry link={}", link_.describe());
            had_odometry_ = true;
        }
        return std::make_pair(s->count, r);
    }

    std::string describe() const override { return link_.describe(); }

private:
    bus::ros2::Ros2Link link_;
    bool had_odometry_ = false;
};

bus::Intent read_qos(app::ConfigFile& file, const std::string& key, bus::Intent fallback)
{
    std::string name;
    file.read(key, name);
    if (name.empty()) {
        return fallback;
    }
    if (auto q = bus::ros2::qos_from_name(name)) {
        return *q;
    }
    throw app::ConfigError(file.where(key) + "expected reliable or best_effort, got \"" + name + "\"");
}

std::unique_ptr<robot::Executor> make_ros2_executor(app::ConfigFile& file, const std::string&)
{
    bus::ros2::LinkConfig link;
    int domain = -1;
    file.read("ros2.domain_id", domain, {.min = -1, .max = 232});
    file.read("ros2.namespace", link.ros_namespace);
    file.read("ros2.cmd_vel_topic", link.cmd_vel);
    file.read("ros2.odom_topic", link.odom);
    link.cmd_vel_qos = read_qos(file, "ros2.cmd_vel_qos", link.cmd_vel_qos);
    link.odom_qos = read_qos(file, "ros2.odom_qos", link.odom_qos);
    file.read("ros2.cmd_vel_stamped", link.cmd_vel_stamped);
    file.read("ros2.cmd_vel_frame", link.cmd_vel_frame);
    robot::Ros2Params params = robot::read_ros2_params(file);
    double time_scale = 1.0;
    file.read("time_scale", time_scale);
    if (time_scale != 1.0) {
        throw app::ConfigError(file.where("time_scale") + "kind ros2 drives a real robot in real time: time_scale must be 1");
    }
    // Names and the domain are checked before the middleware starts, each naming its key.
    auto check = [&](const std::string& key, auto&& f) {
        try {
            f();
        } catch (const bus::ConfigError& e) {
            throw app::ConfigError(file.where(key) + e.what());
        }
    };
    check("ros2.namespace", [&] { (void)bus::ros2::dds_topic_name(link.ros_namespace, "odom"); });
    check("ros2.cmd_vel_topic", [&] { (void)bus::ros2::dds_topic_name(link.ros_namespace, link.cmd_vel); });
    check("ros2.odom_topic", [&] { (void)bus::ros2::dds_topic_name(link.ros_namespace, link.odom); });
    try {
        link.domain_id = domain >= 0 ? domain : bus::ros2::domain_from_env(0);
    } catch (const bus::ConfigError& e) {
        throw app::ConfigError(file.path() + ": ros2.domain_id -1: " + e.what());
    }
    auto port = std::make_unique<LinkPort>(link);
    spdlog::info("ros2 link {}", port->describe());
    return std::make_unique<robot::Ros2Executor>(std::move(port), params);
}

}  // namespace

void register_ros2_kind() { robot::register_executor("ros2", make_ros2_executor); }

}  // namespace pbi::robot_service
