// The "ros2" executor kind of pbi-robot: robot::Ros2Executor (common/robot) driven through
// bus::ros2::Ros2Link (common/bus: ROS 2's own DDS topics, no ROS installation).
#include "robot_service/ros2_kind.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include <spdlog/spdlog.h>

#include "app/log.hpp"

#include "bus/ros2.hpp"
#include "robot/ros2_executor.hpp"

namespace pbi::robot_service {

namespace {

// True the first time, then at most once per period: a condition that lasts is logged
// when it starts and at intervals, not at the control rate.
class Throttle {
public:
    explicit Throttle(std::chrono::seconds period) : period_(period) {}
    bool due()
    {
        const auto now = std::chrono::steady_clock::now();
        if (last_ && now - *last_ < period_) {
            return false;
        }
        last_ = now;
        return true;
    }

private:
    std::chrono::seconds period_;
    std::optional<std::chrono::steady_clock::time_point> last_;
};

// What the port checks in what arrives (ros2.odom_frame, ros2.base_frame, ros2.max_clock_skew).
struct LinkChecks {
    std::string odom_frame = "odom";            // Odometry header.frame_id
    std::string base_frame = "base_footprint";  // Odometry child_frame_id (TurtleBot3's; ros2_control's is base_link)
    double max_clock_skew = 0.5;                // s between odometry stamps and this host's clock
};

int64_t wall_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class LinkPort final : public robot::VelocityPort {
public:
    LinkPort(const bus::ros2::LinkConfig& config, LinkChecks checks) : link_(config), checks_(std::move(checks)) {}
    ~LinkPort() override
    {
        if (refused_ > 0) {
            spdlog::warn("stopped odometry_refused={} link={}", refused_, app::quoted(link_.describe()));
        }
    }

    void command(double v, double w) override
    {
        app::warn_if_failed(link_.send_velocity(v, w), link_.cmd_vel_topic());
        if ((v != 0 || w != 0) && link_.cmd_vel_subscribers() == 0 && unheard_.due()) {
            spdlog::warn("cmd_vel unheard topic={} v={:.3f} w={:.3f} reason=\"no subscriber reads PBI's {} on it: the "
                         "robot does not move (check ros2.namespace, ros2.cmd_vel_topic, the domain, cmd_vel_stamped)\"",
                         link_.cmd_vel_topic(), v, w, link_.cmd_vel_type());
        }
    }

    // Discovery is read once a second: a robot's reader of the other Twist type blocks motion.
    std::string command_blocked() override
    {
        if (const auto now = std::chrono::steady_clock::now(); now >= next_type_check_) {
            next_type_check_ = now + std::chrono::seconds(1);
            blocked_.clear();
            if (link_.cmd_vel_subscribers() == 0) {
                std::string others;
                for (const auto& o : link_.cmd_vel_readers_of_another_type()) {
                    others += (others.empty() ? "" : ", ") + o;
                }
                if (!others.empty()) {
                    blocked_ = link_.cmd_vel_topic() + " is read as " + others + ", not as the " + link_.cmd_vel_type() +
                               " PBI sends: set ros2.cmd_vel_stamped: " +
                               (link_.config().cmd_vel_stamped ? "false" : "true");
                }
            }
            if (!blocked_.empty() && mismatch_.due()) {
                spdlog::warn("cmd_vel type mismatch reason={}", app::quoted(blocked_));
            }
        }
        return blocked_;
    }

    std::optional<std::pair<uint64_t, robot::OdomReading>> odometry() override
    {
        const auto s = link_.latest_odometry();
        if (!s) {
            return std::nullopt;
        }
        if (s->count != checked_) {  // each new sample is checked once
            checked_ = s->count;
            reading_ = check(s->odom);
        }
        if (!reading_) {
            return std::nullopt;
        }
        if (!had_odometry_) {
            // Until now motion was refused ("no odometry"); a test or operator waits for this.
            spdlog::info("first odometry link={}", app::quoted(link_.describe()));
            had_odometry_ = true;
        }
        return std::make_pair(s->count, *reading_);
    }

    std::string odometry_refused() const override { return refused_why_; }
    std::string describe() const override { return link_.describe(); }

private:
    // The sample as a reading, or nullopt with the reason counted and logged.
    std::optional<robot::OdomReading> check(const bus::ros2::Odometry& o)
    {
        const auto& pose = o.pose().pose();
        const auto& q = pose.orientation();
        robot::OdomReading r;
        r.pose = {pose.position().x(), pose.position().y(), robot::yaw_from_quaternion(q.x(), q.y(), q.z(), q.w())};
        r.v = o.twist().twist().linear().x();
        r.w = o.twist().twist().angular().z();
        std::string why;
        if (o.header().frame_id() != checks_.odom_frame) {
            why = "frame_id '" + o.header().frame_id() + "', expected '" + checks_.odom_frame + "' (ros2.odom_frame)";
        } else if (o.child_frame_id() != checks_.base_frame) {
            why = "child_frame_id '" + o.child_frame_id() + "', expected '" + checks_.base_frame + "' (ros2.base_frame)";
        } else if (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) || !std::isfinite(r.pose.theta) ||
                   !std::isfinite(r.v) || !std::isfinite(r.w)) {
            why = "a pose or twist that is not finite";
        }
        if (!why.empty()) {
            ++refused_;
            refused_why_ = "odometry refused: " + why;
            if (why != logged_why_ || refusals_.due()) {
                logged_why_ = why;
                spdlog::warn("odometry refused count={} topic={} reason={}", refused_, link_.odom_topic(), app::quoted(why));
            }
            return std::nullopt;
        }
        refused_why_.clear();
        const int64_t stamp = static_cast<int64_t>(o.header().stamp().sec()) * 1'000'000'000 + o.header().stamp().nanosec();
        const double skew = static_cast<double>(stamp - wall_ns()) * 1e-9;
        if (std::abs(skew) > checks_.max_clock_skew && skew_.due()) {
            spdlog::warn("odometry clock skew_s={:.3f} limit_s={} stamp_source={} reason=\"the robot's odometry stamps and "
                         "this host's clock differ: a base that drops stale commands (ros2_control's cmd_vel_timeout) "
                         "ignores wall-stamped cmd_vel; set ros2.stamp_source: odom, or synchronise the clocks\"",
                         skew, checks_.max_clock_skew,
                         link_.config().stamp_source == bus::ros2::StampSource::kOdom ? "odom" : "wall");
        }
        return r;
    }

    bus::ros2::Ros2Link link_;
    const LinkChecks checks_;
    bool had_odometry_ = false;
    uint64_t checked_ = 0;                       // the count of the sample last checked
    std::optional<robot::OdomReading> reading_;  // its reading, when it was taken
    uint64_t refused_ = 0;
    std::string refused_why_;                    // why the newest sample was refused, "" when it was not
    std::string logged_why_;
    std::string blocked_;
    std::chrono::steady_clock::time_point next_type_check_{};
    Throttle unheard_{std::chrono::seconds(10)}, mismatch_{std::chrono::seconds(10)}, refusals_{std::chrono::seconds(10)},
        skew_{std::chrono::seconds(30)};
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

std::unique_ptr<robot::Executor> make_ros2_executor(app::ConfigFile& file, const std::string& robot_id)
{
    bus::ros2::LinkConfig link;
    link.node_name = bus::ros2::node_name_for(robot_id);
    int domain = -1;
    file.read("ros2.domain_id", domain, {.min = -1, .max = 232});
    file.read("ros2.namespace", link.ros_namespace);
    file.read("ros2.cmd_vel_topic", link.cmd_vel);
    file.read("ros2.odom_topic", link.odom);
    link.cmd_vel_qos = read_qos(file, "ros2.cmd_vel_qos", link.cmd_vel_qos);
    link.odom_qos = read_qos(file, "ros2.odom_qos", link.odom_qos);
    file.read("ros2.cmd_vel_stamped", link.cmd_vel_stamped);
    file.read("ros2.cmd_vel_frame", link.cmd_vel_frame);
    std::string stamp_source = "wall";
    file.read("ros2.stamp_source", stamp_source);
    if (stamp_source == "odom") {
        link.stamp_source = bus::ros2::StampSource::kOdom;
    } else if (stamp_source != "wall") {
        throw app::ConfigError(file.where("ros2.stamp_source") + "expected wall or odom, got \"" + stamp_source + "\"");
    }
    LinkChecks checks;
    file.read("ros2.odom_frame", checks.odom_frame);
    file.read("ros2.base_frame", checks.base_frame);
    file.read("ros2.max_clock_skew", checks.max_clock_skew, {.min = 0.001, .max = 1e9});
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
    auto port = std::make_unique<LinkPort>(link, checks);
    spdlog::info("ros2 link {}", port->describe());
    return std::make_unique<robot::Ros2Executor>(std::move(port), params);
}

}  // namespace

void register_ros2_kind(const std::string& robot_id)
{
    robot::register_executor("ros2", [robot_id](app::ConfigFile& file, const std::string&) {
        return make_ros2_executor(file, robot_id);
    });
}

}  // namespace pbi::robot_service
