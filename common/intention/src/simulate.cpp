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

namespace {

// One simulated run: the executor at a jittered start, its clock, and the noisy poses
// sampled from it every o.sample_period.
class Run {
public:
    Run(const robot::World& world, const RunOptions& o) : o_(o), rng_(o.seed)
    {
        robot::SimParams sp;
        sp.start = {o.start.x + o.start_jitter * gauss(), o.start.y + o.start_jitter * gauss(),
                    robot::wrap_angle(o.start.theta + o.heading_jitter * gauss())};
        sp.odometry.seed = o.seed * 7919 + 1;
        executor_ = robot::make_simulated_executor(world, sp, params_for(world));
    }

    double gauss() { return gauss_(rng_); }
    double unit() { return unit_(rng_); }
    robot::Executor& executor() { return *executor_; }
    double now() const { return t_; }

    // Steps the executor by one control period; samples a pose when one is due.
    robot::Updates step()
    {
        robot::Updates u = executor_->step(o_.control_period);
        t_ += o_.control_period;
        if (t_ + 1e-9 >= next_sample_) {
            msg::RobotState s;
            executor_->fill_state(s);
            out.poses.push_back({t_, s.pose().x() + o_.pose_noise * gauss(), s.pose().y() + o_.pose_noise * gauss(),
                                 s.pose().theta()});
            next_sample_ += o_.sample_period;
        }
        return u;
    }
    // Steps for `seconds` (whole control periods).
    void wait(double seconds)
    {
        for (double w = 0; w < seconds; w += o_.control_period) step();
    }

    Execution out;

private:
    const RunOptions& o_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> gauss_{0.0, 1.0};
    std::uniform_real_distribution<double> unit_{0.0, 1.0};
    std::unique_ptr<robot::Executor> executor_;
    double t_ = 0;
    double next_sample_ = 0;
};

}  // namespace

Expected<Execution> run_program(const robot::World& world, const std::vector<msg::PrimitiveCall>& primitives,
                                const RunOptions& o)
{
    Run run(world, o);
    run.step();
    for (std::size_t k = 0; k < primitives.size(); ++k) {
        run.wait(o.pause_max * run.unit());
        msg::PrimitiveCall call = primitives[k];
        for (auto& p : call.parameters()) {
            for (auto& q : p.points()) {
                q.x(q.x() + o.goal_jitter * run.gauss());
                q.y(q.y() + o.goal_jitter * run.gauss());
            }
        }
        const std::string id = std::to_string(k + 1000);
        ActionSpan span{run.now(), run.now()};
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
        track(run.executor().submit(id, call));
        const double limit = run.now() + o.time_limit;
        while (!terminal(state) && run.now() < limit) {
            track(run.step());
        }
        span.end = run.now();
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
        run.out.actions.push_back(span);
    }
    // A moment at rest after the program, like a user who waits before the next command.
    run.wait(1.0);
    return std::move(run.out);
}

Expected<Execution> random_drive(const robot::World& world, double seconds, const RunOptions& o)
{
    Run run(world, o);
    int segment = 0;
    bool bumped = false;
    while (run.now() < seconds) {
        double d = 1 + 2 * run.unit();
        double v = 0.1 + 0.3 * run.unit(), w = -1 + 2 * run.unit();
        if (bumped) {  // back off and turn away, like a person steering off a wall
            d = 1.5;
            v = -0.2;
            w = w < 0 ? -1.5 : 1.5;
            bumped = false;
        }
        const std::string id = std::to_string(segment++);
        auto us = run.executor().submit("m" + id, msg::primitive_call("Move", {msg::scalar_parameter("velocity", v),
                                                                              msg::scalar_parameter("duration", d)}));
        for (const auto& u : us) {
            if (u.state == msg::PRIMITIVE_REJECTED) {
                return Error{"random_drive: Move refused: " + u.message};
            }
        }
        run.executor().submit("t" + id, msg::primitive_call("Turn", {msg::scalar_parameter("angular_velocity", w),
                                                                    msg::scalar_parameter("duration", d)}));
        const double end = run.now() + d;
        while (run.now() < end && run.now() < seconds && !bumped) {
            for (const auto& u : run.step()) {
                bumped = bumped || u.state == msg::PRIMITIVE_FAILED;
            }
        }
    }
    return std::move(run.out);
}

}  // namespace pbi::intention
