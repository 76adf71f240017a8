#include "intention/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pbi::intention {

namespace {
constexpr std::size_t kMaxRecent = 5 * 3600;  // an hour at 5 Hz

bool share_a_program(const std::vector<Candidate>& a, const std::vector<Candidate>& b)
{
    return std::any_of(a.begin(), a.end(), [&](const Candidate& x) {
        return std::any_of(b.begin(), b.end(), [&](const Candidate& y) { return x.program == y.program; });
    });
}

// The best candidate's fields on the suggestion itself, as the message carries them.
Suggestion offer_of(std::vector<Candidate> candidates)
{
    Suggestion s;
    s.program = candidates.front().program;
    s.state = candidates.front().state;
    s.confidence = candidates.front().confidence;
    s.remaining = candidates.front().remaining;
    s.candidates = std::move(candidates);
    return s;
}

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
    end_episode();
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
    built_ = false;  // built when next needed: restoring N models builds it once, not N times
    calibrated_ = false;
    best_program_ = -2;
    run_length_ = 0;
    end_episode();
}

void Monitor::prepare_network() const
{
    if (!built_) {
        std::vector<const ProgramModel*> models;
        for (const auto& [name, e] : programs_) {
            if (e.model) {
                models.push_back(&*e.model);
            }
        }
        network_ = std::make_unique<Network>(models, config_.network);
        labels_ = std::make_shared<const std::vector<std::string>>(network_->labels());
        built_ = true;
        calibrated_ = false;
    }
    if (calibrated_) {
        return;
    }
    calibrated_ = true;
    if (config_.garbage_quantile <= 0 || config_.calibration_size == 0 || network_->program_count() == 0) {
        network_->set_garbage_level(std::nullopt);
        return;
    }
    // Poses spread evenly over the area the programs cover (their arcs' means, 0.5 m
    // around), headings evenly over the turn: a Halton sequence, the same every time.
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    std::vector<double> v;
    for (const auto* m : models()) {
        for (std::size_t k = 0; k < m->state_count(); ++k) {
            const auto& mean = m->self_arc(k).position.mean();
            x0 = std::min(x0, mean.x());
            x1 = std::max(x1, mean.x());
            y0 = std::min(y0, mean.y());
            y1 = std::max(y1, mean.y());
        }
    }
    const auto halton = [](std::size_t i, std::size_t base) {
        double f = 1, r = 0;
        for (; i > 0; i /= base) {
            f /= static_cast<double>(base);
            r += f * static_cast<double>(i % base);
        }
        return r;
    };
    for (std::size_t i = 1; i <= config_.calibration_size; ++i) {
        const Observation o{0, x0 - 0.5 + (x1 - x0 + 1) * halton(i, 2), y0 - 0.5 + (y1 - y0 + 1) * halton(i, 3),
                            -std::numbers::pi + 2 * std::numbers::pi * halton(i, 5)};
        v.push_back(network_->max_log_arc(o));
    }
    const auto k = static_cast<std::size_t>(std::clamp(config_.garbage_quantile, 0.0, 1.0) * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    network_->set_garbage_level(std::isfinite(v[k]) ? std::optional<double>(v[k]) : std::nullopt);
}

void Monitor::clear_suppression()
{
    declined_.clear();
    other_run_ = 0;
}

bool Monitor::declined(const std::string& program) const
{
    return std::find(declined_.begin(), declined_.end(), program) != declined_.end();
}

void Monitor::end_episode()
{
    episode_.clear();
    held_ = 0;
    held_offer_.clear();
}

void Monitor::answered(const std::string& program, double sign)
{
    Answers& a = answers_[program];
    (sign > 0 ? a.declines : a.accepts) += 1;
    a.offset = std::clamp(a.offset + sign * config_.answer_step, -config_.max_lower, config_.max_raise);
}

void Monitor::decline(const std::string& suggestion_id)
{
    if (episode_id_.empty() || suggestion_id != episode_id_ || episode_.empty()) {
        return;
    }
    declined_.clear();
    for (const auto& c : episode_) {
        answered(c.program, +1);
        declined_.push_back(c.program);
    }
    other_run_ = 0;
}

void Monitor::accept(const std::string& suggestion_id, const std::string& program)
{
    if (episode_id_.empty() || suggestion_id != episode_id_ || episode_.empty()) {
        return;
    }
    const bool known = std::any_of(episode_.begin(), episode_.end(), [&](const Candidate& c) { return c.program == program; });
    answered(known ? program : episode_.front().program, -1);
    declined_.clear();
    for (const auto& c : episode_) {
        declined_.push_back(c.program);  // not offered again until the episode is over
    }
    other_run_ = 0;
}

void Monitor::set_teaching(bool teaching)
{
    if (teaching && !teaching_) {
        end_episode();
    }
    teaching_ = teaching;
}

void Monitor::restore_answers(const std::string& program, Answers a)
{
    a.offset = std::clamp(a.offset, -config_.max_lower, config_.max_raise);
    answers_[program] = a;
}

int Monitor::hold_ticks(const std::string& program) const
{
    auto it = answers_.find(program);
    const double answers = it == answers_.end() || config_.answer_step <= 0 ? 0.0 : it->second.offset / config_.answer_step;
    return std::max(std::max(1, config_.min_steps / 2), static_cast<int>(std::lround(config_.min_steps * (1 + 0.5 * answers))));
}

double Monitor::threshold(const std::string& program) const
{
    const double p = std::clamp(config_.min_posterior, 1e-9, 1 - 1e-9);
    auto it = answers_.find(program);
    const double logit = std::log(p / (1 - p)) + (it == answers_.end() ? 0.0 : it->second.offset);
    return 1 / (1 + std::exp(-logit));
}

void Monitor::user_activity()
{
    clear_suppression();
    episode_.clear();  // a new episode; the evidence held so far still counts
}

void Monitor::reset_recognition()
{
    if (built_) {
        network_->reset();  // an unbuilt network starts reset
    }
    best_program_ = -2;
    run_length_ = 0;
    end_episode();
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
    if (model.options().goal_arcs != config_.model.goal_arcs) {
        // The densities as this Monitor makes them (the statistics hold both forms).
        ModelOptions options = model.options();
        options.goal_arcs = config_.model.goal_arcs;
        auto remade = model.with_options(options);
        if (!remade) {
            return Error{"model of program '" + model.name() + "': " + remade.error().message()};
        }
        model = std::move(*remade);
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
    const bool any_running = std::any_of(programs_.begin(), programs_.end(), [](const auto& kv) { return kv.second.running; });
    if (any_running && recent_.size() < kMaxRecent) {
        recent_.push_back(o);
    }

    prepare_network();
    Network& net = *network_;
    net.step(o);
    Tick out;
    out.trellis.frame = frame_++;
    out.trellis.t = o.t;
    out.trellis.labels = labels_;
    const double floor_log = std::log(config_.network.epsilon);
    out.trellis.log_scores.reserve(net.state_count());
    for (double v : net.log_tokens()) {
        out.trellis.log_scores.push_back(std::max(v, floor_log));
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
    if (!declined_.empty()) {
        other_run_ = declined(name) ? 0 : other_run_ + 1;
        if (other_run_ >= config_.min_steps) {
            clear_suppression();
        }
    }
    std::optional<Suggestion> offer;
    if (!teaching_) {
        offer = config_.rule == OfferRule::kPosterior ? posterior_offer(out.trellis.log_scores)
                                                      : best_state_offer(p, name);
    }
    // Held: an offer on every tick, each sharing a program with the one before.
    const bool continued = offer && held_ > 0 && share_a_program(offer->candidates, held_offer_);
    held_ = continued ? held_ + 1 : (offer ? 1 : 0);
    held_travel_ = continued ? held_travel_ + std::hypot(o.x - held_from_.x, o.y - held_from_.y) : 0.0;
    held_from_ = o;
    held_offer_ = offer ? offer->candidates : std::vector<Candidate>{};
    if (!episode_.empty()) {
        episode_other_ = offer && share_a_program(offer->candidates, episode_) ? 0 : episode_other_ + 1;
        if (episode_other_ >= config_.min_steps) {
            episode_.clear();
        }
    }
    // The first version's rule holds by itself (run_length_).
    int hold = 1;
    if (offer && config_.rule == OfferRule::kPosterior) {
        for (const auto& c : offer->candidates) {
            hold = std::max(hold, hold_ticks(c.program));
        }
    }
    const double travel = config_.rule == OfferRule::kPosterior ? config_.min_travel : 0.0;
    if (!offer || held_ < hold || held_travel_ < travel) {
        return out;
    }
    if (!episode_.empty()) {
        // The same episode: issued again only when its candidates change or one advances.
        bool changed = episode_.size() != offer->candidates.size();
        for (std::size_t i = 0; !changed && i < episode_.size(); ++i) {
            changed = episode_[i].program != offer->candidates[i].program || offer->candidates[i].state > episode_[i].state;
        }
        if (!changed) {
            return out;
        }
    } else {
        episode_id_ = offer->candidates.front().program + "#" + std::to_string(++suggestions_);
        episode_other_ = 0;
    }
    episode_ = offer->candidates;
    offer->id = episode_id_;
    out.suggestion = std::move(offer);
    return out;
}

Candidate Monitor::candidate(std::size_t program, std::size_t best_state, double posterior) const
{
    const Network& net = *network_;
    const auto& entry = programs_.at(net.program_name(program));
    Candidate c;
    c.program = net.program_name(program);
    c.state = net.index_in_program(best_state) - 1;
    c.confidence = std::clamp(posterior, 0.0, 1.0);
    c.remaining.assign(entry.primitives.begin() + c.state, entry.primitives.end());
    return c;
}

std::optional<Suggestion> Monitor::best_state_offer(int p, const std::string& name)
{
    const Network& net = *network_;
    if (p < 0) {
        return std::nullopt;
    }
    const auto& entry = programs_.at(name);
    const uint32_t k = net.index_in_program(net.best());
    const std::size_t n = entry.primitives.size();
    if (k < 1 + config_.min_state || k > n || entry.running || declined(name) || run_length_ < config_.min_steps) {
        return std::nullopt;
    }
    double share = 0;
    const std::size_t off = net.program_offset(static_cast<std::size_t>(p));
    for (std::size_t i = off; i < off + net.program_states(static_cast<std::size_t>(p)); ++i) {
        share += net.tokens()[i];
    }
    Candidate c = candidate(static_cast<std::size_t>(p), net.best(), share);
    if (c.confidence < config_.min_confidence) {
        return std::nullopt;
    }
    return offer_of({std::move(c)});
}

std::optional<Suggestion> Monitor::posterior_offer(const std::vector<double>& log_scores)
{
    const Network& net = *network_;
    const std::size_t programs = net.program_count();
    if (programs == 0) {
        return std::nullopt;
    }
    // delta^power: the tempered posterior, from the trellis's ln delta (tokens are 0 or at
    // least epsilon, so those are exact); normalised in the shares below.
    std::vector<double>& tokens = tempered_;
    tokens = net.tokens();
    double total = 0;
    const double power = config_.posterior_power;
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        double& v = tokens[i];
        v = power == 1 || v <= 0 ? v : std::exp(power * log_scores[i]);
        total += v;
    }
    struct Share {
        std::size_t program;
        double mass;
        std::size_t best_state;
    };
    std::vector<Share> shares(programs);
    for (std::size_t q = 0; q < programs; ++q) {
        Share s{q, 0.0, net.program_offset(q)};
        for (std::size_t i = net.program_offset(q); i < net.program_offset(q) + net.program_states(q); ++i) {
            s.mass += tokens[i];
            if (tokens[i] > tokens[s.best_state]) {
                s.best_state = i;
            }
        }
        s.mass /= total;
        shares[q] = s;
    }
    const std::size_t top = std::min(programs, config_.max_candidates + 1);
    std::partial_sort(shares.begin(), shares.begin() + static_cast<std::ptrdiff_t>(top), shares.end(),
                      [](const Share& a, const Share& b) { return a.mass > b.mass; });
    double group = 0, need = 0;
    std::size_t members = 0;
    bool enough = false;
    while (!enough && members < std::min(programs, config_.max_candidates)) {
        group += shares[members].mass;
        need = std::max(need, threshold(net.program_name(shares[members].program)));
        ++members;
        const double next = members < programs ? shares[members].mass : 0.0;
        enough = group >= need && group / (group + next) >= need;
    }
    if (!enough) {
        return std::nullopt;
    }
    std::vector<Candidate> offered;
    for (std::size_t m = 0; m < members; ++m) {
        const auto& name = net.program_name(shares[m].program);
        const auto& entry = programs_.at(name);
        const uint32_t k = net.index_in_program(shares[m].best_state);
        const std::size_t n = entry.primitives.size();
        bool ok = !entry.running && !declined(name) && k >= 1 + config_.min_state && k <= n;
        if (ok) {
            const std::size_t left = n - (k - 1);
            ok = left >= config_.min_remaining || static_cast<double>(left) >= config_.min_remaining_share * static_cast<double>(n);
        }
        if (ok) {
            offered.push_back(candidate(shares[m].program, shares[m].best_state, shares[m].mass));
        } else if (m == 0) {
            return std::nullopt;
        }
    }
    return offer_of(std::move(offered));
}

}  // namespace pbi::intention
