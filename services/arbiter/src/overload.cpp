#include "arbiter_service/overload.hpp"

#include <algorithm>

namespace pbi::arbiter_service {

bool is_execute(const msg::TaskRequest& r)
{
    return r.action() == msg::TASK_EXECUTE || r.action() == msg::TASK_EXECUTE_PROGRAM;
}
bool is_stop_task(const msg::TaskRequest& r) { return r.action() == msg::TASK_EXECUTE && r.task() == "Stop"; }
bool drops_every_task(const msg::TaskRequest& r) { return r.action() == msg::TASK_CANCEL || is_stop_task(r); }

std::string Overload::reason(const Kept& k, const std::string& source) const
{
    std::string s = "overload: ";
    s.append(std::to_string(k.count)).append(k.count == 1 ? " request" : " requests");
    if (!source.empty()) {
        s.append(" from source '").append(source).append("'");
    }
    s.append(" refused (newest ").append(k.request_id).append("): ");
    if (k.why == Refusal::kRate && k.robot_rate) {
        s.append("more than ").append(std::to_string(static_cast<long>(config_.robot_request_rate)));
        s.append(" requests a second for this robot from all sources (bursts of ");
        s.append(std::to_string(static_cast<long>(config_.robot_request_burst))).append("); a Stop always passes");
    } else if (k.why == Refusal::kRate) {
        s.append("more than ").append(std::to_string(static_cast<long>(config_.request_rate)));
        s.append(" requests a second from this source (bursts of ");
        s.append(std::to_string(static_cast<long>(config_.request_burst))).append("); a Stop always passes");
    } else if (k.why == Refusal::kOvertaken) {
        s.append("a Stop or cancel for this robot that arrived later was handled first (it goes ahead of the "
                 "backlog), and it drops every task that came before it");
    } else if (k.why == Refusal::kInboxFull) {
        s.append("the arbiter's inbox holds ").append(std::to_string(config_.request_lane));
        s.append(" waiting requests; send fewer, or a Stop or a higher priority, which do not wait");
    } else {
        s.append("the robot has ").append(std::to_string(config_.max_pending));
        s.append(" or more suspended and queued tasks; only a Stop or a request above all of them is taken until they drain");
    }
    return s;
}

const char* to_string(Refusal r)
{
    switch (r) {
    case Refusal::kInboxFull: return "inbox_full";
    case Refusal::kQueueFull: return "queue_full";
    case Refusal::kRate: return "rate";
    case Refusal::kOvertaken: return "overtaken";
    }
    return "?";
}

Overload::Overload(OverloadConfig config) : config_(config) {}

Lane Overload::classify(const msg::TaskRequest& r) const
{
    if (drops_every_task(r)) return Lane::kStop;
    // Programming control ("program one", "complete") keeps its order with the requests
    // that follow it, which on an idle robot outrank: the same lane.
    if (!is_execute(r)) return Lane::kOutranking;
    std::lock_guard lock(mutex_);
    const auto it = top_.find(r.robot_id());
    return it != top_.end() && r.priority() > it->second ? Lane::kOutranking : Lane::kOrdinary;
}

void Overload::note_status(const msg::ArbitrationStatus& s)
{
    Load load;
    load.pending = s.suspended().size() + s.queued().size();
    for (const auto* list : {&s.running(), &s.suspended(), &s.queued()}) {
        for (const auto& t : *list) {
            load.top = std::max<long>(load.top, t.priority());
        }
    }
    load_[s.robot_id()] = load;
    std::lock_guard lock(mutex_);
    top_[s.robot_id()] = load.top;
}

bool Overload::admit(const msg::TaskRequest& r)
{
    if (!is_execute(r) || drops_every_task(r)) {
        ++accepted_;
        return true;
    }
    auto it = load_.find(r.robot_id());
    if (it == load_.end()) {
        if (load_.size() >= kMaxRobots) {  // invented robot ids: the arbiter rejects them, nothing queues
            ++accepted_;
            return true;
        }
        it = load_.emplace(r.robot_id(), Load{}).first;
    }
    Load& load = it->second;
    const bool outranks = r.priority() > load.top;
    if (config_.max_pending > 0 && load.pending >= config_.max_pending && !outranks) {
        refuse(r, Refusal::kQueueFull);
        return false;
    }
    // Until the next status: it may queue (or suspend the running task), and it may be
    // the robot's new top.
    ++load.pending;
    load.top = std::max<long>(load.top, r.priority());
    ++accepted_;
    return true;
}

Overload::Kept* Overload::kept(const msg::TaskRequest& r)
{
    auto robot = kept_.find(r.robot_id());
    if (robot == kept_.end()) {
        if (kept_.size() >= kMaxRobots) return nullptr;
        robot = kept_.emplace(r.robot_id(), std::map<std::string, Kept>{}).first;
    }
    auto& sources = robot->second;
    static const std::string kOthers(1, '*');
    const bool room = sources.count(r.source()) > 0 || sources.size() < kMaxSourcesPerRobot;
    return &sources[room ? r.source() : kOthers];
}

bool Overload::Bucket::take(double rate, double burst, std::chrono::steady_clock::time_point now)
{
    if (tokens < 0) {
        tokens = burst;
    } else {
        const double dt = std::max(0.0, std::chrono::duration<double>(now - refilled).count());
        tokens = std::min(burst, tokens + dt * rate);
    }
    refilled = now;
    if (tokens < 1) return false;
    tokens -= 1;
    return true;
}

bool Overload::within_rate(const msg::TaskRequest& r, std::chrono::steady_clock::time_point now)
{
    if ((config_.request_rate <= 0 && config_.robot_request_rate <= 0) || drops_every_task(r)) return true;
    std::lock_guard lock(mutex_);
    Kept* k = kept(r);
    if (!k) return true;  // too many robots: the other bounds still hold
    // The source's own allowance first: a flooder spends its own, not the robot's.
    const bool source_ok = config_.request_rate <= 0 || k->rate.take(config_.request_rate, config_.request_burst, now);
    const bool robot_ok = !source_ok || config_.robot_request_rate <= 0 ||
                          robot_rate_[r.robot_id()].take(config_.robot_request_rate, config_.robot_request_burst, now);
    if (source_ok && robot_ok) return true;
    ++refused_;
    ++rate_limited_;
    k->request_id = r.request_id();
    ++k->count;
    k->why = Refusal::kRate;
    k->robot_rate = source_ok;
    return false;
}

void Overload::refuse(const msg::TaskRequest& r, Refusal why)
{
    std::lock_guard lock(mutex_);
    ++(why == Refusal::kInboxFull ? dropped_ : refused_);
    if (why == Refusal::kRate) ++rate_limited_;
    Kept* k = kept(r);
    if (!k) return;  // counted, not answered
    k->request_id = r.request_id();
    ++k->count;
    k->why = why;
}

std::vector<Answer> Overload::take_answers(std::chrono::steady_clock::time_point now)
{
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(config_.answer_period));
    std::vector<Answer> out;
    std::lock_guard lock(mutex_);
    for (auto& [robot, sources] : kept_) {
        for (auto& [source, k] : sources) {
            if (k.count == 0 || (k.last_answer != std::chrono::steady_clock::time_point{} && now - k.last_answer < period)) {
                continue;
            }
            Answer a;
            a.robot_id = robot;
            a.source = source;
            a.request_id = k.request_id;
            a.count = k.count;
            a.why = k.why;
            a.reason = reason(k, source);
            out.push_back(std::move(a));
            k.count = 0;
            k.last_answer = now;
        }
    }
    return out;
}

bool Overload::log_due(std::chrono::steady_clock::time_point now)
{
    const uint64_t total = dropped() + refused();
    if (total == logged_at_) return false;
    if (logged_at_ != 0 && now - last_log_ < std::chrono::seconds(1)) return false;
    logged_at_ = total;
    last_log_ = now;
    return true;
}

uint64_t Overload::dropped() const
{
    std::lock_guard lock(mutex_);
    return dropped_;
}
uint64_t Overload::refused() const
{
    std::lock_guard lock(mutex_);
    return refused_;
}
uint64_t Overload::rate_limited() const
{
    std::lock_guard lock(mutex_);
    return rate_limited_;
}

}  // namespace pbi::arbiter_service
