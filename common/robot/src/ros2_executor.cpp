#include "robot/ros2_executor.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace pbi::robot {

namespace {

std::string fmt(double x, int decimals = 2)
{
    char b[48];
    std::snprintf(b, sizeof b, "%.*f", decimals, x);
    return b;
}

std::string at(Vec2 p)
{
    char b[64];
    std::snprintf(b, sizeof b, "(%.2f, %.2f)", p.x, p.y);
    return b;
}

double clamp_abs(double x, double limit) { return std::clamp(x, -limit, limit); }

std::vector<PrimitiveDef> make_definitions(const Ros2Params& p)
{
    auto spec = [](const std::string& name, std::vector<msg::ParameterSpec> params, const std::string& post,
                   const std::string& what) {
        msg::PrimitiveSpec s;
        s.name(name);
        s.parameters(std::move(params));
        s.postcondition(post);
        s.description(what);
        return s;
    };
    const std::string dur = "how long, s (optional, default " + fmt(p.move_duration, 1) + ")";
    return {
        {spec("Goto",
              {parameter_spec("position", msg::PARAMETER_POINT, "m", -p.workspace, p.workspace,
                              "the target in the world frame (z ignored); reached on odometry, no map")},
              "position", "drive straight to the position (go-to-goal on odometry; no obstacle avoidance)"),
         {}},
        {spec("GoHome", {}, "position", "drive back to the home position (the odometry origin unless configured)"), {}},
        {spec("Move",
              {parameter_spec("velocity", msg::PARAMETER_SCALAR, "m/s", -p.max_linear, p.max_linear,
                              "forward velocity added to the running primitive"),
               parameter_spec("duration", msg::PARAMETER_SCALAR, "s", 0, p.max_duration, dur)},
              "direction", "apply additional velocity v to the robot"),
         {"duration"}},
        {spec("Turn",
              {parameter_spec("angular_velocity", msg::PARAMETER_SCALAR, "rad/s", -p.max_angular, p.max_angular,
                              "angular velocity added, counter-clockwise positive"),
               parameter_spec("duration", msg::PARAMETER_SCALAR, "s", 0, p.max_duration, dur)},
              "direction", "apply additional angular velocity w to the robot"),
         {"duration"}},
        {spec("Stop", {}, "motion", "stop the robot's motion at once; ends every running primitive"), {}},
    };
}

}  // namespace

double yaw_from_quaternion(double x, double y, double z, double w)
{
    return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

Ros2Executor::Ros2Executor(std::unique_ptr<VelocityPort> port, Ros2Params params)
    : port_(std::move(port)), params_(params), defs_(make_definitions(params))
{
    for (const auto& d : defs_) {
        specs_.push_back(d.spec);
    }
}

Ros2Executor::~Ros2Executor() { port_->command(0, 0); }

Pose Ros2Executor::world_pose() const
{
    const Pose& o = params_.odom_in_world;
    if (!odom_) {
        return o;
    }
    const Vec2 p = o.transform(odom_->pose.position());
    return {p.x, p.y, wrap_angle(o.theta + odom_->pose.theta)};
}

void Ros2Executor::refresh_odometry()
{
    if (auto r = port_->odometry(); r && r->first != odom_seq_) {
        odom_seq_ = r->first;
        odom_ = r->second;
        odom_silence_ = 0;
    }
}

std::string Ros2Executor::refused_odometry() const
{
    const std::string why = port_->odometry_refused();
    return why.empty() ? why : " (" + why + ")";
}

void Ros2Executor::send(double v, double w)
{
    port_->command(v, w);
    last_v_ = v;
    last_w_ = w;
    moving_ = v != 0 || w != 0;
}

Updates Ros2Executor::finish(std::optional<Running>& slot, msg::PrimitiveState state, const std::string& message)
{
    Updates out;
    if (slot) {
        out.push_back({slot->command_id, slot->primitive, state, state == msg::PRIMITIVE_SUCCEEDED ? 1.0 : slot->progress,
                       message});
        if (&slot == &main_) {
            ++path_revision_;
        }
        slot.reset();
    }
    return out;
}

Updates Ros2Executor::submit(const std::string& command_id, const msg::PrimitiveCall& call)
{
    if (auto done = refused_or_stopped(*this, defs_, command_id, call)) {
        return *done;
    }
    const std::string& name = call.primitive();
    auto reject = [&](const std::string& why) { return rejected(command_id, call, why); };
    Updates out;
    auto accepted = [&] { out.push_back({command_id, name, msg::PRIMITIVE_ACCEPTED, 0, ""}); };
    refresh_odometry();
    if (!odom_) {
        return reject(name + ": no odometry from the robot yet on " + port_->describe() + refused_odometry());
    }
    if (odom_silence_ > params_.odom_timeout) {
        return reject(name + ": the robot's odometry has been silent for " + fmt(odom_silence_) + " s on " +
                      port_->describe() + refused_odometry());
    }
    if (const std::string why = port_->command_blocked(); !why.empty()) {
        return reject(name + ": " + why);
    }
    auto start = [&](std::optional<Running>& slot, Running r) {
        auto pre = finish(slot, msg::PRIMITIVE_PREEMPTED, "replaced by " + name + " (command " + command_id + ")");
        out.insert(out.end(), pre.begin(), pre.end());
        r.command_id = command_id;
        r.primitive = name;
        slot = std::move(r);
        accepted();
    };
    if (name == "Goto" || name == "GoHome") {
        Running r;
        r.goal = name == "Goto" ? point_parameter(call, "position")
                                : params_.home.value_or(params_.odom_in_world.position());
        r.start = world_pose().position();
        r.start_distance = r.best_distance = distance(r.start, r.goal);
        start(main_, std::move(r));
        ++path_revision_;
    } else if (name == "Move" || name == "Turn") {
        Running r;
        r.duration = r.remaining = scalar_parameter(call, "duration", params_.move_duration);
        if (name == "Move") {
            r.v = scalar_parameter(call, "velocity", 0);
            start(move_, std::move(r));
        } else {
            r.w = scalar_parameter(call, "angular_velocity", 0);
            start(turn_, std::move(r));
        }
    } else {
        return reject(name + ": advertised but not implemented");  // unreachable with make_definitions
    }
    return out;
}

Updates Ros2Executor::step(double dt)
{
    Updates out;
    refresh_odometry();
    odom_silence_ += dt;
    const bool busy = main_ || move_ || turn_ || moving_;
    // Each step counts from the newest sample: a sample that arrived in this step resets
    // the count to dt, so silence is measured in whole steps.
    if (busy && odom_silence_ > params_.odom_timeout + dt) {
        return halt(msg::PRIMITIVE_FAILED, "odometry silent for " + fmt(odom_silence_ - dt) + " s on " +
                                               port_->describe() + " (odom_timeout " + fmt(params_.odom_timeout) +
                                               " s)" + refused_odometry() + ": stopped");
    }
    if (main_ || move_ || turn_) {
        if (const std::string why = port_->command_blocked(); !why.empty()) {
            return halt(msg::PRIMITIVE_FAILED, why + ": stopped");
        }
    }
    auto announce = [&](Running& r) {
        if (!r.announced) {
            out.push_back({r.command_id, r.primitive, msg::PRIMITIVE_RUNNING, 0, ""});
            r.announced = true;
        }
    };
    auto report = [&](Running& r) {
        if ((r.since_progress += dt) >= params_.progress_period) {
            r.since_progress = 0;
            out.push_back({r.command_id, r.primitive, msg::PRIMITIVE_RUNNING, r.progress, ""});
        }
    };
    double v = 0, w = 0;
    if (main_) {
        Running& r = *main_;
        announce(r);
        const Pose p = world_pose();
        const Vec2 to = r.goal - p.position();
        const double d = to.norm();
        r.progress = r.start_distance > 0 ? std::clamp(1.0 - d / r.start_distance, 0.0, 1.0) : 1.0;
        if (d < r.best_distance - 0.01) {
            r.best_distance = d;
            r.since_better = 0;
        } else {
            r.since_better += dt;
        }
        if (d <= params_.goal_tolerance) {
            auto end = finish(main_, msg::PRIMITIVE_SUCCEEDED, "reached " + at(r.goal) + " within " + fmt(d, 3) + " m");
            out.insert(out.end(), end.begin(), end.end());
        } else if (r.since_better > params_.stall_timeout) {
            auto end = finish(main_, msg::PRIMITIVE_FAILED,
                              "no closer to " + at(r.goal) + " for " + fmt(params_.stall_timeout, 0) + " s (" +
                                  fmt(d) + " m away): blocked?");
            out.insert(out.end(), end.begin(), end.end());
        } else {
            const double err = wrap_angle(std::atan2(to.y, to.x) - p.theta);
            w = params_.heading_gain * err;
            if (std::abs(err) <= params_.turn_in_place) {
                v = std::min(params_.max_linear, params_.linear_gain * d) * std::cos(err);
            }
            report(r);
        }
    }
    for (auto* slot : {&move_, &turn_}) {
        if (!*slot) {
            continue;
        }
        Running& r = **slot;
        announce(r);
        r.remaining -= dt;
        r.progress = r.duration > 0 ? std::clamp(1.0 - r.remaining / r.duration, 0.0, 1.0) : 1.0;
        if (r.remaining <= 1e-9) {
            auto end = finish(*slot, msg::PRIMITIVE_SUCCEEDED, "done after " + fmt(r.duration) + " s");
            out.insert(out.end(), end.begin(), end.end());
            continue;
        }
        v += r.v;
        w += r.w;
        report(r);
    }
    v = clamp_abs(v, params_.max_linear);
    w = clamp_abs(w, params_.max_angular);
    if (main_ || move_ || turn_) {
        send(v, w);
    } else if (moving_) {
        send(0, 0);  // the end of motion: a ROS 2 base keeps its last cmd_vel
    }
    return out;
}

Updates Ros2Executor::halt(msg::PrimitiveState state, const std::string& reason)
{
    send(0, 0);
    Updates out;
    for (auto* slot : {&main_, &move_, &turn_}) {
        auto end = finish(*slot, state, reason);
        out.insert(out.end(), end.begin(), end.end());
    }
    return out;
}

bool Ros2Executor::active() const { return main_ || move_ || turn_ || moving_; }

void Ros2Executor::fill_state(msg::RobotState& state) const
{
    const Pose p = world_pose();
    msg::Pose2 pose;
    pose.x(p.x);
    pose.y(p.y);
    pose.theta(p.theta);
    state.pose(pose);
    msg::Twist2 vel;
    vel.vx(odom_ ? odom_->v : 0);
    vel.vy(0);
    vel.omega(odom_ ? odom_->w : 0);
    state.velocity(vel);
    state.vacuum_on(false);
    state.bumper(false);
    state.battery(1.0);  // not read from the robot (sensor_msgs/BatteryState is not bridged)
    std::string active;
    for (const auto* slot : {&main_, &move_, &turn_}) {
        if (*slot) {
            active += (active.empty() ? "" : "+") + (*slot)->primitive;
        }
    }
    state.active_primitive(active);
    state.joint_positions({});
    msg::Pose3 tool;
    tool.qw(1);
    state.tool_pose(tool);
}

PlannedPath Ros2Executor::planned_path() const
{
    if (!main_) {
        return {};
    }
    return {main_->command_id, {main_->start, main_->goal}};
}

Ros2Params read_ros2_params(app::ConfigFile& f)
{
    Ros2Params p;
    f.read("ros2.limits.max_linear", p.max_linear, {.min = 0.01, .max = 10});
    f.read("ros2.limits.max_angular", p.max_angular, {.min = 0.01, .max = 20});
    f.read("ros2.goto.linear_gain", p.linear_gain, {.min = 0.01, .max = 100});
    f.read("ros2.goto.heading_gain", p.heading_gain, {.min = 0.01, .max = 100});
    f.read("ros2.goto.turn_in_place", p.turn_in_place, {.min = 0.05, .max = 3.2});
    f.read("ros2.goto.goal_tolerance", p.goal_tolerance, {.min = 0.005, .max = 10});
    f.read("ros2.goto.stall_timeout", p.stall_timeout, {.min = 0.1, .max = 3600});
    f.read("ros2.goto.workspace", p.workspace, {.min = 0.1, .max = 1e6});
    f.read("ros2.odom_timeout", p.odom_timeout, {.min = 0.01, .max = 3600});
    f.read("ros2.move_duration", p.move_duration, {.min = 0.01, .max = 3600});
    f.read("ros2.max_duration", p.max_duration, {.min = 0.01, .max = 3600});
    f.read("ros2.odom_in_world.x", p.odom_in_world.x);
    f.read("ros2.odom_in_world.y", p.odom_in_world.y);
    f.read("ros2.odom_in_world.theta", p.odom_in_world.theta, {.min = -7, .max = 7});
    std::vector<double> home;
    f.read("ros2.home", home);
    if (!home.empty()) {
        if (home.size() != 2 || !std::isfinite(home[0]) || !std::isfinite(home[1])) {
            throw app::ConfigError(f.where("ros2.home") + "expected [x, y] in metres, world frame");
        }
        p.home = Vec2{home[0], home[1]};
    }
    if (p.move_duration > p.max_duration) {
        throw app::ConfigError(f.where("ros2.move_duration") + "longer than ros2.max_duration " + fmt(p.max_duration));
    }
    return p;
}

}  // namespace pbi::robot
