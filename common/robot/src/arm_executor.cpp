#include "robot/arm_executor.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace pbi::robot {

namespace {

std::string table_text(const Box& b)
{
    return "x [" + to_text(b.min.x) + ", " + to_text(b.max.x) + "] y [" + to_text(b.min.y) + ", " + to_text(b.max.y) + "]";
}

enum class Outcome { kRunning, kSucceeded, kFailed };

}  // namespace

// ---------------------------------------------------------------- world file

Expected<TableWorld> parse_table_world(const std::string& text, const std::string& source)
{
    TableWorld w;
    w.source = source;
    std::istringstream in(text);
    std::string line;
    int n = 0;
    bool have_table = false;
    std::set<std::string> ids;
    auto bad = [&](const std::string& what) { return Error{source + ":" + std::to_string(n) + ": " + what}; };
    while (std::getline(in, line)) {
        ++n;
        if (const auto hash = line.find('#'); hash != std::string::npos) {
            line.erase(hash);
        }
        std::istringstream words(line);
        std::string key;
        if (!(words >> key)) {
            continue;
        }
        std::vector<double> nums;
        std::string id;
        if (key == "object" && !(words >> id)) {
            return bad("expected object ID X Y");
        }
        std::string tok;
        while (words >> tok) {
            try {
                std::size_t used = 0;
                const double v = std::stod(tok, &used);
                if (used != tok.size() || !std::isfinite(v)) {
                    throw std::invalid_argument(tok);
                }
                nums.push_back(v);
            } catch (const std::exception&) {
                return bad("'" + tok + "' is not a number");
            }
        }
        if (key == "table") {
            if (have_table) {
                return bad("a second table line; the world has one table");
            }
            if (nums.size() != 4 && nums.size() != 5) {
                return bad("expected table XMIN YMIN XMAX YMAX [HEIGHT] (m)");
            }
            if (!(nums[0] < nums[2] && nums[1] < nums[3])) {
                return bad("the table's min corner must be below its max corner");
            }
            w.table = {{nums[0], nums[1]}, {nums[2], nums[3]}};
            w.height = nums.size() == 5 ? nums[4] : 0;
            have_table = true;
        } else if (key == "object") {
            if (nums.size() != 2) {
                return bad("expected object ID X Y (m)");
            }
            if (!ids.insert(id).second) {
                return bad("object '" + id + "' given twice");
            }
            w.objects.push_back({id, {nums[0], nums[1]}, false});
        } else {
            return bad("unknown line '" + key + "' (table, object)");
        }
    }
    if (!have_table) {
        return Error{source + ": no table line (table XMIN YMIN XMAX YMAX [HEIGHT])"};
    }
    for (const auto& o : w.objects) {
        if (!w.table.contains(o.position)) {
            return Error{source + ": object '" + o.id + "' at " + to_text(o.position) + " is off the table " +
                         table_text(w.table)};
        }
    }
    return w;
}

Expected<TableWorld> load_table_world(const std::string& path)
{
    std::ifstream in(path);
    if (!in) {
        return Error{path + ": cannot read the table world file"};
    }
    std::ostringstream text;
    text << in.rdbuf();
    return parse_table_world(text.str(), path);
}

// ---------------------------------------------------------------- motions

class ArmExecutor::Motion {
public:
    virtual ~Motion() = default;
    // Advances q by dt, sets qd to the joint velocities used.
    virtual Outcome step(double dt, Joints& q, Joints& qd) = 0;
    virtual double progress() const = 0;
    virtual std::vector<Vec2> path() const { return {}; }
    std::string message;
};

namespace {

using Motion = ArmExecutor::Motion;

class TrajectoryMotion : public Motion {
public:
    TrajectoryMotion(const ArmParams& p, const Joints& from, const Joints& to, std::string what)
        : p_(p), traj_(from, to, p.max_joint_velocity, p.max_joint_acceleration), what_(std::move(what))
    {
    }
    Outcome step(double dt, Joints& q, Joints& qd) override
    {
        t_ += dt;
        q = traj_.position(t_);
        qd = traj_.velocity(t_);
        if (t_ < traj_.duration()) {
            return Outcome::kRunning;
        }
        const Vec2 goal = forward_kinematics(p_.geometry, traj_.goal()).position();
        message = "reached " + what_ + " " + to_text(forward_kinematics(p_.geometry, q).position());
        return distance(forward_kinematics(p_.geometry, q).position(), goal) <= p_.goal_tolerance ? Outcome::kSucceeded
                                                                                                  : Outcome::kFailed;
    }
    double progress() const override
    {
        return traj_.duration() > 0 ? std::clamp(t_ / traj_.duration(), 0.0, 1.0) : 1.0;
    }
    std::vector<Vec2> path() const override
    {
        std::vector<Vec2> out;
        for (int i = 0; i <= 20; ++i) {
            out.push_back(forward_kinematics(p_.geometry, traj_.position(traj_.duration() * i / 20.0)).position());
        }
        return out;
    }

private:
    const ArmParams& p_;
    QuinticTrajectory traj_;
    std::string what_;
    double t_ = 0;
};

// The tool along a straight line at constant speed, its angle held; small corrections
// keep it on the line against the integration's drift.
class JogMotion : public Motion {
public:
    JogMotion(const ArmParams& p, const Box& table, const Joints& q, double speed, double angle, double duration)
        : p_(p), table_(table), duration_(duration), speed_(speed)
    {
        start_ = forward_kinematics(p.geometry, q);
        dir_ = {std::cos(start_.theta + angle), std::sin(start_.theta + angle)};
    }
    Outcome step(double dt, Joints& q, Joints& qd) override
    {
        t_ = std::min(t_ + dt, duration_);
        const Pose now = forward_kinematics(p_.geometry, q);
        const Vec2 ideal = start_.position() + dir_ * (speed_ * t_);
        const double k = 5.0;
        const Vec2 v = dir_ * speed_ + (ideal - now.position()) * k;
        const double w = k * wrap_angle(start_.theta - now.theta);
        qd = jog_velocity(p_.geometry, q, v.x, v.y, w);
        double peak = 0;
        for (double x : qd) {
            peak = std::max(peak, std::abs(x));
        }
        if (peak > p_.max_joint_velocity) {
            for (double& x : qd) {
                x *= p_.max_joint_velocity / peak;
            }
        }
        Joints next = q;
        for (std::size_t i = 0; i < 3; ++i) {
            next[i] += qd[i] * dt;
        }
        for (std::size_t i = 0; i < 3; ++i) {
            if (next[i] < p_.geometry.min[i] || next[i] > p_.geometry.max[i]) {
                qd = {0, 0, 0};
                message = "joint " + std::to_string(i + 1) + " reached its limit " +
                          to_text(next[i] < p_.geometry.min[i] ? p_.geometry.min[i] : p_.geometry.max[i]) + " rad at " +
                          to_text(now.position());
                return Outcome::kFailed;
            }
        }
        const Vec2 tool = forward_kinematics(p_.geometry, next).position();
        if (!table_.contains(tool)) {
            qd = {0, 0, 0};
            message = "the tool reached the table's edge at " + to_text(now.position());
            return Outcome::kFailed;
        }
        q = next;
        if (t_ >= duration_) {
            qd = {0, 0, 0};
            message = "jogged to " + to_text(tool);
            return Outcome::kSucceeded;
        }
        return Outcome::kRunning;
    }
    double progress() const override { return duration_ > 0 ? std::clamp(t_ / duration_, 0.0, 1.0) : 1.0; }

private:
    const ArmParams& p_;
    const Box table_;
    const double duration_, speed_;
    Pose start_;
    Vec2 dir_;
    double t_ = 0;
};

msg::PrimitiveSpec spec(const std::string& name, std::vector<msg::ParameterSpec> params, const std::string& post,
                        const std::string& what)
{
    msg::PrimitiveSpec s;
    s.name(name);
    s.parameters(std::move(params));
    s.postcondition(post);
    s.description(what);
    return s;
}

std::vector<PrimitiveDef> make_definitions(const TableWorld& w, const ArmParams& p)
{
    const double lo = std::min(w.table.min.x, w.table.min.y);
    const double hi = std::max(w.table.max.x, w.table.max.y);
    const std::string dur = "how long, s (optional, default " + to_text(p.move_duration) + ")";
    return {
        {spec("Goto",
              {parameter_spec("position", msg::PARAMETER_POINT, "m", lo, hi,
                              "the tool's target in the world frame (z ignored); on the table, within reach")},
              "position", "move the tool to the position: inverse kinematics, a joint-space trajectory"),
         {}},
        {spec("GoHome", {}, "position", "move the arm to its home configuration"), {}},
        {spec("Move",
              {parameter_spec("velocity", msg::PARAMETER_SCALAR, "m/s", -p.max_jog_speed, p.max_jog_speed,
                              "the tool's speed along its axis (negative: backwards)"),
               parameter_spec("angle", msg::PARAMETER_SCALAR, "rad", -std::numbers::pi, std::numbers::pi,
                              "direction relative to the tool's axis, counter-clockwise (optional, default 0)"),
               parameter_spec("duration", msg::PARAMETER_SCALAR, "s", 0, p.max_duration, dur)},
              "direction", "jog the tool in a straight line (Cartesian, through the Jacobian)"),
         {"angle", "duration"}},
        {spec("Grasp",
              {parameter_spec("state", msg::PARAMETER_WORD, "", 0, 0, "close: grasp the object under the tool; open: release it",
                              {"open", "close"})},
              "gripper", "close or open the gripper"),
         {}},
        {spec("Stop", {}, "motion", "stop the arm at once; ends every running primitive"), {}},
    };
}

}  // namespace

ArmExecutor::ArmExecutor(TableWorld world, ArmParams params)
    : world_(std::move(world)), params_(params), defs_(make_definitions(world_, params_)), q_(params.home),
      gripper_(params.gripper_opening), gripper_target_(params.gripper_opening)
{
    for (const auto& d : defs_) {
        specs_.push_back(d.spec);
    }
}

ArmExecutor::~ArmExecutor() = default;

const TableObject* ArmExecutor::held() const
{
    for (const auto& o : world_.objects) {
        if (o.held) {
            return &o;
        }
    }
    return nullptr;
}

Updates ArmExecutor::finish(std::optional<Running>& slot, msg::PrimitiveState state, const std::string& message)
{
    Updates out;
    if (slot) {
        double progress = 1.0;
        if (state != msg::PRIMITIVE_SUCCEEDED) {
            progress = slot->motion ? slot->motion->progress() : 0.0;
        }
        out.push_back({slot->command_id, slot->primitive, state, progress, message});
        if (&slot == &motion_) {
            ++path_revision_;
        }
        slot.reset();
    }
    return out;
}

Updates ArmExecutor::start_trajectory(const std::string& command_id, const std::string& name, const Joints& goal,
                                      const std::string& what)
{
    Updates out = finish(motion_, msg::PRIMITIVE_PREEMPTED, "replaced by " + name + " (command " + command_id + ")");
    motion_ = Running{command_id, name, std::make_unique<TrajectoryMotion>(params_, q_, goal, what)};
    ++path_revision_;
    out.push_back({command_id, name, msg::PRIMITIVE_ACCEPTED, 0, ""});
    return out;
}

Updates ArmExecutor::submit(const std::string& command_id, const msg::PrimitiveCall& call)
{
    if (auto done = refused_or_stopped(*this, defs_, command_id, call)) {
        return *done;
    }
    const std::string& name = call.primitive();
    auto reject = [&](const std::string& why) { return rejected(command_id, call, why); };
    if (name == "Goto") {
        const Vec2 p = point_parameter(call, "position");
        if (!world_.table.contains(p)) {
            return reject("Goto: parameter 'position' " + to_text(p) + " is off the table " + table_text(world_.table));
        }
        const IkResult ik = solve_position(params_.geometry, p, q_);
        if (!ik.q) {
            return reject("Goto: parameter 'position' unreachable: " + ik.error);
        }
        return start_trajectory(command_id, name, *ik.q, "the target");
    }
    if (name == "GoHome") {
        return start_trajectory(command_id, name, params_.home, "home");
    }
    if (name == "Move") {
        Updates out = finish(motion_, msg::PRIMITIVE_PREEMPTED, "replaced by Move (command " + command_id + ")");
        motion_ = Running{command_id, name,
                          std::make_unique<JogMotion>(params_, world_.table, q_, scalar_parameter(call, "velocity", 0),
                                                      scalar_parameter(call, "angle", 0),
                                                      scalar_parameter(call, "duration", params_.move_duration))};
        ++path_revision_;
        out.push_back({command_id, name, msg::PRIMITIVE_ACCEPTED, 0, ""});
        return out;
    }
    if (name == "Grasp") {
        Updates out = finish(grasp_, msg::PRIMITIVE_PREEMPTED, "replaced by Grasp (command " + command_id + ")");
        grasp_close_ = word_parameter(call, "state", "open") == "close";
        gripper_target_ = grasp_close_ ? 0.0 : params_.gripper_opening;
        if (!grasp_close_) {
            // Opening lets go at once; the fingers take grasp_time to open fully.
            released_.clear();
            for (auto& o : world_.objects) {
                if (o.held) {
                    released_ = o.id;
                }
                o.held = false;
            }
        }
        grasp_ = Running{command_id, name, nullptr};
        out.push_back({command_id, name, msg::PRIMITIVE_ACCEPTED, 0, ""});
        return out;
    }
    return reject(name + ": advertised but not implemented");  // unreachable with make_definitions
}

void ArmExecutor::step_grasp(double dt, Updates& out)
{
    if (!grasp_) {
        return;
    }
    if (!grasp_->announced) {
        out.push_back({grasp_->command_id, grasp_->primitive, msg::PRIMITIVE_RUNNING, 0, ""});
        grasp_->announced = true;
    }
    const double rate = params_.gripper_opening / params_.grasp_time;
    const TableObject* holding = held();
    const double target = grasp_close_ && holding ? gripper_ : gripper_target_;
    gripper_ = gripper_ < target ? std::min(target, gripper_ + rate * dt) : std::max(target, gripper_ - rate * dt);
    if (std::abs(gripper_ - target) > 1e-12) {
        return;
    }
    const Vec2 tool = this->tool().position();
    std::string message;
    msg::PrimitiveState state = msg::PRIMITIVE_SUCCEEDED;
    if (!grasp_close_) {
        message = "gripper open at " + to_text(tool);
        for (const auto& o : world_.objects) {
            if (o.id == released_) {
                message = "released " + o.id + " at " + to_text(o.position);
            }
        }
        released_.clear();
    } else if (holding) {
        message = "holding " + holding->id + " at " + to_text(tool);
    } else {
        TableObject* nearest = nullptr;
        for (auto& o : world_.objects) {
            if (!nearest || distance(o.position, tool) < distance(nearest->position, tool)) {
                nearest = &o;
            }
        }
        if (nearest && distance(nearest->position, tool) <= params_.grasp_radius) {
            nearest->held = true;
            nearest->position = tool;
            gripper_ = 0.03;  // the fingers close on it
            message = "grasped " + nearest->id + " at " + to_text(tool);
        } else {
            state = msg::PRIMITIVE_FAILED;
            message = "nothing to grasp within " + to_text(params_.grasp_radius) + " m of the tool at " + to_text(tool) +
                      (nearest ? "; the nearest object, " + nearest->id + ", is " +
                                     to_text(distance(nearest->position, tool)) + " m away at " + to_text(nearest->position)
                               : "; the table is empty");
        }
    }
    auto end = finish(grasp_, state, message);
    out.insert(out.end(), end.begin(), end.end());
}

Updates ArmExecutor::step(double dt)
{
    Updates out;
    const Pose before = tool();
    if (motion_) {
        if (!motion_->announced) {
            out.push_back({motion_->command_id, motion_->primitive, msg::PRIMITIVE_RUNNING, 0, ""});
            motion_->announced = true;
        }
        const Outcome o = motion_->motion->step(dt, q_, qd_);
        if (o != Outcome::kRunning) {
            qd_ = {0, 0, 0};
            const std::string message = motion_->motion->message;
            auto end = finish(motion_, o == Outcome::kSucceeded ? msg::PRIMITIVE_SUCCEEDED : msg::PRIMITIVE_FAILED, message);
            out.insert(out.end(), end.begin(), end.end());
        } else if ((motion_->since_progress += dt) >= params_.progress_period) {
            motion_->since_progress = 0;
            out.push_back({motion_->command_id, motion_->primitive, msg::PRIMITIVE_RUNNING, motion_->motion->progress(), ""});
        }
    } else {
        brake_joints(dt);
    }
    const Pose after = tool();
    for (auto& o : world_.objects) {
        if (o.held) {
            o.position = after.position();
        }
    }
    if (dt > 0) {
        tool_velocity_ = (after.position() - before.position()) * (1 / dt);
        tool_omega_ = wrap_angle(after.theta - before.theta) / dt;
    }
    step_grasp(dt, out);
    return out;
}

// With no motion running, each joint ramps to rest at the acceleration limit (the arm
// coasts qd^2 / (2 a) after a Stop), and stops dead at its limit.
void ArmExecutor::brake_joints(double dt)
{
    const ArmGeometry& g = params_.geometry;
    for (std::size_t i = 0; i < qd_.size(); ++i) {
        const double step = params_.max_joint_acceleration * dt;
        qd_[i] = std::abs(qd_[i]) <= step ? 0.0 : qd_[i] - std::copysign(step, qd_[i]);
        q_[i] += qd_[i] * dt;
        if (q_[i] < g.min[i] || q_[i] > g.max[i]) {
            q_[i] = std::clamp(q_[i], g.min[i], g.max[i]);
            qd_[i] = 0;
        }
    }
}

Updates ArmExecutor::halt(msg::PrimitiveState state, const std::string& reason)
{
    // The joints brake in the next steps (brake_joints).
    gripper_target_ = gripper_;
    Updates out = finish(motion_, state, reason);
    auto g = finish(grasp_, state, reason);
    out.insert(out.end(), g.begin(), g.end());
    return out;
}

bool ArmExecutor::active() const
{
    return motion_ || grasp_ || std::any_of(qd_.begin(), qd_.end(), [](double v) { return std::abs(v) > 1e-9; });
}

PlannedPath ArmExecutor::planned_path() const
{
    if (!motion_) {
        return {};
    }
    return {motion_->command_id, motion_->motion->path()};
}

void ArmExecutor::fill_state(msg::RobotState& state) const
{
    const Pose t = tool();
    msg::Pose2 pose;
    pose.x(t.x);
    pose.y(t.y);
    pose.theta(t.theta);
    state.pose(pose);
    msg::Twist2 vel;  // in the tool's frame
    const double c = std::cos(t.theta), s = std::sin(t.theta);
    vel.vx(c * tool_velocity_.x + s * tool_velocity_.y);
    vel.vy(-s * tool_velocity_.x + c * tool_velocity_.y);
    vel.omega(tool_omega_);
    state.velocity(vel);
    state.vacuum_on(false);
    state.bumper(false);
    state.battery(1.0);
    std::string active;
    for (const auto* slot : {&motion_, &grasp_}) {
        if (*slot) {
            if (!active.empty()) {
                active += "+";
            }
            active += (*slot)->primitive;
        }
    }
    state.active_primitive(active);
    state.joint_positions({q_[0], q_[1], q_[2], gripper_});
    msg::Pose3 tool_pose;
    msg::Point3 p;
    p.x(t.x);
    p.y(t.y);
    p.z(world_.height);
    tool_pose.position(p);
    tool_pose.qw(std::cos(t.theta / 2));
    tool_pose.qx(0);
    tool_pose.qy(0);
    tool_pose.qz(std::sin(t.theta / 2));
    state.tool_pose(tool_pose);
}

bool ArmExecutor::fill_truth(msg::SimTruth& truth) const
{
    const Pose t = tool();
    truth.pose().x(t.x);
    truth.pose().y(t.y);
    truth.pose().theta(t.theta);
    truth.vacuum_on(false);
    truth.pellets_collected(0);
    truth.pellets_left(0);
    truth.collected_mass(0);
    return true;
}

// ---------------------------------------------------------------- construction

std::unique_ptr<Executor> make_arm_executor(app::ConfigFile& f, const std::string& config_dir)
{
    std::string world_path;
    f.require("world", world_path);
    std::filesystem::path wp(world_path);
    if (wp.is_relative()) {
        wp = std::filesystem::path(config_dir) / wp;
    }
    auto world = load_table_world(wp.string());
    if (!world) {
        throw app::ConfigError(f.where("world") + world.error().message());
    }
    ArmParams p;
    auto& g = p.geometry;
    auto triple = [&](const std::string& key, std::vector<double> v, app::Range range, const std::string& what) {
        f.read(key, v, range);
        if (v.size() != 3) {
            throw app::ConfigError(f.where(key) + "expected " + what + ", got " + std::to_string(v.size()) + " numbers");
        }
        return std::array<double, 3>{v[0], v[1], v[2]};
    };
    const double pi = std::numbers::pi;
    const auto base = triple("base", {g.base.x, g.base.y, g.base.theta}, {}, "[x, y, theta] (m, m, rad)");
    g.base = {base[0], base[1], base[2]};
    g.links = triple("links", {g.links[0], g.links[1], g.links[2]}, {.min = 0.01, .max = 10}, "three link lengths (m)");
    g.min = triple("joint_min", {g.min[0], g.min[1], g.min[2]}, {.min = -pi, .max = pi}, "three lower joint limits (rad)");
    g.max = triple("joint_max", {g.max[0], g.max[1], g.max[2]}, {.min = -pi, .max = pi}, "three upper joint limits (rad)");
    for (std::size_t i = 0; i < 3; ++i) {
        if (!(g.min[i] < g.max[i])) {
            throw app::ConfigError(f.where("joint_max") + "joint " + std::to_string(i + 1) + "'s upper limit " + to_text(g.max[i]) +
                                   " is not above its lower limit " + to_text(g.min[i]));
        }
    }
    p.home = triple("home", {p.home[0], p.home[1], p.home[2]}, {.min = -pi, .max = pi}, "three joint angles (rad)");
    if (!g.within_limits(p.home)) {
        throw app::ConfigError(f.where("home") + "the home configuration is outside the joint limits");
    }
    f.read("arm.max_joint_velocity", p.max_joint_velocity, {.min = 0.01, .max = 20});
    f.read("arm.max_joint_acceleration", p.max_joint_acceleration, {.min = 0.01, .max = 200});
    f.read("arm.gripper_opening", p.gripper_opening, {.min = 0.005, .max = 0.5});
    f.read("arm.grasp_time", p.grasp_time, {.min = 0.01, .max = 10});
    f.read("arm.grasp_radius", p.grasp_radius, {.min = 0.001, .max = 1});
    f.read("arm.move_duration", p.move_duration, {.min = 0, .max = 600});
    f.read("arm.max_duration", p.max_duration, {.min = 0, .max = 3600});
    f.read("arm.max_jog_speed", p.max_jog_speed, {.min = 0.001, .max = 5});
    f.read("arm.progress_period", p.progress_period, {.min = 0.01});
    return std::make_unique<ArmExecutor>(std::move(*world), p);
}

}  // namespace pbi::robot
