#include "intention/simulate.hpp"

#include <cmath>
#include <random>

#include <pbi_idl/parameters.hpp>

#include "robot/mobile_executor.hpp"

namespace pbi::intention {

namespace {

bool terminal(msg::PrimitiveState s)
{
    return s == msg::PRIMITIVE_SUCCEEDED || s == msg::PRIMITIVE_FAILED || s == msg::PRIMITIVE_PREEMPTED ||
           s == msg::PRIMITIVE_REJECTED;
}

robot::MobileParams params_for(const robot::World& w)
{
    robot::MobileParams p;
    p.map.origin = {w.room.min.x - 1, w.room.min.y - 1};
    p.map.width = static_cast<int>(std::ceil((w.room.max.x - w.room.min.x + 2) / p.map.resolution));
    p.map.height = static_cast<int>(std::ceil((w.room.max.y - w.room.min.y + 2) / p.map.resolution));
    return p;
}

}  // namespace

msg::PrimitiveCall goto_call(double x, double y)
{
    return msg::primitive_call("Goto", {msg::point_parameter("position", x, y)});
}

Expected<Execution> run_program(const robot::World& world, const std::vector<msg::PrimitiveCall>& primitives,
                                const RunOptions& o)
{
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    robot::SimParams sp;
    sp.start = {o.start.x + o.start_jitter * gauss(rng), o.start.y + o.start_jitter * gauss(rng),
                robot::wrap_angle(o.start.theta + o.heading_jitter * gauss(rng))};
    sp.odometry.seed = o.seed * 7919 + 1;
    auto ex = robot::make_simulated_executor(world, sp, params_for(world));

    Execution out;
    double t = 0;
    double next_sample = 0;
    auto advance = [&](double dt, robot::Updates* updates) {
        auto u = ex->step(dt);
        if (updates) {
            *updates = std::move(u);
        }
        t += dt;
        if (t + 1e-9 >= next_sample) {
            msg::RobotState s;
            ex->fill_state(s);
            out.poses.push_back({t, s.pose().x() + o.pose_noise * gauss(rng), s.pose().y() + o.pose_noise * gauss(rng),
                                 s.pose().theta()});
            next_sample += o.sample_period;
        }
    };
    advance(o.control_period, nullptr);
    for (std::size_t k = 0; k < primitives.size(); ++k) {
        const double pause = o.pause_max * unit(rng);
        for (double w = 0; w < pause; w += o.control_period) {
            advance(o.control_period, nullptr);
        }
        msg::PrimitiveCall call = primitives[k];
        for (auto& p : call.parameters()) {
            for (auto& q : p.points()) {
                q.x(q.x() + o.goal_jitter * gauss(rng));
                q.y(q.y() + o.goal_jitter * gauss(rng));
            }
        }
        const std::string id = std::to_string(k + 1000);
        ActionSpan span{t, t};
        msg::PrimitiveState state = msg::PRIMITIVE_ACCEPTED;
        std::string why;
        auto track = [&](const robot::Updates& us) {
            for (const auto& u : us) {
                if (u.command_id == id) {
                    state = u.state;
                    why = u.message;
                }
            }
        };
        track(ex->submit(id, call));
        const double limit = t + o.time_limit;
        while (!terminal(state) && t < limit) {
            robot::Updates us;
            advance(o.control_period, &us);
            track(us);
        }
        span.end = t;
        if (state != msg::PRIMITIVE_SUCCEEDED && (o.require_success || state != msg::PRIMITIVE_FAILED)) {
            std::string msg = "primitive ";
            msg += std::to_string(k);
            msg += " (";
            msg += call.primitive();
            msg += terminal(state) ? ") ended: " : ") timed out";
            if (terminal(state)) {
                msg += why;
            }
            return Error{msg};
        }
        out.actions.push_back(span);
    }
    // A moment at rest after the program, like a user who waits before the next command.
    for (double w = 0; w < 1.0; w += o.control_period) {
        advance(o.control_period, nullptr);
    }
    return out;
}

Expected<Execution> random_drive(const robot::World& world, double seconds, const RunOptions& o)
{
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    robot::SimParams sp;
    sp.start = {o.start.x + o.start_jitter * gauss(rng), o.start.y + o.start_jitter * gauss(rng),
                robot::wrap_angle(o.start.theta + o.heading_jitter * gauss(rng))};
    sp.odometry.seed = o.seed * 7919 + 1;
    auto ex = robot::make_simulated_executor(world, sp, params_for(world));
    Execution out;
    double t = 0, next_sample = 0;
    int segment = 0;
    bool bumped = false;
    while (t < seconds) {
        double d = 1 + 2 * unit(rng);
        double v = 0.1 + 0.3 * unit(rng), w = -1 + 2 * unit(rng);
        if (bumped) {  // back off and turn away, like a person steering off a wall
            d = 1.5;
            v = -0.2;
            w = w < 0 ? -1.5 : 1.5;
            bumped = false;
        }
        const std::string id = std::to_string(segment++);
        auto us = ex->submit("m" + id, msg::primitive_call("Move", {msg::scalar_parameter("velocity", v),
                                                                   msg::scalar_parameter("duration", d)}));
        for (const auto& u : us) {
            if (u.state == msg::PRIMITIVE_REJECTED) {
                return Error{"random_drive: Move refused: " + u.message};
            }
        }
        ex->submit("t" + id, msg::primitive_call("Turn", {msg::scalar_parameter("angular_velocity", w),
                                                         msg::scalar_parameter("duration", d)}));
        const double end = t + d;
        while (t < end && t < seconds && !bumped) {
            for (const auto& u : ex->step(o.control_period)) {
                bumped = bumped || u.state == msg::PRIMITIVE_FAILED;
            }
            t += o.control_period;
            if (t + 1e-9 >= next_sample) {
                msg::RobotState s;
                ex->fill_state(s);
                out.poses.push_back({t, s.pose().x() + o.pose_noise * gauss(rng),
                                     s.pose().y() + o.pose_noise * gauss(rng), s.pose().theta()});
                next_sample += o.sample_period;
            }
        }
    }
    return out;
}

}  // namespace pbi::intention
