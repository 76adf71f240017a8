#include "intention/monitor_seam.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include <spdlog/spdlog.h>

#include "app/log.hpp"
#include "intention/store.hpp"

namespace pbi::intention {

namespace fs = std::filesystem;

namespace {

std::string fixed(double v, int digits)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

}  // namespace

std::optional<std::size_t> primitive_index(const std::string& command_id, const std::string& request_id)
{
    if (command_id.size() <= request_id.size() + 1 || command_id.compare(0, request_id.size(), request_id) != 0 ||
        command_id[request_id.size()] != '/') {
        return std::nullopt;
    }
    std::size_t pos = request_id.size() + 1, index = 0;
    bool digits = false;
    for (; pos < command_id.size() && command_id[pos] >= '0' && command_id[pos] <= '9'; ++pos) {
        index = index * 10 + static_cast<std::size_t>(command_id[pos] - '0');
        digits = true;
    }
    if (!digits || pos >= command_id.size() || command_id[pos] != '.') {
        return std::nullopt;
    }
    return index;
}

int64_t MonitorSeam::system_wall_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

MonitorSeam::MonitorSeam(MonitorSeamConfig config, SeamOutputs& out, WallClock wall)
    : config_(std::move(config)), out_(out), wall_(std::move(wall))
{
    for (const auto& id : config_.robots) {
        robots_.emplace(id, std::make_unique<Robot>(config_.monitor));
    }
}

MonitorSeam::Robot* MonitorSeam::robot(const std::string& id)
{
    const auto it = robots_.find(id);
    return it == robots_.end() ? nullptr : it->second.get();
}

const Monitor* MonitorSeam::monitor(const std::string& id) const
{
    const auto it = robots_.find(id);
    return it == robots_.end() ? nullptr : &it->second->monitor;
}

bool MonitorSeam::busy(const std::string& id) const
{
    const auto it = robots_.find(id);
    return it != robots_.end() && it->second->busy;
}

double MonitorSeam::now_t(const Robot& r, int64_t stamp) const
{
    return r.have_pose ? r.last.t : static_cast<double>(stamp) * 1e-9;
}

std::size_t MonitorSeam::restore()
{
    std::error_code ec;
    if (config_.models_file.empty()) {
        return 0;
    }
    if (!fs::exists(config_.models_file, ec)) {
        spdlog::info("intention models file={} models=0 (none yet)", config_.models_file);
        return 0;
    }
    auto loaded = load_models(config_.models_file);
    if (!loaded) {
        const std::string aside = config_.models_file + ".damaged";
        fs::rename(config_.models_file, aside, ec);
        spdlog::error("intention models not used reason={} moved_to={}", app::quoted(loaded.error().message()), aside);
        return 0;
    }
    std::size_t restored = 0;
    for (const auto& m : *loaded) {
        bool ok = true;
        for (auto& [id, r] : robots_) {
            if (auto done = r->monitor.restore_model(m); !done) {
                spdlog::info("intention model not restored program={} reason={}", m.name(), app::quoted(done.error().message()));
                ok = false;
                break;
            }
        }
        restored += ok;
    }
    if (auto answers = load_answers(config_.models_file)) {
        for (const auto& [program, a] : *answers) {
            for (auto& [id, r] : robots_) {
                r->monitor.restore_answers(program, a);
            }
        }
    }
    spdlog::info("intention models file={} models={} restored={}", config_.models_file, loaded->size(), restored);
    return restored;
}

void MonitorSeam::share_answers(const Robot& from)
{
    for (auto& [id, r] : robots_) {
        if (r.get() != &from) {
            for (const auto& [program, a] : from.monitor.answers()) {
                r->monitor.restore_answers(program, a);
            }
        }
    }
    save();
}

void MonitorSeam::save()
{
    if (robots_.empty() || config_.models_file.empty()) {
        return;
    }
    std::error_code ec;
    fs::create_directories(fs::path(config_.models_file).parent_path(), ec);
    const Monitor& first = robots_.begin()->second->monitor;
    const auto models = first.models();
    if (auto s = save_models(config_.models_file, models, first.answers()); !s) {
        spdlog::error("intention models not saved reason={}", app::quoted(s.error().message()));
    } else {
        spdlog::info("intention models saved file={} models={}", config_.models_file, models.size());
    }
}

void MonitorSeam::on_library(const std::map<std::string, msg::Program>& programs)
{
    std::map<std::string, std::vector<msg::PrimitiveCall>> lib;
    for (const auto& [name, p] : programs) {
        lib[name] = p.primitives();
    }
    for (auto& [id, r] : robots_) {
        r->monitor.set_library(lib);
    }
}

void MonitorSeam::on_task_status(const msg::ArbitrationStatus& s)
{
    Robot* r = robot(s.robot_id());
    if (!r) {
        return;
    }
    const double t = now_t(*r, s.stamp());
    r->monitor.set_teaching(s.learning());  // nothing is offered while a program is taught
    // Which tasks the robot has: a program (running or suspended), our suggestions.
    const msg::TaskSummary* program = nullptr;
    bool suggestion = false;
    auto look = [&](const std::vector<msg::TaskSummary>& tasks, bool may_be_program) {
        for (const auto& k : tasks) {
            if (may_be_program && !k.program_name().empty() && !program) {
                program = &k;
            }
            suggestion = suggestion || r->suggestion_tasks.count(k.request_id()) > 0;
        }
    };
    look(s.running(), true);
    look(s.suspended(), true);
    look(s.queued(), false);
    r->busy = program != nullptr || suggestion;
    for (auto it = r->suggestion_tasks.begin(); it != r->suggestion_tasks.end();) {
        bool present = false;
        for (const auto* list : {&s.running(), &s.suspended(), &s.queued()}) {
            for (const auto& k : *list) {
                present = present || k.request_id() == *it;
            }
        }
        it = present || (s.last_request_id() == *it && s.last_outcome() != msg::ARBITRATION_COMPLETE &&
                         s.last_outcome() != msg::ARBITRATION_REJECT && s.last_outcome() != msg::ARBITRATION_OVERRIDE)
                 ? std::next(it)
                 : r->suggestion_tasks.erase(it);
    }
    if (r->run && !r->run->ending) {
        bool present = false;  // still running, suspended or queued
        for (const auto* list : {&s.running(), &s.suspended(), &s.queued()}) {
            for (const auto& k : *list) {
                present = present || k.request_id() == r->run->request_id;
            }
        }
        if ((s.last_request_id() == r->run->request_id && s.last_outcome() == msg::ARBITRATION_COMPLETE) || !present) {
            // Ended (completed, failed, dropped by an override or a Stop). Whether every
            // primitive succeeded is known from the primitive statuses, which may arrive
            // after this status: decided now if they have, else by tick() within a second.
            r->run->ending = wall_();
            if (r->run->last_done == static_cast<long>(r->run->count) - 1) {
                ended(s.robot_id(), *r);
            }
        }
    }
    if (!r->run && program && !s.running().empty() && s.running()[0].request_id() == program->request_id() &&
        !r->finished.count(program->request_id())) {
        if (auto ok = r->monitor.program_started(program->program_name(), t); !ok) {
            spdlog::warn("intention program not followed robot_id={} reason={}", s.robot_id(), app::quoted(ok.error().message()));
            r->finished.insert(program->request_id());
            return;
        }
        Run run;
        run.request_id = program->request_id();
        run.program = program->program_name();
        run.count = program->primitive_count();
        r->run = std::move(run);
        spdlog::info("intention program started robot_id={} program={} request_id={}", s.robot_id(), r->run->program,
                     r->run->request_id);
    }
}

void MonitorSeam::ended(const std::string& robot_id, Robot& r)
{
    Run run = std::move(*r.run);
    r.run.reset();
    r.finished.insert(run.request_id);
    if (run.count == 0 || run.last_done != static_cast<long>(run.count) - 1) {
        spdlog::info("intention program aborted robot_id={} program={} done={} of={}", robot_id, run.program,
                     run.last_done + 1, run.count);
        r.monitor.program_aborted(run.program);
        return;
    }
    auto ok = r.monitor.program_ended(run.program, {});
    if (!ok) {
        spdlog::warn("intention execution not learnt robot_id={} reason={}", robot_id, app::quoted(ok.error().message()));
        return;
    }
    const ProgramModel* m = r.monitor.model(run.program);
    if (!m) {
        return;
    }
    for (auto& [id, other] : robots_) {
        if (other.get() != &r) {
            if (auto done = other->monitor.restore_model(*m); !done) {
                spdlog::warn("intention model not shared robot_id={} reason={}", id, app::quoted(done.error().message()));
            }
        }
    }
    spdlog::info("intention model learnt robot_id={} program={} states={}", robot_id, run.program, m->primitives().size() + 2);
    save();
}

void MonitorSeam::on_primitive_status(const msg::PrimitiveStatus& p)
{
    Robot* r = robot(p.robot_id());
    if (!r || !r->run) {
        return;
    }
    const auto index = primitive_index(p.command_id(), r->run->request_id);
    if (!index || *index >= r->run->count) {
        return;
    }
    const double t = static_cast<double>(p.stamp()) * 1e-9 + r->offset;  // the robot's clock, as its poses
    auto start = [&] {
        if (r->run->started.insert(*index).second) {
            if (auto ok = r->monitor.primitive_started(r->run->program, *index, t); !ok) {
                spdlog::warn("intention span robot_id={} reason={}", p.robot_id(), app::quoted(ok.error().message()));
            }
        }
    };
    if (p.state() == msg::PRIMITIVE_RUNNING) {
        start();
    } else if (p.state() == msg::PRIMITIVE_SUCCEEDED) {
        start();
        if (auto ok = r->monitor.primitive_ended(r->run->program, *index, t); !ok) {
            spdlog::warn("intention span robot_id={} reason={}", p.robot_id(), app::quoted(ok.error().message()));
        }
        r->run->last_done = static_cast<long>(*index);
        if (r->run->ending && *index + 1 == r->run->count) {
            ended(p.robot_id(), *r);
        }
    }
}

msg::Interpretation MonitorSeam::line(const std::string& robot_id, int64_t stamp) const
{
    msg::Interpretation i;
    i.robot_id(robot_id);
    i.interpretation_id(config_.id_prefix + "i" + std::to_string(seq_));
    i.stamp(stamp);
    i.understood(true);
    i.rule("suggestion");
    return i;
}

void MonitorSeam::on_robot_state(const msg::RobotState& s)
{
    Robot* r = robot(s.robot_id());
    if (!r) {
        return;
    }
    const double raw = static_cast<double>(s.stamp()) * 1e-9;
    if (r->have_pose && raw < r->raw_last - 0.5) {
        // The robot's clock went back (pbi-robot restarted): the Monitor takes only newer
        // poses, so this robot's times continue from where they were.
        r->offset += r->raw_last - raw + config_.monitor.sample_period;
        spdlog::info("intention robot clock went back robot_id={} by_s={}", s.robot_id(), fixed(r->raw_last - raw, 3));
        r->monitor.reset_recognition();
    }
    const Observation o{raw + r->offset, s.pose().x(), s.pose().y(), s.pose().theta()};
    if (!std::isfinite(o.t) || !std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.theta)) {
        return;
    }
    r->raw_last = raw;
    if (r->have_pose && o.t - r->last.t < 0.5 && std::hypot(o.x - r->last.x, o.y - r->last.y) > config_.jump) {
        spdlog::info("intention recognition restarts robot_id={} jump_m={}", s.robot_id(),
                     fixed(std::hypot(o.x - r->last.x, o.y - r->last.y), 2));
        r->monitor.reset_recognition();
    }
    r->have_pose = true;
    r->last = o;
    auto tick = r->monitor.observe(o);
    if (!tick) {
        return;
    }
    msg::IntentionTrellis t;
    t.robot_id(s.robot_id());
    t.stamp(s.stamp());
    t.frame(static_cast<uint32_t>(tick->trellis.frame));
    if (tick->trellis.labels) {
        t.state_labels(*tick->trellis.labels);
    }
    t.scores(tick->trellis.log_scores);
    t.best_state(tick->trellis.best_label);
    out_.trellis(t);
    if (!tick->suggestion) {
        return;
    }
    const Suggestion& g = *tick->suggestion;
    if (r->busy) {
        spdlog::debug("intention suggestion held robot_id={} id={} reason=busy", s.robot_id(), g.id);
        return;
    }
    const std::string id = config_.id_prefix + g.id;
    msg::Suggestion m;
    m.robot_id(s.robot_id());
    m.suggestion_id(id);
    m.stamp(wall_());
    m.program_name(g.program);
    m.state(g.state);
    m.confidence(g.confidence);
    m.remaining(g.remaining);
    for (const auto& c : g.candidates) {
        msg::SuggestionCandidate k;
        k.program_name(c.program);
        k.state(c.state);
        k.confidence(c.confidence);
        k.remaining(c.remaining);
        m.candidates().push_back(std::move(k));
    }
    const bool first = !r->issued.count(id);
    r->issued[id] = m;
    r->monitor_id[id] = g.id;
    out_.suggestion(m);
    spdlog::info("intention suggestion robot_id={} id={} program={} state={} confidence={} remaining={}", s.robot_id(), id,
                 g.program, g.state, fixed(g.confidence, 2), g.remaining.size());
    if (first) {
        ++seq_;
        msg::Interpretation i = line(s.robot_id(), m.stamp());
        std::string others;
        for (std::size_t k = 1; k < g.candidates.size(); ++k) {
            others += (k == 1 ? "; or is it " : " or ") + g.candidates[k].program + " (" + fixed(g.candidates[k].confidence, 2) + ")";
        }
        i.summary("suggesting the rest of program " + g.program + ": " + std::to_string(g.remaining.size()) +
                  " primitives from step " + std::to_string(g.state + 1) + " (confidence " + fixed(g.confidence, 2) +
                  (others.empty() ? "" : others + "?") +
                  "; say yes or no)");
        out_.interpretation(i);
    }
    if (r->issued.size() > 64) {  // keep the newest few; ids are increasing per program only
        r->issued.erase(r->issued.begin());
    }
}

void MonitorSeam::tick(int64_t now_ns)
{
    for (auto& [id, r] : robots_) {
        if (r->run && r->run->ending && now_ns - r->run->ending > 1'000'000'000) {
            ended(id, *r);
        }
    }
}

void MonitorSeam::on_user_request(const msg::TaskRequest& q)
{
    if (Robot* r = robot(q.robot_id())) {
        r->monitor.user_activity();
    }
}

void MonitorSeam::on_response(const msg::SuggestionResponse& a)
{
    Robot* r = robot(a.robot_id());
    if (!r || !answered_.insert(a.robot_id() + "\n" + a.suggestion_id()).second) {
        return;  // another robot's, or answered already (a GUI and the voice may both answer)
    }
    const auto it = r->issued.find(a.suggestion_id());
    if (it == r->issued.end()) {
        spdlog::info("intention response for an unknown suggestion robot_id={} id={} responder={}", a.robot_id(),
                     a.suggestion_id(), a.responder());
        return;
    }
    const msg::Suggestion& g = it->second;
    const std::string monitor_id = r->monitor_id[a.suggestion_id()];
    ++seq_;
    msg::Interpretation i = line(a.robot_id(), wall_());
    if (a.answer() == msg::SUGGESTION_DECLINE) {
        r->monitor.decline(monitor_id);
        share_answers(*r);
        i.summary("declined suggestion " + g.suggestion_id() + " (program " + g.program_name() + ", by " + a.responder() +
                  "): not suggested again until something else is done");
        out_.interpretation(i);
        return;
    }
    // The candidate picked (a GUI's "one or three?"); none or an unknown name: the best.
    const msg::SuggestionCandidate* picked = nullptr;
    for (const auto& c : g.candidates()) {
        if (c.program_name() == a.program_name()) {
            picked = &c;
        }
    }
    const std::string program = picked ? picked->program_name() : g.program_name();
    const auto& remaining = picked ? picked->remaining() : g.remaining();
    const uint32_t from = picked ? picked->state() : g.state();
    r->monitor.accept(monitor_id, program);
    share_answers(*r);
    msg::TaskRequest q;
    q.robot_id(a.robot_id());
    q.request_id(config_.id_prefix + "s" + std::to_string(seq_));
    q.stamp(wall_());
    q.action(msg::TASK_EXECUTE);
    q.task("Suggestion");
    q.priority(config_.priority);
    q.primitives(remaining);
    q.source("suggestion");
    r->suggestion_tasks.insert(q.request_id());
    r->busy = true;
    spdlog::info("suggestion request robot_id={} request_id={} primitives={}", q.robot_id(), q.request_id(),
                 q.primitives().size());
    out_.request(q);
    i.summary("running the rest of program " + program + " (suggestion " + g.suggestion_id() + ", accepted by " +
              a.responder() + "): " + std::to_string(remaining.size()) + " primitives from step " + std::to_string(from + 1));
    i.request_id(q.request_id());
    out_.interpretation(i);
}

}  // namespace pbi::intention
