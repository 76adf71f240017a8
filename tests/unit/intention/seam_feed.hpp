// What pbi-arbiter and pbi-robot tell pbi-interpret about a robot, as messages, for tests of
// intention::MonitorSeam and of what feeds it: a program run (the arbiter's status that
// starts it, each primitive's RUNNING and SUCCEEDED at its span, the 50 Hz poses, the
// status that ends it) and a drive by hand (poses only), from the simulator in the lab.
// Each can also make, on a reference Monitor, the calls the seam should make for it. The
// lab, its programs and the 50 Hz runs serve the Monitor's own test too.
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "intention/monitor.hpp"
#include "intention/monitor_seam.hpp"
#include "intention/simulate.hpp"
#include "robot/world.hpp"

namespace pbi::intention::seam_feed {

inline constexpr double T1[2] = {5.6, -2.0}, T2[2] = {5.6, -0.2}, T3[2] = {3.2, -0.2};
inline constexpr double S1[2] = {1.5, 1.9}, S2[2] = {4.0, 2.0};

inline std::vector<msg::PrimitiveCall> tour()
{
    return {goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1]), goto_call(T3[0], T3[1])};
}
inline std::vector<msg::PrimitiveCall> corner() { return {goto_call(S1[0], S1[1]), goto_call(S2[0], S2[1])}; }
// The first two Gotos of tour, driven by hand.
inline std::vector<msg::PrimitiveCall> tour_start() { return {goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1])}; }

inline std::map<std::string, msg::Program> library(const std::map<std::string, std::vector<msg::PrimitiveCall>>& calls)
{
    std::map<std::string, msg::Program> out;
    for (const auto& [name, c] : calls) {
        msg::Program p;
        p.name(name);
        p.primitives(c);
        out[name] = p;
    }
    return out;
}

inline const robot::World& lab()
{
    static const robot::World w = [] {
        auto r = robot::load_world(std::string(PBI_SOURCE_DIR) + "/deploy/worlds/lab.world");
        if (!r) {
            throw std::runtime_error(r.error().message());
        }
        return *r;
    }();
    return w;
}

// A run at 50 Hz (what pbi/robot/state delivers), its times shifted by `t0`.
inline Execution run50(const std::vector<msg::PrimitiveCall>& calls, uint64_t seed, double t0)
{
    RunOptions o;
    o.seed = seed;
    o.sample_period = 0.02;
    auto e = run_program(lab(), calls, o);
    if (!e) {
        throw std::runtime_error(e.error().message());
    }
    for (auto& p : e->poses) {
        p.t += t0;
    }
    for (auto& a : e->actions) {
        a.start += t0;
        a.end += t0;
    }
    return *e;
}

// Message stamps are ns on the robot's clock; the seam reads them back as seconds.
inline int64_t ns(double t) { return std::llround(t * 1e9); }
inline double seconds(int64_t stamp) { return static_cast<double>(stamp) * 1e-9; }

inline msg::RobotState state(const std::string& robot, double t, double x, double y, double theta = 0)
{
    msg::RobotState s;
    s.robot_id(robot);
    s.stamp(ns(t));
    msg::Pose2 p;
    p.x(x);
    p.y(y);
    p.theta(theta);
    s.pose(p);
    return s;
}
// The observation the seam makes of state(...) (no clock offset).
inline Observation seen(const msg::RobotState& s)
{
    return {seconds(s.stamp()), s.pose().x(), s.pose().y(), s.pose().theta()};
}

inline msg::TaskSummary task(const std::string& request_id, const std::string& program = "", uint32_t count = 1)
{
    msg::TaskSummary k;
    k.request_id(request_id);
    k.task(program.empty() ? "Goto" : "ExecuteProgram");
    k.program_name(program);
    k.primitive_count(count);
    return k;
}

inline msg::ArbitrationStatus status(const std::string& robot, std::vector<msg::TaskSummary> running,
                                     std::vector<msg::TaskSummary> suspended = {}, std::vector<msg::TaskSummary> queued = {},
                                     const std::string& last_id = "", msg::ArbitrationOutcome last = msg::ARBITRATION_NONE,
                                     int64_t stamp = 0)
{
    msg::ArbitrationStatus s;
    s.robot_id(robot);
    s.stamp(stamp);
    s.running(std::move(running));
    s.suspended(std::move(suspended));
    s.queued(std::move(queued));
    s.last_request_id(last_id);
    s.last_outcome(last);
    return s;
}

// pbi-arbiter's command ids: "<request_id>/<index>.<seq>".
inline msg::PrimitiveStatus primitive(const std::string& robot, const std::string& request_id, std::size_t index,
                                      msg::PrimitiveState state, double t)
{
    msg::PrimitiveStatus p;
    p.robot_id(robot);
    p.command_id(request_id + "/" + std::to_string(index) + "." + std::to_string(100 + index));
    p.primitive("Goto");
    p.stamp(ns(t));
    p.state(state);
    return p;
}

// The seam's inputs, as the service hands them over.
inline void deliver(MonitorSeam& seam, const msg::ArbitrationStatus& s) { seam.on_task_status(s); }
inline void deliver(MonitorSeam& seam, const msg::PrimitiveStatus& s) { seam.on_primitive_status(s); }
inline void deliver(MonitorSeam& seam, const msg::RobotState& s) { seam.on_robot_state(s); }

// One robot's messages to a seam, sent through `send` (called with ArbitrationStatus,
// PrimitiveStatus and RobotState); `ref`, when set, gets the Monitor calls a seam should
// make for them, its ticks counted and its suggestions kept.
struct RobotFeed {
    std::string robot = "cye";
    Monitor* ref = nullptr;
    std::optional<double> last;  // the last pose's time (the seam's clock for a program start)
    std::size_t ticks = 0;
    std::vector<Suggestion> suggested;  // by ref

    template <class Send>
    void pose(Send&& send, const Observation& o)
    {
        const msg::RobotState s = state(robot, o.t, o.x, o.y, o.theta);
        send(s);
        last = seen(s).t;
        if (!ref) {
            return;
        }
        if (auto tick = ref->observe(seen(s))) {
            ++ticks;
            if (tick->suggestion) {
                suggested.push_back(*tick->suggestion);
            }
        }
    }
    template <class Send>
    void drive(Send&& send, const std::vector<Observation>& poses)
    {
        for (const auto& o : poses) {
            pose(send, o);
        }
    }
    // Drives `poses` until `done()` holds; the poses left.
    template <class Send, class Done>
    std::vector<Observation> drive_until(Send&& send, const std::vector<Observation>& poses, Done&& done)
    {
        std::size_t i = 0;
        while (i < poses.size() && !done()) {
            pose(send, poses[i++]);
        }
        return {poses.begin() + static_cast<long>(i), poses.end()};
    }
    // A program run of `e`. `last_success`: false leaves out the last primitive's SUCCEEDED
    // (and the final status is then the only end the seam hears of).
    template <class Send>
    void run(Send&& send, const std::string& request_id, const std::string& program, const Execution& e,
             bool last_success = true)
    {
        const auto n = static_cast<uint32_t>(e.actions.size());
        const double t0 = e.poses.front().t;
        send(status(robot, {task(request_id, program, n)}, {}, {}, request_id, msg::ARBITRATION_START, ns(t0)));
        if (ref) {
            (void)ref->program_started(program, last ? *last : seconds(ns(t0)));
        }
        std::size_t next = 0;
        bool on = false;
        auto started = [&](double t) {
            send(primitive(robot, request_id, next, msg::PRIMITIVE_RUNNING, t));
            if (ref) {
                (void)ref->primitive_started(program, next, seconds(ns(t)));
            }
            on = true;
        };
        auto succeeded = [&](double t) {
            if (next + 1 < n || last_success) {
                send(primitive(robot, request_id, next, msg::PRIMITIVE_SUCCEEDED, t));
                if (ref) {
                    (void)ref->primitive_ended(program, next, seconds(ns(t)));
                }
            }
            on = false;
            ++next;
        };
        for (const Observation& o : e.poses) {
            if (next < n && !on && o.t >= e.actions[next].start) {
                started(o.t);
            }
            if (next < n && on && o.t >= e.actions[next].end) {
                succeeded(o.t);
            }
            pose(send, o);
        }
        while (next < n) {
            if (!on) {
                started(*last);
            }
            succeeded(*last);
        }
        send(status(robot, {}, {}, {}, request_id, msg::ARBITRATION_COMPLETE, ns(*last)));
        if (ref && last_success) {
            (void)ref->program_ended(program, {});
        }
    }
};

// The seam's outputs, kept.
struct Recorder : SeamOutputs {
    void trellis(const msg::IntentionTrellis& t) override { trellises.push_back(t); }
    void suggestion(const msg::Suggestion& s) override { suggestions.push_back(s); }
    void request(const msg::TaskRequest& r) override { requests.push_back(r); }
    void interpretation(const msg::Interpretation& i) override { lines.push_back(i); }
    std::vector<msg::IntentionTrellis> trellises;
    std::vector<msg::Suggestion> suggestions;
    std::vector<msg::TaskRequest> requests;
    std::vector<msg::Interpretation> lines;
};

}  // namespace pbi::intention::seam_feed
