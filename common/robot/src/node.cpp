#include "robot/node.hpp"

#include "robot/world.hpp"

#include <cmath>
#include <sstream>

#include <spdlog/spdlog.h>

namespace pbi::robot {

RobotNode::RobotNode(NodeConfig config, std::unique_ptr<Executor> executor, Outputs& out, WallClock wall_now,
                     int64_t epoch_ns)
    : config_(std::move(config)), executor_(std::move(executor)), out_(out), wall_now_(std::move(wall_now)),
      epoch_ns_(epoch_ns)
{
}

RobotNode::~RobotNode()
{
    if (active_) {
        deactivate("the robot node was destroyed");
    } else {
        executor_->halt(msg::PRIMITIVE_PREEMPTED, "the robot node was destroyed");
    }
}

int64_t RobotNode::stamp() const
{
    return epoch_ns_ + static_cast<int64_t>(std::llround(sim_time() * 1e9));
}

int64_t RobotNode::tick_period_wall_ns() const
{
    return static_cast<int64_t>(std::llround(1e9 / (config_.control_rate_hz * config_.time_scale)));
}

void RobotNode::activate()
{
    msg::RobotCapabilities caps;
    caps.robot_id(config_.robot_id);
    caps.robot_kind(executor_->kind());
    caps.stamp(stamp());
    caps.primitives(executor_->primitives());
    out_.capabilities(caps);
    active_ = true;
    last_contact_ = wall_now_();
    publish_state();
    publish_map(true);
}

bool RobotNode::on_command(const msg::PrimitiveCommand& c)
{
    if (c.robot_id() != config_.robot_id) {
        return false;
    }
    last_contact_ = wall_now_();
    tripped_ = false;
    if (!active_) {
        publish(rejected(c.command_id(), c.call(), "the robot is shutting down"));
        return true;
    }
    live_requests_[c.command_id()] = c.request_id();
    orphan_warned_ = false;
    const Updates u = executor_->submit(c.command_id(), c.call());
    for (const auto& s : u) {
        if (s.state == msg::PRIMITIVE_REJECTED) {
            spdlog::warn("refused command={} primitive={} reason=\"{}\"", s.command_id, s.primitive, s.message);
        }
    }
    publish(u);
    if (c.call().primitive() == "Stop") {
        publish_state();  // the zero velocity shows at once, not at the next tick
    }
    return true;
}

bool RobotNode::on_heartbeat(const msg::ArbitrationStatus& s)
{
    if (s.robot_id() != config_.robot_id) {
        return false;
    }
    auto known = [&](const std::string& request) {
        if (request.empty()) return true;
        for (const auto* tasks : {&s.running(), &s.suspended(), &s.queued()}) {
            for (const auto& t : *tasks) {
                if (t.request_id() == request) return true;
            }
        }
        return false;
    };
    bool keeps = live_requests_.empty();
    for (const auto& [command, request] : live_requests_) {
        keeps = keeps || known(request);
    }
    if (!keeps) {
        if (!orphan_warned_) {
            spdlog::warn("heartbeat ignored: the arbiter's status names none of the running primitives' tasks ({}); "
                         "the deadman will stop them",
                         live_requests_.begin()->second);
            orphan_warned_ = true;
        }
        return true;
    }
    last_contact_ = wall_now_();
    return true;
}

std::string RobotNode::on_obstacle(const msg::SimObstacle& o)
{
    if (!o.robot_id().empty() && o.robot_id() != config_.robot_id) {
        return {};
    }
    World* world = executor_->simulated_world();
    if (world == nullptr) {
        return "obstacle " + o.obstacle_id() + " ignored: this robot is not simulated";
    }
    if (!o.present()) {
        return world->placed.erase(o.obstacle_id()) > 0 ? "obstacle " + o.obstacle_id() + " removed" : std::string();
    }
    const Box b{{std::min(o.x_min(), o.x_max()), std::min(o.y_min(), o.y_max())},
                {std::max(o.x_min(), o.x_max()), std::max(o.y_min(), o.y_max())}};
    std::ostringstream where;
    where << "obstacle " << o.obstacle_id() << " [" << b.min.x << ", " << b.min.y << "] .. [" << b.max.x << ", "
          << b.max.y << "]";
    if (!std::isfinite(b.min.x) || !std::isfinite(b.min.y) || !std::isfinite(b.max.x) || !std::isfinite(b.max.y)) {
        return where.str() + " refused: not a finite box";
    }
    msg::RobotState state;
    executor_->fill_state(state);
    if (b.distance_to({state.pose().x(), state.pose().y()}) < 0.25) {
        return where.str() + " refused: it would land on the robot";
    }
    world->placed[o.obstacle_id()] = b;
    return where.str() + " placed";
}

void RobotNode::tick()
{
    if (!active_) {
        return;
    }
    const int64_t now = wall_now_();
    const double silent = static_cast<double>(now - last_contact_) * 1e-9;
    if (executor_->active() && silent > config_.deadman_timeout && !tripped_) {
        std::ostringstream why;
        why.precision(3);
        why << "deadman: no PrimitiveCommand or ArbitrationStatus heartbeat for " << silent << " s (limit "
            << config_.deadman_timeout << " s); stopped";
        spdlog::warn("deadman tripped silent_s={:.3f} limit_s={}", silent, config_.deadman_timeout);
        publish(executor_->halt(msg::PRIMITIVE_FAILED, why.str()));
        tripped_ = true;
    }
    publish(executor_->step(1.0 / config_.control_rate_hz));
    ++ticks_;
    publish_state();
    publish_map(false);
}

void RobotNode::deactivate(const std::string& reason)
{
    // Wheels commanded zero first, whatever else happens.
    const Updates u = executor_->halt(msg::PRIMITIVE_PREEMPTED, reason);
    if (!active_) {
        return;
    }
    publish(u);
    // A simulated robot brakes to rest before it goes, in simulated time and so at once:
    // its last state shows where it stands, not a robot still coasting. A real one's own
    // controller brakes it.
    if (executor_->simulated()) {
        const double dt = 1.0 / config_.control_rate_hz;
        for (int i = 0; executor_->active() && i < 10 * config_.control_rate_hz; ++i) {
            publish(executor_->step(dt));
            ++ticks_;
        }
    }
    publish_state();
    active_ = false;
}

void RobotNode::publish(const Updates& updates)
{
    for (const auto& u : updates) {
        if (u.state != msg::PRIMITIVE_ACCEPTED && u.state != msg::PRIMITIVE_RUNNING) {
            live_requests_.erase(u.command_id);
        }
        if (u.state == msg::PRIMITIVE_FAILED) {
            // A failure can end a task within one control cycle, too briefly for anyone to
            // see it run: the log says why it ended.
            spdlog::info("failed command={} primitive={} reason=\"{}\"", u.command_id, u.primitive, u.message);
        }
        msg::PrimitiveStatus s;
        s.robot_id(config_.robot_id);
        s.command_id(u.command_id);
        s.primitive(u.primitive);
        s.stamp(stamp());
        s.state(u.state);
        s.progress(u.progress);
        s.message(u.message);
        out_.status(s);
    }
}

void RobotNode::publish_state()
{
    msg::RobotState s;
    executor_->fill_state(s);
    s.robot_id(config_.robot_id);
    s.stamp(stamp());
    out_.state(s);
    msg::SimTruth t;
    if (executor_->fill_truth(t)) {
        t.robot_id(config_.robot_id);
        t.stamp(s.stamp());
        out_.truth(t);
    }
}

void RobotNode::publish_map(bool force)
{
    const int64_t now = wall_now_();
    const uint64_t rev = executor_->map_revision();
    if (!force && (rev == map_revision_ || static_cast<double>(now - last_map_) * 1e-9 < config_.map_period)) {
        return;
    }
    msg::GridMap m;
    if (!executor_->fill_map(m)) {
        return;
    }
    m.robot_id(config_.robot_id);
    m.stamp(stamp());
    out_.map(m);
    last_map_ = now;
    map_revision_ = rev;
}

}  // namespace pbi::robot
