#include "robot/mobile_executor.hpp"

#include "robot/sim.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace pbi::robot {

namespace {

enum class Outcome { kRunning, kSucceeded, kFailed };

// Drives to one point along a planned path; on a bump it backs off and replans on the
// map the bump has just updated.
class PathFollower {
public:
    PathFollower(const ProbabilityGrid& map, const MobileParams& p, Vec2 goal, double tolerance, bool stop_at_goal,
                 int max_bumps, double stall_timeout)
        : map_(map), p_(p), goal_(goal), tol_(tolerance), stop_(stop_at_goal), max_bumps_(max_bumps),
          stall_timeout_(stall_timeout)
    {
    }

    Outcome step(const Sensing& s, bool bump, double dt, double& v, double& w)
    {
        const Vec2 at_now = s.odometry.position();
        if (bump) {
            if (++bumps_ > max_bumps_) {
                message = "gave up after " + std::to_string(max_bumps_) + " bumps on the way to " + to_text(goal_);
                return Outcome::kFailed;
            }
            mode_ = Mode::kBackoff;
            backoff_from_ = at_now;
            backoff_dir_ = last_v_ >= 0 ? -1.0 : 1.0;
            backoff_time_ = 0;
        }
        if (mode_ == Mode::kBackoff) {
            backoff_time_ += dt;
            if (distance(at_now, backoff_from_) >= p_.backoff || backoff_time_ > 3.0) {
                mode_ = Mode::kPlan;
            } else {
                v += last_v_ = 0.15 * backoff_dir_;
                return Outcome::kRunning;
            }
        }
        const double d_goal = distance(at_now, goal_);
        if (d_goal < tol_) {
            remaining = 0;
            return Outcome::kSucceeded;
        }
        if (mode_ == Mode::kPlan) {
            auto path = plan_path(map_, at_now, goal_, planner());
            if (!path) {
                message = path.error().message();
                return Outcome::kFailed;
            }
            path_ = std::move(*path);
            ++plans;
            next_ = 0;
            mode_ = Mode::kFollow;
        }
        while (next_ + 1 < path_.size() && distance(at_now, path_[next_]) < 0.15) {
            ++next_;
        }
        const Vec2 target = path_[next_];
        remaining = distance(at_now, target);
        for (std::size_t i = next_ + 1; i < path_.size(); ++i) {
            remaining += distance(path_[i - 1], path_[i]);
        }
        if (initial < 0) {
            initial = remaining;
        }
        if (remaining < best_ - 0.05) {
            best_ = remaining;
            since_better_ = 0;
        } else if ((since_better_ += dt) > stall_timeout_) {
            message = "no progress toward " + to_text(goal_) + " for " + std::to_string(static_cast<int>(stall_timeout_)) + " s";
            return Outcome::kFailed;
        }
        const Vec2 d = target - at_now;
        const double e = wrap_angle(std::atan2(d.y, d.x) - s.odometry.theta);
        const auto& drive = p_.drive;
        double vv = 0;
        const double ww = std::clamp(2.5 * e, -drive.max_angular_speed, drive.max_angular_speed);
        if (std::abs(e) < 0.6) {
            const double speed = stop_ ? std::min(drive.max_speed, 1.2 * d_goal + 0.03) : drive.max_speed;
            vv = speed * std::cos(e);
        }
        v += vv;
        w += ww;
        if (vv != 0) {
            last_v_ = vv;
        }
        return Outcome::kRunning;
    }

    double remaining = 0;
    double initial = -1;
    std::string message;
    uint64_t plans = 0;  // +1 per (re)plan
    const std::vector<Vec2>& path() const { return path_; }

private:
    PlannerParams planner() const
    {
        PlannerParams pp = p_.planner;
        pp.robot_radius = p_.drive.radius;
        return pp;
    }
    enum class Mode { kPlan, kFollow, kBackoff };
    const ProbabilityGrid& map_;
    const MobileParams& p_;
    const Vec2 goal_;
    const double tol_;
    const bool stop_;
    const int max_bumps_;
    const double stall_timeout_;
    Mode mode_ = Mode::kPlan;
    std::vector<Vec2> path_;
    std::size_t next_ = 0;
    int bumps_ = 0;
    Vec2 backoff_from_;
    double backoff_dir_ = -1, backoff_time_ = 0;
    double last_v_ = 0;
    double best_ = std::numeric_limits<double>::infinity();
    double since_better_ = 0;
};

}  // namespace

class MobileExecutor::Policy {
public:
    virtual ~Policy() = default;
    // Adds this primitive's velocity to v and w.
    virtual Outcome step(const Sensing& s, bool bump, double dt, double& v, double& w) = 0;
    virtual double progress() const = 0;
    // The path planned so far (world frame) and a count that changes with it.
    virtual std::vector<Vec2> path() const { return {}; }
    virtual uint64_t plans() const { return 0; }
    std::string message;
};

namespace {

using Policy = MobileExecutor::Policy;

class GotoPolicy : public Policy {
public:
    GotoPolicy(const ProbabilityGrid& map, const MobileParams& p, Vec2 goal)
        : f_(map, p, goal, p.goal_tolerance, true, p.max_bumps, p.stall_timeout), goal_(goal)
    {
    }
    Outcome step(const Sensing& s, bool bump, double dt, double& v, double& w) override
    {
        const Outcome o = f_.step(s, bump, dt, v, w);
        message = o == Outcome::kSucceeded ? "reached " + to_text(goal_) : f_.message;
        return o;
    }
    double progress() const override { return f_.initial > 0 ? std::clamp(1 - f_.remaining / f_.initial, 0.0, 1.0) : 0.0; }
    std::vector<Vec2> path() const override { return f_.path(); }
    uint64_t plans() const override { return f_.plans; }

private:
    PathFollower f_;
    Vec2 goal_;
};

class GoHomePolicy : public Policy {
public:
    GoHomePolicy(const ProbabilityGrid& map, const MobileParams& p, Base& base)
        : goto_(map, p, {0, 0}), base_(base)
    {
    }
    Outcome step(const Sensing& s, bool bump, double dt, double& v, double& w) override
    {
        const Outcome o = goto_.step(s, bump, dt, v, w);
        if (o != Outcome::kSucceeded) {
            message = goto_.message;
            return o;
        }
        const Pose believed = s.odometry;
        if (!base_.dock()) {
            message = "the charging station is not under the robot at its believed home " + to_text(believed.position()) +
                      ": odometry has drifted too far";
            return Outcome::kFailed;
        }
        message = "docked at home; odometry recalibrated";
        done_ = true;
        return Outcome::kSucceeded;
    }
    double progress() const override { return done_ ? 1.0 : goto_.progress(); }
    std::vector<Vec2> path() const override { return goto_.path(); }
    uint64_t plans() const override { return goto_.plans(); }

private:
    GotoPolicy goto_;
    Base& base_;
    bool done_ = false;
};

// Boustrophedon: stripes along the longer side of the rectangle, one nozzle width
// apart less the overlap, alternating direction, starting at the corner nearest the
// robot. Inner waypoints every coverage_step keep the robot on its stripe around
// obstacles; a waypoint that turns out blocked is skipped.
class CoveragePolicy : public Policy {
public:
    CoveragePolicy(const ProbabilityGrid& map, const MobileParams& p, Box area) : map_(map), p_(p), area_(area) {}

    Outcome step(const Sensing& s, bool bump, double dt, double& v, double& w) override
    {
        if (waypoints_.empty()) {
            plan(s.odometry.position());
        }
        while (next_ < waypoints_.size()) {
            if (!follower_) {
                const auto& wp = waypoints_[next_];
                follower_.emplace(map_, p_, wp.p, wp.stripe_end ? p_.goal_tolerance : p_.waypoint_tolerance,
                                  wp.stripe_end, 4, 15.0);
            }
            const Outcome o = follower_->step(s, bump, dt, v, w);
            if (o == Outcome::kRunning) {
                return o;
            }
            skipped_ += o == Outcome::kFailed ? 1 : 0;
            follower_.reset();
            ++next_;
            bump = false;
            v = w = 0;
        }
        message = "covered " + to_text(area_.min) + " to " + to_text(area_.max) + " in " + std::to_string(stripes_) +
                  " stripes; skipped " + std::to_string(skipped_) + " of " + std::to_string(waypoints_.size()) +
                  " waypoints at obstacles";
        return Outcome::kSucceeded;
    }
    double progress() const override
    {
        return waypoints_.empty() ? 0.0 : static_cast<double>(next_) / static_cast<double>(waypoints_.size());
    }
    std::vector<Vec2> path() const override
    {
        std::vector<Vec2> out;
        for (const auto& wp : waypoints_) {
            out.push_back(wp.p);
        }
        return out;
    }
    uint64_t plans() const override { return waypoints_.empty() ? 0 : 1; }

private:
    struct Waypoint {
        Vec2 p;
        bool stripe_end;
    };
    void plan(Vec2 from)
    {
        const double lx = area_.max.x - area_.min.x, ly = area_.max.y - area_.min.y;
        const bool along_x = lx >= ly;
        const double length = along_x ? lx : ly, across = along_x ? ly : lx;
        const double u0 = along_x ? area_.min.x : area_.min.y, s0 = along_x ? area_.min.y : area_.min.x;
        const double width = p_.drive.nozzle_width, spacing = width * (1 - p_.coverage_overlap);
        std::vector<double> centres;
        if (across <= width) {
            centres.push_back(s0 + across / 2);
        } else {
            const int n = static_cast<int>(std::ceil((across - width) / spacing - 1e-9)) + 1;
            for (int i = 0; i < n; ++i) {
                centres.push_back(s0 + width / 2 + (across - width) * (n == 1 ? 0.5 : static_cast<double>(i) / (n - 1)));
            }
        }
        stripes_ = static_cast<int>(centres.size());
        const double fu = along_x ? from.x : from.y, fs = along_x ? from.y : from.x;
        if (std::abs(fs - centres.back()) < std::abs(fs - centres.front())) {
            std::reverse(centres.begin(), centres.end());
        }
        bool forward = std::abs(fu - u0) <= std::abs(fu - (u0 + length));
        const int steps = std::max(1, static_cast<int>(std::ceil(length / p_.coverage_step)));
        for (double c : centres) {
            for (int k = 0; k <= steps; ++k) {
                const double t = static_cast<double>(forward ? k : steps - k) / steps;
                const double u = u0 + t * length;
                waypoints_.push_back({along_x ? Vec2{u, c} : Vec2{c, u}, k == 0 || k == steps});
            }
            forward = !forward;
        }
    }

    const ProbabilityGrid& map_;
    const MobileParams& p_;
    const Box area_;
    std::vector<Waypoint> waypoints_;
    std::size_t next_ = 0;
    std::optional<PathFollower> follower_;
    int skipped_ = 0;
    int stripes_ = 0;
};

// Move and Turn: a velocity added to whatever runs, for a while.
class OverlayPolicy : public Policy {
public:
    OverlayPolicy(double v, double w, double duration) : v_(v), w_(w), duration_(duration) {}
    Outcome step(const Sensing& s, bool bump, double dt, double& v, double& w) override
    {
        if (bump) {
            message = "bumped into an obstacle at " + to_text(s.odometry.position());
            return Outcome::kFailed;
        }
        if (elapsed_ >= duration_) {
            message = "done";
            return Outcome::kSucceeded;
        }
        elapsed_ += dt;
        v += v_;
        w += w_;
        return Outcome::kRunning;
    }
    double progress() const override { return duration_ > 0 ? std::min(1.0, elapsed_ / duration_) : 1.0; }

private:
    const double v_, w_, duration_;
    double elapsed_ = 0;
};

std::vector<PrimitiveDef> make_definitions(const MobileParams& p)
{
    const GridSpec& g = p.map;
    const double lo = std::min(g.origin.x, g.origin.y);
    const double hi = std::max(g.origin.x + g.width * g.resolution, g.origin.y + g.height * g.resolution);
    auto point = [&](const std::string& name, const std::string& what) {
        return parameter_spec(name, msg::PARAMETER_POINT, "m", lo, hi, what + " in the world frame (z ignored); on the robot's map");
    };
    auto spec = [](const std::string& name, std::vector<msg::ParameterSpec> params, const std::string& post,
                   const std::string& what) {
        msg::PrimitiveSpec s;
        s.name(name);
        s.parameters(std::move(params));
        s.postcondition(post);
        s.description(what);
        return s;
    };
    const std::string dur = "how long, s (optional, default " + std::to_string(p.move_duration).substr(0, 4) + ")";
    return {
        {spec("Goto", {point("position", "the target")}, "position", "move to the position, with path planning"), {}},
        {spec("AreaCoverage", {point("p0", "a corner of the rectangle"), point("p1", "the opposite corner")}, "coverage",
              "traverse the rectangle in stripes of the robot's width"),
         {}},
        {spec("GoHome", {}, "position", "drive back home and dock; recalibrates odometry"), {}},
        {spec("Move",
              {parameter_spec("velocity", msg::PARAMETER_SCALAR, "m/s", -p.drive.max_speed, p.drive.max_speed,
                              "forward velocity added to the running primitive"),
               parameter_spec("duration", msg::PARAMETER_SCALAR, "s", 0, p.max_duration, dur)},
              "direction", "apply additional velocity v to the robot"),
         {"duration"}},
        {spec("Turn",
              {parameter_spec("angular_velocity", msg::PARAMETER_SCALAR, "rad/s", -p.drive.max_angular_speed,
                              p.drive.max_angular_speed, "angular velocity added, counter-clockwise positive"),
               parameter_spec("duration", msg::PARAMETER_SCALAR, "s", 0, p.max_duration, dur)},
              "direction", "apply additional angular velocity w to the robot"),
         {"duration"}},
        {spec("Stop", {}, "motion", "stop the robot's motion at once; ends every running primitive"), {}},
        {spec("Vacuum", {parameter_spec("state", msg::PARAMETER_WORD, "", 0, 0, "the vacuum's new state", {"on", "off"})},
              "vacuum", "switch the vacuum cleaner on or off"),
         {}},
    };
}

}  // namespace

MobileExecutor::MobileExecutor(std::unique_ptr<Base> base, MobileParams params)
    : base_(std::move(base)), params_(params), map_(params.map), defs_(make_definitions(params))
{
    for (const auto& d : defs_) {
        specs_.push_back(d.spec);
    }
}

MobileExecutor::~MobileExecutor()
{
    base_->brake();
}

Updates MobileExecutor::finish(std::optional<Running>& slot, msg::PrimitiveState state, const std::string& message)
{
    Updates out;
    if (slot) {
        const double progress = state == msg::PRIMITIVE_SUCCEEDED ? 1.0 : slot->policy->progress();
        out.push_back({slot->command_id, slot->primitive, state, progress, message});
        slot.reset();
    }
    return out;
}

Updates MobileExecutor::submit(const std::string& command_id, const msg::PrimitiveCall& call)
{
    if (auto done = refused_or_stopped(*this, defs_, command_id, call)) {
        return *done;
    }
    const std::string& name = call.primitive();
    auto reject = [&](const std::string& why) { return rejected(command_id, call, why); };
    for (const char* p : {"position", "p0", "p1"}) {
        if (find_parameter(call, p) && !map_.inside(point_parameter(call, p))) {
            const GridSpec& g = map_.spec();
            std::ostringstream s;
            s << name << ": parameter '" << p << "' " << to_text(point_parameter(call, p)) << " is outside the robot's map, x ["
              << g.origin.x << ", " << g.origin.x + g.width * g.resolution << "] y [" << g.origin.y << ", "
              << g.origin.y + g.height * g.resolution << "]";
            return reject(s.str());
        }
    }
    Updates out;
    auto accepted = [&] { out.push_back({command_id, name, msg::PRIMITIVE_ACCEPTED, 0, ""}); };
    auto start = [&](std::optional<Running>& slot, std::unique_ptr<Policy> policy) {
        auto pre = finish(slot, msg::PRIMITIVE_PREEMPTED, "replaced by " + name + " (command " + command_id + ")");
        out.insert(out.end(), pre.begin(), pre.end());
        slot = Running{command_id, name, std::move(policy)};
        accepted();
    };
    if (name == "Vacuum") {
        const bool on = word_parameter(call, "state", "off") == "on";
        base_->set_vacuum(on);
        accepted();
        out.push_back({command_id, name, msg::PRIMITIVE_SUCCEEDED, 1.0, on ? "vacuum on" : "vacuum off"});
    } else if (name == "Goto") {
        start(main_, std::make_unique<GotoPolicy>(map_, params_, point_parameter(call, "position")));
    } else if (name == "GoHome") {
        start(main_, std::make_unique<GoHomePolicy>(map_, params_, *base_));
    } else if (name == "AreaCoverage") {
        const Box area = Box::spanned(point_parameter(call, "p0"), point_parameter(call, "p1"));
        start(main_, std::make_unique<CoveragePolicy>(map_, params_, area));
    } else if (name == "Move") {
        start(move_, std::make_unique<OverlayPolicy>(scalar_parameter(call, "velocity", 0), 0,
                                                     scalar_parameter(call, "duration", params_.move_duration)));
    } else if (name == "Turn") {
        start(turn_, std::make_unique<OverlayPolicy>(0, scalar_parameter(call, "angular_velocity", 0),
                                                     scalar_parameter(call, "duration", params_.move_duration)));
    } else {
        return reject(name + ": advertised but not implemented");  // unreachable with make_definitions
    }
    note_path();
    return out;
}

void MobileExecutor::step_slot(std::optional<Running>& slot, const Sensing& s, bool bump, double dt, double& v,
                               double& w, Updates& out)
{
    if (!slot) {
        return;
    }
    if (!slot->announced) {
        out.push_back({slot->command_id, slot->primitive, msg::PRIMITIVE_RUNNING, 0, ""});
        slot->announced = true;
    }
    double dv = 0, dw = 0;
    const Outcome o = slot->policy->step(s, bump, dt, dv, dw);
    if (o == Outcome::kSucceeded || o == Outcome::kFailed) {
        const std::string message = slot->policy->message;
        auto end = finish(slot, o == Outcome::kSucceeded ? msg::PRIMITIVE_SUCCEEDED : msg::PRIMITIVE_FAILED, message);
        out.insert(out.end(), end.begin(), end.end());
        return;
    }
    v += dv;
    w += dw;
    if ((slot->since_progress += dt) >= params_.progress_period) {
        slot->since_progress = 0;
        out.push_back({slot->command_id, slot->primitive, msg::PRIMITIVE_RUNNING, slot->policy->progress(), ""});
    }
}

Updates MobileExecutor::step(double dt)
{
    Updates out;
    const Sensing s = base_->sense();
    const bool bump = s.bumper && !prev_bumper_;
    prev_bumper_ = s.bumper;
    // The map, from what the robot senses: its body's disc is free (less one cell, so a
    // contact cell is not cleared), the point it pushed against is occupied.
    const double res = map_.spec().resolution;
    const Vec2 here = s.odometry.position();
    if (!last_free_mark_ || distance(*last_free_mark_, here) >= res / 2) {
        map_.observe_free(here, params_.drive.radius - res);
        last_free_mark_ = here;
    }
    if (bump && std::abs(last_v_) > 1e-6) {
        const double dir = last_v_ > 0 ? 1.0 : -1.0;
        for (double a : {-0.3, 0.0, 0.3}) {
            const double reach = params_.drive.radius + res / 2;
            map_.observe_occupied(s.odometry.transform({dir * reach * std::cos(a), reach * std::sin(a)}));
        }
    }
    double v = 0, w = 0;
    step_slot(main_, s, bump, dt, v, w, out);
    step_slot(move_, s, bump, dt, v, w, out);
    step_slot(turn_, s, bump, dt, v, w, out);
    base_->command(v, w);
    if (v != 0) {
        last_v_ = v;
    }
    base_->advance(dt);
    note_path();
    return out;
}

Updates MobileExecutor::halt(msg::PrimitiveState state, const std::string& reason)
{
    base_->brake();
    Updates out;
    for (auto* slot : {&main_, &move_, &turn_}) {
        auto end = finish(*slot, state, reason);
        out.insert(out.end(), end.begin(), end.end());
    }
    note_path();
    return out;
}

PlannedPath MobileExecutor::planned_path() const
{
    if (!main_) {
        return {};
    }
    return {main_->command_id, main_->policy->path()};
}

void MobileExecutor::note_path()
{
    std::pair<std::string, uint64_t> key{main_ ? main_->command_id : "", main_ ? main_->policy->plans() : 0};
    if (key != path_key_) {
        path_key_ = std::move(key);
        ++path_revision_;
    }
}

bool MobileExecutor::active() const
{
    const Sensing s = base_->sense();
    return main_ || move_ || turn_ || std::abs(s.v) > 1e-6 || std::abs(s.omega) > 1e-6;
}

void MobileExecutor::fill_state(msg::RobotState& state) const
{
    const Sensing s = base_->sense();
    msg::Pose2 pose;
    pose.x(s.odometry.x);
    pose.y(s.odometry.y);
    pose.theta(s.odometry.theta);
    state.pose(pose);
    msg::Twist2 vel;
    vel.vx(s.v);
    vel.vy(0);
    vel.omega(s.omega);
    state.velocity(vel);
    state.vacuum_on(s.vacuum_on);
    state.bumper(s.bumper);
    state.battery(s.battery);
    std::string active;
    for (const auto* slot : {&main_, &move_, &turn_}) {
        if (*slot) {
            if (!active.empty()) {
                active += "+";
            }
            active += (*slot)->primitive;
        }
    }
    state.active_primitive(active);
    state.joint_positions({});
    msg::Pose3 tool;
    tool.qw(1);
    state.tool_pose(tool);
}

bool MobileExecutor::fill_map(msg::GridMap& out) const
{
    const GridSpec& g = map_.spec();
    out.resolution(g.resolution);
    out.width(static_cast<uint32_t>(g.width));
    out.height(static_cast<uint32_t>(g.height));
    msg::Pose2 origin;
    origin.x(g.origin.x);
    origin.y(g.origin.y);
    origin.theta(0);
    out.origin(origin);
    out.occupancy(map_.probabilities());
    return true;
}

// ---------------------------------------------------------------- construction

std::unique_ptr<MobileExecutor> make_simulated_executor(World world, const SimParams& sim, MobileParams params,
                                                        SimulatedRobot** sim_out)
{
    params.drive = sim.drive;
    auto robot = std::make_unique<SimulatedRobot>(std::move(world), sim);
    if (sim_out) {
        *sim_out = robot.get();
    }
    return std::make_unique<MobileExecutor>(std::move(robot), params);
}

std::unique_ptr<Executor> make_mobile_vacuum_executor(app::ConfigFile& f, const std::string& config_dir)
{
    using app::Range;
    std::string world_path;
    f.require("world", world_path);
    const std::string where = f.where("world");
    std::filesystem::path wp(world_path);
    if (wp.is_relative()) {
        wp = std::filesystem::path(config_dir) / wp;
    }
    auto world = load_world(wp.string());
    if (!world) {
        throw app::ConfigError(where + world.error().message());
    }
    SimParams sim;
    const Range pos{.min = 0, .max = std::numeric_limits<double>::infinity()};
    std::vector<double> start{0, 0, 0};
    f.read("start", start);
    if (start.size() != 3) {
        throw app::ConfigError(f.where("start") + "expected [x, y, theta] (m, m, rad), got " + std::to_string(start.size()) + " numbers");
    }
    sim.start = {start[0], start[1], start[2]};
    if (world->collides(sim.start.position(), sim.drive.radius)) {
        throw app::ConfigError(f.where("start") + "the robot does not fit at the start pose in " + world->source);
    }
    auto& d = sim.drive;
    f.read("drive.radius", d.radius, {.min = 0.05, .max = 2});
    f.read("drive.wheel_base", d.wheel_base, {.min = 0.05, .max = 2});
    f.read("drive.max_speed", d.max_speed, {.min = 0.01, .max = 5});
    f.read("drive.max_angular_speed", d.max_angular_speed, {.min = 0.01, .max = 20});
    f.read("drive.max_acceleration", d.max_acceleration, {.min = 0.01, .max = 50});
    f.read("drive.max_angular_acceleration", d.max_angular_acceleration, {.min = 0.01, .max = 200});
    f.read("drive.max_deceleration", d.max_deceleration, {.min = 0.01, .max = 50});
    f.read("drive.max_angular_deceleration", d.max_angular_deceleration, {.min = 0.01, .max = 200});
    f.read("drive.nozzle_width", d.nozzle_width, {.min = 0.01, .max = 4});
    f.read("drive.nozzle_depth", d.nozzle_depth, {.min = 0.005, .max = 2});
    auto& o = sim.odometry;
    f.read("odometry.scale_error_left", o.scale_error_left, {.min = -0.5, .max = 0.5});
    f.read("odometry.scale_error_right", o.scale_error_right, {.min = -0.5, .max = 0.5});
    f.read("odometry.noise", o.noise, pos);
    long seed = 1;
    f.read("odometry.seed", seed, {.min = 0});
    o.seed = static_cast<uint64_t>(seed);
    auto& m = sim.motor;
    f.read("motor.idle_current", m.idle_current, pos);
    f.read("motor.current_per_speed", m.current_per_speed, pos);
    f.read("motor.stall_current", m.stall_current, pos);
    f.read("motor.bump_threshold", m.bump_threshold, pos);
    f.read("dock_capture_radius", sim.dock_capture_radius, pos);
    MobileParams p;
    f.read("map.resolution", p.map.resolution, {.min = 0.005, .max = 1});
    std::vector<double> extent{-5, -5, 5, 5};
    f.read("map.extent", extent);
    if (extent.size() != 4 || !(extent[0] < extent[2] && extent[1] < extent[3])) {
        throw app::ConfigError(f.where("map.extent") + "expected [xmin, ymin, xmax, ymax] (m) with min < max");
    }
    p.map.origin = {extent[0], extent[1]};
    p.map.width = static_cast<int>(std::ceil((extent[2] - extent[0]) / p.map.resolution));
    p.map.height = static_cast<int>(std::ceil((extent[3] - extent[1]) / p.map.resolution));
    if (static_cast<double>(p.map.width) * p.map.height > 4e6) {
        throw app::ConfigError(f.where("map.extent") + "the map would have more than 4 million cells; use a coarser map.resolution");
    }
    f.read("planner.margin", p.planner.margin, pos);
    f.read("planner.clearance", p.planner.clearance, pos);
    f.read("planner.occupied_threshold", p.planner.occupied_threshold, {.min = 0.5, .max = 1});
    f.read("executor.goal_tolerance", p.goal_tolerance, {.min = 0.005, .max = 1});
    f.read("executor.coverage_overlap", p.coverage_overlap, {.min = 0, .max = 0.9});
    f.read("executor.max_bumps", p.max_bumps, {.min = 1, .max = 10000});
    f.read("executor.stall_timeout", p.stall_timeout, {.min = 1});
    f.read("executor.move_duration", p.move_duration, {.min = 0, .max = 600});
    f.read("executor.max_duration", p.max_duration, {.min = 0, .max = 3600});
    f.read("executor.progress_period", p.progress_period, {.min = 0.01});
    return make_simulated_executor(std::move(*world), sim, p);
}

bool MobileExecutor::fill_truth(msg::SimTruth& truth) const
{
    const auto* sim = dynamic_cast<const SimulatedRobot*>(base_.get());
    if (sim == nullptr) {
        return false;
    }
    const Pose& p = sim->true_pose();
    truth.pose().x(p.x);
    truth.pose().y(p.y);
    truth.pose().theta(p.theta);
    truth.vacuum_on(sim->sense().vacuum_on);
    const double mass = sim->collected_mass();
    truth.collected_mass(mass);
    truth.pellets_collected(static_cast<uint32_t>(std::llround(mass / kPelletMassKg)));
    truth.pellets_left(static_cast<uint32_t>(sim->pellets_left()));
    return true;
}

bool MobileExecutor::simulated() const
{
    return dynamic_cast<const SimulatedRobot*>(base_.get()) != nullptr;
}

World* MobileExecutor::simulated_world()
{
    auto* sim = dynamic_cast<SimulatedRobot*>(base_.get());
    return sim != nullptr ? &sim->world() : nullptr;
}

}  // namespace pbi::robot
