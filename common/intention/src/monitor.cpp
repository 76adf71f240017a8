#include "intention/monitor.hpp"

#include <algorithm>
#include <cmath>

namespace pbi::intention {

namespace {
constexpr std::size_t kMaxRecent = 5 * 3600;  // an hour at 5 Hz

bool same_calls(const std::vector<msg::PrimitiveCall>& a, const std::vector<msg::PrimitiveCall>& b)
{
    return a == b;
}
}  // namespace

Monitor::Monitor(MonitorConfig config) : config_(config) { rebuild(); }

void Monitor::set_program(const std::string& name, std::vector<msg::PrimitiveCall> primitives)
{
    auto it = programs_.find(name);
    if (it != programs_.end() && same_calls(it->second.primitives, primitives)) {
        return;
    }
    Entry& e = programs_[name];
    const bool had_model = e.model.has_value();
    e.primitives = std::move(primitives);
    e.model.reset();
    if (had_model) {
        rebuild();
    }
}

void Monitor::remove_program(const std::string& name)
{
    auto it = programs_.find(name);
    if (it == programs_.end()) {
        return;
    }
    const bool had_model = it->second.model.has_value();
    programs_.erase(it);
    if (had_model) {
        rebuild();
    }
}

void Monitor::set_library(const std::map<std::string, std::vector<msg::PrimitiveCall>>& library)
{
    std::vector<std::string> gone;
    for (const auto& [name, e] : programs_) {
        if (!library.count(name)) {
            gone.push_back(name);
        }
    }
    for (const auto& name : gone) {
        remove_program(name);
    }
    for (const auto& [name, calls] : library) {
        set_program(name, calls);
    }
}

Expected<bool> Monitor::program_started(const std::string& name, double t)
{
    auto it = programs_.find(name);
    if (it == programs_.end()) {
        return Error{"program '" + name + "' started, but it is not in the library"};
    }
    it->second.running = true;
    it->second.started = t;
    it->second.spans.clear();
    clear_suppression();
    episode_program_.clear();
    return true;
}

Expected<bool> Monitor::primitive_started(const std::string& name, std::size_t index, double t)
{
    auto it = programs_.find(name);
    if (it == programs_.end() || !it->second.running) {
        return Error{"primitive " + std::to_string(index) + " of program '" + name +
                     "' started, but that program is not running"};
    }
    Entry& e = it->second;
    if (index >= e.primitives.size()) {
        return Error{"primitive " + std::to_string(index) + " of program '" + name + "' started, but it has " +
                     std::to_string(e.primitives.size()) + " primitives"};
    }
    if (e.spans.size() <= index) {
        e.spans.resize(index + 1, ActionSpan{t, t});
    }
    e.spans[index] = {t, t};
    return true;
}

Expected<bool> Monitor::primitive_ended(const std::string& name, std::size_t index, double t)
{
    auto it = programs_.find(name);
    if (it == programs_.end() || !it->second.running) {
        return Error{"primitive " + std::to_string(index) + " of program '" + name +
                     "' ended, but that program is not running"};
    }
    Entry& e = it->second;
    if (index >= e.primitives.size()) {
        return Error{"primitive " + std::to_string(index) + " of program '" + name + "' ended, but it has " +
                     std::to_string(e.primitives.size()) + " primitives"};
    }
    if (e.spans.size() <= index) {
        e.spans.resize(index + 1, ActionSpan{t, t});  // its start was not seen: a point
    }
    e.spans[index].end = t;
    return true;
}

void Monitor::program_aborted(const std::string& name)
{
    auto it = programs_.find(name);
    if (it != programs_.end()) {
        it->second.running = false;
        it->second.spans.clear();
    }
    clear_suppression();
    if (std::none_of(programs_.begin(), programs_.end(), [](const auto& kv) { return kv.second.running; })) {
        recent_.clear();
    }
}

Expected<bool> Monitor::program_ended(const std::string& name, Execution execution)
{
    auto it = programs_.find(name);
    if (it == programs_.end()) {
        return Error{"program '" + name + "' ended, but it is not in the library"};
    }
    Entry& e = it->second;
    const bool was_running = e.running;
    e.running = false;
    clear_suppression();
    if (execution.actions.empty()) {
        execution.actions = e.spans;
    }
    e.spans.clear();
    if (execution.poses.empty() && was_running) {
        for (const auto& o : recent_) {
            if (o.t >= e.started) {
                execution.poses.push_back(o);
            }
        }
    }
    if (std::none_of(programs_.begin(), programs_.end(), [](const auto& kv) { return kv.second.running; })) {
        recent_.clear();
    }
    if (e.model) {
        ProgramModel updated = *e.model;
        auto r = updated.update(execution);
        if (!r) {
            return r.error();
        }
        e.model = std::move(updated);
    } else {
        auto m = ProgramModel::build(name, e.primitives, {execution}, config_.model);
        if (!m) {
            return m.error();
        }
        e.model = std::move(*m);
    }
    rebuild();
    return true;
}

void Monitor::rebuild()
{
    std::vector<const ProgramModel*> models;
    for (const auto& [name, e] : programs_) {
        if (e.model) {
            models.push_back(&*e.model);
        }
    }
    network_ = std::make_unique<Network>(models, config_.network);
    labels_ = std::make_shared<const std::vector<std::string>>(network_->labels());
    best_program_ = -2;
    run_length_ = 0;
    episode_program_.clear();
}

void Monitor::clear_suppression()
{
    declined_.clear();
    other_run_ = 0;
}

void Monitor::decline(const std::string& suggestion_id)
{
    if (!episode_id_.empty() && suggestion_id == episode_id_) {
        declined_ = episode_program_.empty() ? suggestion_id.substr(0, suggestion_id.rfind('#')) : episode_program_;
        other_run_ = 0;
    }
}

void Monitor::accept(const std::string& suggestion_id) { decline(suggestion_id); }

void Monitor::user_activity()
{
    clear_suppression();
    episode_program_.clear();
}

void Monitor::reset_recognition()
{
    network_->reset();
    best_program_ = -2;
    run_length_ = 0;
    episode_program_.clear();
    clear_suppression();
}

const ProgramModel* Monitor::model(const std::string& name) const
{
    auto it = programs_.find(name);
    return it == programs_.end() || !it->second.model ? nullptr : &*it->second.model;
}

std::vector<const ProgramModel*> Monitor::models() const
{
    std::vector<const ProgramModel*> out;
    for (const auto& [name, e] : programs_) {
        if (e.model) {
            out.push_back(&*e.model);
        }
    }
    return out;
}

Expected<bool> Monitor::restore_model(ProgramModel model)
{
    auto it = programs_.find(model.name());
    if (it == programs_.end()) {
        return Error{"model of program '" + model.name() + "': the program is not in the library"};
    }
    if (!same_calls(it->second.primitives, model.primitives())) {
        return Error{"model of program '" + model.name() + "': the program's primitives have changed since (" +
                     std::to_string(model.primitives().size()) + " modelled, " +
                     std::to_string(it->second.primitives.size()) + " now)"};
    }
    it->second.model = std::move(model);
    rebuild();
    return true;
}

bool Monitor::running(const std::string& name) const
{
    auto it = programs_.find(name);
    return it != programs_.end() && it->second.running;
}

std::optional<Tick> Monitor::observe(const Observation& o)
{
    if (!std::isfinite(o.t) || !std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.theta)) {
        return std::nullopt;
    }
    if (have_tick_ && o.t < last_t_) {
        return std::nullopt;
    }
    const auto tick = static_cast<int64_t>(std::floor(o.t / config_.sample_period));
    if (have_tick_ && tick == last_tick_) {
        return std::nullopt;
    }
    have_tick_ = true;
    last_tick_ = tick;
    last_t_ = o.t;
    if (std::any_of(programs_.begin(), programs_.end(), [](const auto& kv) { return kv.second.running; }) &&
        recent_.size() < kMaxRecent) {
        recent_.push_back(o);
    }

    Network& net = *network_;
    net.step(o);
    Tick out;
    out.trellis.frame = frame_++;
    out.trellis.t = o.t;
    out.trellis.labels = labels_;
    const double floor_log = std::log(config_.network.epsilon);
    out.trellis.log_scores.reserve(net.state_count());
    for (double v : net.tokens()) {
        out.trellis.log_scores.push_back(v > 0 ? std::max(std::log(v), floor_log) : floor_log);
    }
    const std::size_t best = net.best();
    out.trellis.best = best;
    out.trellis.best_label = (*labels_)[best];

    const int p = net.program_of(best);
    if (p == best_program_) {
        ++run_length_;
    } else {
        best_program_ = p;
        run_length_ = 1;
    }
    const std::string name = p >= 0 ? net.program_name(static_cast<std::size_t>(p)) : std::string();
    if (!episode_program_.empty()) {
        episode_other_ = name == episode_program_ ? 0 : episode_other_ + 1;
        if (episode_other_ >= config_.min_steps) {
            episode_program_.clear();
        }
    }
    if (!declined_.empty()) {
        other_run_ = name == declined_ ? 0 : other_run_ + 1;
        if (other_run_ >= config_.min_steps) {
            clear_suppression();
        }
    }
    if (p < 0) {
        return out;
    }
    const auto& entry = programs_.at(name);
    const uint32_t k = net.index_in_program(best);
    const std::size_t n = entry.primitives.size();
    if (k < 1 + config_.min_state || k > n || entry.running || name == declined_ || run_length_ < config_.min_steps) {
        return out;
    }
    double confidence = 0;
    const std::size_t off = net.program_offset(static_cast<std::size_t>(p));
    for (std::size_t i = 0; i < net.program_states(static_cast<std::size_t>(p)); ++i) {
        confidence += net.tokens()[off + i];
    }
    confidence = std::clamp(confidence, 0.0, 1.0);
    if (confidence < config_.min_confidence) {
        return out;
    }
    const uint32_t state = k - 1;
    if (episode_program_ == name && state <= episode_state_) {
        return out;
    }
    if (episode_program_ != name) {
        episode_program_ = name;
        episode_id_ = name + "#" + std::to_string(++suggestions_);
        episode_other_ = 0;
    }
    episode_state_ = state;
    Suggestion s;
    s.id = episode_id_;
    s.program = name;
    s.state = state;
    s.confidence = confidence;
    s.remaining.assign(entry.primitives.begin() + state, entry.primitives.end());
    out.suggestion = std::move(s);
    return out;
}

}  // namespace pbi::intention
