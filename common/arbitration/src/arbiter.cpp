#include "arbitration/arbiter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "primitive/validate.hpp"

namespace pbi::arbitration {

namespace {

const msg::PrimitiveSpec* find_spec(const msg::RobotCapabilities& caps, const std::string& name)
{
    for (const auto& s : caps.primitives()) {
        if (s.name() == name) {
            return &s;
        }
    }
    return nullptr;
}

msg::TaskSummary summary(const msg::TaskRequest& q, std::size_t next, std::size_t count)
{
    msg::TaskSummary s;
    s.request_id(q.request_id());
    s.task(q.task());
    s.priority(q.priority());
    s.program_name(q.action() == msg::TASK_EXECUTE_PROGRAM ? q.program_name() : std::string());
    s.next_primitive(static_cast<uint32_t>(next));
    s.primitive_count(static_cast<uint32_t>(count));
    return s;
}

}  // namespace

Arbiter::Arbiter(ArbiterConfig config, PolicyTree policy, Outputs& out)
    : config_(config), policy_(std::move(policy)), out_(out)
{
}

Arbiter::Robot& Arbiter::robot(const std::string& id)
{
    auto [it, fresh] = robots_.try_emplace(id);
    if (fresh) {
        it->second.id = id;
    }
    return it->second;
}

std::vector<std::string> Arbiter::robots() const
{
    std::vector<std::string> v;
    for (const auto& [id, r] : robots_) {
        v.push_back(id);
    }
    return v;
}

void Arbiter::on_capabilities(const msg::RobotCapabilities& caps, int64_t now)
{
    if (caps.robot_id().empty()) {
        return;
    }
    Robot& r = robot(caps.robot_id());
    const bool restarted = r.caps && caps.stamp() > r.caps->stamp();
    r.caps = caps;
    r.dirty = true;
    if (restarted && r.running && !r.command_id.empty()) {
        const Task& t = *r.running;
        finish_running(r, "task '" + t.request.task() + "' ended: primitive " + std::to_string(t.next) + " (" +
                              t.primitives[t.next].primitive() + ") was lost: robot '" + r.id +
                              "' restarted (it announced its capabilities again)",
                       now);
    }
}

void Arbiter::on_program(const msg::Program& program)
{
    if (!program.name().empty()) {
        library_[program.name()] = program;
    }
}

void Arbiter::on_program_removed(const std::string& name) { library_.erase(name); }

void Arbiter::decide(Robot& r, const std::string& request_id, msg::ArbitrationOutcome o, const std::string& reason)
{
    r.last_outcome = o;
    r.last_request_id = request_id;
    r.last_reason = reason;
    r.dirty = true;
    out_.decision(r.id, o, request_id, reason);
}

std::optional<std::string> Arbiter::check(const Robot& r, const msg::TaskRequest& q,
                                          std::vector<msg::PrimitiveCall>& prims) const
{
    if (!r.caps) {
        return "robot '" + r.id + "' has not advertised its RobotCapabilities (is its pbi-robot running?)";
    }
    const msg::RobotCapabilities& caps = *r.caps;
    if (q.action() == msg::TASK_EXECUTE_PROGRAM) {
        const auto p = library_.find(q.program_name());
        if (p == library_.end()) {
            std::string names;
            for (const auto& [k, v] : library_) {
                names += (names.empty() ? "" : ", ") + k;
            }
            return "no program '" + q.program_name() + "' in the library (it has: " + (names.empty() ? "none" : names) + ")";
        }
        prims = p->second.primitives();
    } else {
        prims = q.primitives();
        if (prims.empty() && find_spec(caps, q.task())) {
            msg::PrimitiveCall c;
            c.primitive(q.task());
            prims.push_back(c);
        }
    }
    if (prims.empty()) {
        return "task '" + q.task() + "' has no primitives and is not a primitive robot '" + r.id + "' advertises";
    }
    for (std::size_t i = 0; i < prims.size(); ++i) {
        const auto* spec = find_spec(caps, prims[i].primitive());
        if (!spec) {
            std::string names;
            for (const auto& s : caps.primitives()) {
                names += (names.empty() ? "" : ", ") + s.name();
            }
            return "robot '" + r.id + "' (" + caps.robot_kind() + ") cannot do primitive " + std::to_string(i) + " '" +
                   prims[i].primitive() + "'; it can: " + names;
        }
        // Missing parameters are left to the executor: it knows which have defaults.
        if (auto e = primitive::check_call(prims[i], *spec, primitive::any_may_be_omitted)) {
            return "primitive " + std::to_string(i) + " " + *e;
        }
    }
    return std::nullopt;
}

std::optional<std::string> Arbiter::check_preconditions(const Robot& r, const msg::TaskRequest& q, bool& met) const
{
    met = true;
    for (const auto& c : q.preconditions()) {
        bool holds = false;
        if (c == "idle") {
            holds = !r.running.has_value();
        } else if (c == "vacuum_on") {
            holds = r.vacuum_on;
        } else if (c == "vacuum_off") {
            holds = !r.vacuum_on;
        } else {
            return "unknown precondition '" + c + "' (known: idle, vacuum_on, vacuum_off)";
        }
        met = met && holds;
    }
    return std::nullopt;
}

std::string Arbiter::postcondition(const Robot& r, const Task& t) const
{
    if (!t.request.postcondition().empty()) {
        return t.request.postcondition();
    }
    if (r.caps && t.next < t.primitives.size()) {
        if (const auto* s = find_spec(*r.caps, t.primitives[t.next].primitive())) {
            return s->postcondition();
        }
    }
    return {};
}

void Arbiter::halt(Robot& r, const std::string& request_id, int64_t now)
{
    if (r.command_id.empty()) {
        return;
    }
    r.command_id.clear();
    if (!r.caps || !find_spec(*r.caps, "Stop")) {
        return;
    }
    msg::PrimitiveCommand c;
    c.robot_id(r.id);
    c.command_id(request_id + "/halt");
    c.request_id(request_id);
    c.stamp(now);
    msg::PrimitiveCall call;
    call.primitive("Stop");
    c.call(call);
    out_.command(c);
}

void Arbiter::send(Robot& r, int64_t now)
{
    Task& t = *r.running;
    msg::PrimitiveCommand c;
    c.robot_id(r.id);
    c.command_id(t.request.request_id() + "/" + std::to_string(t.next) + "." + std::to_string(++seq_));
    c.request_id(t.request.request_id());
    c.stamp(now);
    c.call(t.primitives[t.next]);
    r.command_id = c.command_id();
    r.dirty = true;
    out_.command(c);
}

void Arbiter::finish_running(Robot& r, const std::string& why, int64_t now)
{
    const std::string id = r.running->request.request_id();
    r.running.reset();
    r.command_id.clear();
    decide(r, id, msg::ARBITRATION_COMPLETE, why);
    start_next(r, now);
}

void Arbiter::start_next(Robot& r, int64_t now)
{
    if (!r.suspended.empty()) {
        r.running = std::move(r.suspended.back());
        r.suspended.pop_back();
        const Task& t = *r.running;
        decide(r, t.request.request_id(), msg::ARBITRATION_RESUME,
               "task '" + t.request.task() + "' resumes at primitive " + std::to_string(t.next) + " (" +
                   t.primitives[t.next].primitive() + ")");
        send(r, now);
        return;
    }
    while (!r.queued.empty()) {
        r.running = std::move(r.queued.front());
        r.queued.pop_front();
        bool met = true;
        check_preconditions(r, r.running->request, met);
        if (!met) {
            decide(r, r.running->request.request_id(), msg::ARBITRATION_REJECT,
                   "task '" + r.running->request.task() + "': its preconditions do not hold when its turn came");
            r.running.reset();
            continue;
        }
        decide(r, r.running->request.request_id(), msg::ARBITRATION_START,
               "task '" + r.running->request.task() + "' starts: its turn in the queue");
        send(r, now);
        return;
    }
}

void Arbiter::on_request(const msg::TaskRequest& q, int64_t now)
{
    if (q.robot_id().empty()) {
        out_.decision("", msg::ARBITRATION_REJECT, q.request_id(), "request has an empty robot_id");
        return;
    }
    if (robots_.count(q.robot_id()) == 0) {
        const auto unknown = std::count_if(robots_.begin(), robots_.end(), [](const auto& e) { return !e.second.caps; });
        if (static_cast<std::size_t>(unknown) >= config_.unknown_robot_limit) {
            out_.decision(q.robot_id(), msg::ARBITRATION_REJECT, q.request_id(),
                          "robot '" + q.robot_id() + "' has not advertised its RobotCapabilities, and " +
                              std::to_string(unknown) + " such robots are tracked already (unknown_robot_limit)");
            return;
        }
    }
    Robot& r = robot(q.robot_id());
    const std::string& id = q.request_id();
    switch (q.action()) {
    case msg::TASK_CANCEL: {
        halt(r, id, now);
        r.running.reset();
        r.suspended.clear();
        r.queued.clear();
        decide(r, id, msg::ARBITRATION_OVERRIDE, "cancel: the running, suspended and queued tasks are dropped");
        return;
    }
    case msg::TASK_START_PROGRAMMING:
        if (q.program_name().empty()) {
            decide(r, id, msg::ARBITRATION_REJECT, "start programming: program_name is empty");
            return;
        }
        if (r.learning) {
            decide(r, id, msg::ARBITRATION_REJECT,
                   "start programming '" + q.program_name() + "': already recording '" + r.learning_program + "'");
            return;
        }
        r.learning = true;
        r.learning_program = q.program_name();
        r.recorded.clear();
        decide(r, id, msg::ARBITRATION_NONE, "learning: recording program '" + q.program_name() + "'");
        return;
    case msg::TASK_FINISH_PROGRAMMING: {
        if (!r.learning) {
            decide(r, id, msg::ARBITRATION_REJECT, "finish programming: no program is being recorded");
            return;
        }
        msg::Program p;
        p.name(r.learning_program);
        p.robot_kind(r.caps ? r.caps->robot_kind() : std::string());
        p.created(now);
        p.modified(now);
        p.revision(1);
        p.primitives(r.recorded);
        p.author(q.source());
        r.learning = false;
        library_[p.name()] = p;
        decide(r, id, msg::ARBITRATION_NONE,
               "learning: program '" + p.name() + "' stored with " + std::to_string(r.recorded.size()) + " primitives");
        r.recorded.clear();
        r.learning_program.clear();
        out_.program(p);
        return;
    }
    case msg::TASK_EXECUTE:
    case msg::TASK_EXECUTE_PROGRAM: break;
    }

    Task t;
    t.request = q;
    if (t.request.task().empty() && q.action() == msg::TASK_EXECUTE_PROGRAM) {
        t.request.task(q.program_name());
    }
    if (auto e = check(r, t.request, t.primitives)) {
        decide(r, id, msg::ARBITRATION_REJECT, *e);
        return;
    }
    bool met = true;
    if (auto e = check_preconditions(r, q, met)) {
        decide(r, id, msg::ARBITRATION_REJECT, *e);
        return;
    }
    if (!r.running) {
        if (!met) {
            decide(r, id, msg::ARBITRATION_REJECT, "task '" + t.request.task() + "': its preconditions do not hold");
            return;
        }
        // The robot is idle; suspended or queued tasks only exist behind a running one.
        r.running = std::move(t);
        decide(r, id, msg::ARBITRATION_START, "the robot was idle");
        send(r, now);
        return;
    }
    Features f;
    f.task = t.request.task();
    f.source = q.source();
    const long running_priority = r.running->request.priority();
    f.priority = q.priority() > running_priority   ? Compare::kHigher
                 : q.priority() == running_priority ? Compare::kEqual
                                                    : Compare::kLower;
    f.precondition = q.preconditions().empty() ? Precondition::kNone : met ? Precondition::kMet : Precondition::kUnmet;
    f.same_postcondition = postcondition(r, t) == postcondition(r, *r.running);
    const Decision d = policy_.decide(f);
    std::string why = "rule " + d.rule + ": " + d.reason;
    switch (d.outcome) {
    case Outcome::kReject: decide(r, id, msg::ARBITRATION_REJECT, why); return;
    case Outcome::kFifo:
        r.queued.push_back(std::move(t));
        decide(r, id, msg::ARBITRATION_FIFO, why);
        return;
    case Outcome::kPreemption:
        halt(r, id, now);
        r.suspended.push_back(std::move(*r.running));
        r.running = std::move(t);
        decide(r, id, msg::ARBITRATION_PREEMPTION, why);
        send(r, now);
        return;
    case Outcome::kOverride:
        if (t.primitives.front().primitive() != "Stop") {
            halt(r, id, now);
        }
        r.command_id.clear();
        if (d.drop_all) {
            r.suspended.clear();
            r.queued.clear();
        }
        r.running = std::move(t);
        decide(r, id, msg::ARBITRATION_OVERRIDE, why);
        send(r, now);
        return;
    }
}

void Arbiter::on_primitive_status(const msg::PrimitiveStatus& s, int64_t now)
{
    const auto it = robots_.find(s.robot_id());
    if (it == robots_.end()) {
        return;
    }
    Robot& r = it->second;
    if (!r.running || r.command_id.empty() || s.command_id() != r.command_id) {
        return;  // not the command we wait for (a halt, a superseded one, someone else's)
    }
    Task& t = *r.running;
    switch (s.state()) {
    case msg::PRIMITIVE_ACCEPTED:
    case msg::PRIMITIVE_RUNNING: return;
    case msg::PRIMITIVE_SUCCEEDED: {
        const msg::PrimitiveCall& done = t.primitives[t.next];
        if (r.learning) {
            r.recorded.push_back(done);
        }
        if (done.primitive() == "Vacuum") {
            for (const auto& p : done.parameters()) {
                if (p.name() == "state") {
                    r.vacuum_on = p.word() == "on";
                }
            }
        }
        ++t.next;
        r.command_id.clear();
        if (t.next < t.primitives.size()) {
            r.dirty = true;
            send(r, now);
        } else {
            finish_running(r, "task '" + t.request.task() + "' completed (" + std::to_string(t.primitives.size()) +
                                  " primitives)", now);
        }
        return;
    }
    case msg::PRIMITIVE_FAILED:
    case msg::PRIMITIVE_PREEMPTED:
    case msg::PRIMITIVE_REJECTED: {
        const char* what = s.state() == msg::PRIMITIVE_FAILED     ? "failed"
                           : s.state() == msg::PRIMITIVE_REJECTED ? "was rejected"
                                                                  : "was preempted on the robot";
        finish_running(r, "task '" + t.request.task() + "' ended: primitive " + std::to_string(t.next) + " (" +
                              t.primitives[t.next].primitive() + ") " + what + ": " + s.message(), now);
        return;
    }
    }
}

std::optional<msg::ArbitrationStatus> Arbiter::status(const std::string& robot_id, int64_t now) const
{
    const auto it = robots_.find(robot_id);
    if (it == robots_.end()) {
        return std::nullopt;
    }
    const Robot& r = it->second;
    msg::ArbitrationStatus s;
    s.robot_id(r.id);
    s.stamp(now);
    if (r.running) {
        s.running({summary(r.running->request, r.running->next, r.running->primitives.size())});
    }
    for (auto t = r.suspended.rbegin(); t != r.suspended.rend() && s.suspended().size() < config_.status_list_limit; ++t) {
        s.suspended().push_back(summary(t->request, t->next, t->primitives.size()));
    }
    for (auto t = r.queued.begin(); t != r.queued.end() && s.queued().size() < config_.status_list_limit; ++t) {
        s.queued().push_back(summary(t->request, t->next, t->primitives.size()));
    }
    s.last_outcome(r.last_outcome);
    s.last_request_id(r.last_request_id);
    s.last_reason(r.last_reason);
    s.learning(r.learning);
    s.learning_program(r.learning_program);
    return s;
}

void Arbiter::shutdown(const std::string& reason, int64_t now)
{
    for (auto& [id, r] : robots_) {
        halt(r, "shutdown", now);
        if (r.running) {
            decide(r, r.running->request.request_id(), msg::ARBITRATION_OVERRIDE, reason);
        }
        r.running.reset();
        r.suspended.clear();
        r.queued.clear();
        r.dirty = true;
    }
    tick(now);
}

int64_t Arbiter::next_tick(int64_t now) const
{
    const auto period = static_cast<int64_t>(config_.heartbeat_period * 1e9);
    const auto min_period = static_cast<int64_t>(config_.status_min_period * 1e9);
    int64_t next = now + period;
    for (const auto& [id, r] : robots_) {
        if (!r.published) {
            return now;
        }
        const bool coalesce = r.suspended.size() + r.queued.size() > config_.status_coalesce_above;
        next = std::min(next, r.last_published + (r.dirty ? (coalesce ? min_period : 0) : period));
    }
    return next;
}

void Arbiter::tick(int64_t now)
{
    const auto period = static_cast<int64_t>(config_.heartbeat_period * 1e9);
    const auto min_period = static_cast<int64_t>(config_.status_min_period * 1e9);
    for (auto& [id, r] : robots_) {
        const int64_t age = now - r.last_published;
        const bool coalesce = r.suspended.size() + r.queued.size() > config_.status_coalesce_above;
        if (!r.published || age >= period || (r.dirty && (!coalesce || age >= min_period))) {
            out_.status(*status(id, now));
            r.dirty = false;
            r.published = true;
            r.last_published = now;
        }
    }
}

}  // namespace pbi::arbitration
