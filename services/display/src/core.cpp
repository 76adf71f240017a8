#include "display_service/core.hpp"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <pbi_idl/parameters.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "web/access.hpp"

namespace pbi::display_service {

using json = nlohmann::ordered_json;

namespace {

std::string dump(const json& j)
{
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

double r3(double v)
{
    return std::round(v * 1000) / 1000;
}

// A field the browser must send, of the given JSON type; throws with its name.
const json& field(const json& j, const char* name)
{
    if (!j.contains(name)) {
        throw std::invalid_argument(std::string("missing field '") + name + "'");
    }
    return j.at(name);
}
double number(const json& j, const char* name)
{
    const json& v = field(j, name);
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
        throw std::invalid_argument(std::string("field '") + name + "' must be a finite number, got " + v.dump());
    }
    return v.get<double>();
}
std::string text(const json& j, const char* name, std::size_t max)
{
    const json& v = field(j, name);
    if (!v.is_string() || v.get<std::string>().empty()) {
        throw std::invalid_argument(std::string("field '") + name + "' must be a non-empty string, got " + dump(v).substr(0, 60));
    }
    const std::string s = v.get<std::string>();
    if (s.size() > max) {
        throw std::invalid_argument(std::string("field '") + name + "' is longer than " + std::to_string(max) +
                                    " characters (" + std::to_string(s.size()) + ")");
    }
    return s;
}
double bounded(double v, const char* name, double limit)
{
    if (std::abs(v) > limit) {
        throw std::invalid_argument(std::string("field '") + name + "' must be within +-" + std::to_string(limit) +
                                    ", got " + std::to_string(v));
    }
    return v;
}
struct Unauthorised : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};
// Every number of an editor primitive finite and within `limit`; names within max_text.
void check_call(const msg::PrimitiveCall& c, const std::string& where, double limit, std::size_t max_text)
{
    if (c.primitive().empty() || c.primitive().size() > max_text) {
        throw std::invalid_argument(where + ".primitive must be a name of 1 to " + std::to_string(max_text) + " characters");
    }
    if (c.parameters().size() > 16) {
        throw std::invalid_argument(where + ": more than 16 parameters");
    }
    for (std::size_t k = 0; k < c.parameters().size(); ++k) {
        const auto& p = c.parameters()[k];
        const std::string at = where + ".parameters[" + std::to_string(k) + "]";
        if (p.name().size() > max_text || p.word().size() > max_text || p.values().size() > 64 || p.points().size() > 64) {
            throw std::invalid_argument(at + ": too long (names and words at most " + std::to_string(max_text) +
                                        " characters, at most 64 values or points)");
        }
        for (double v : p.values()) {
            if (!std::isfinite(v) || std::abs(v) > limit) {
                throw std::invalid_argument(at + ".values: " + std::to_string(v) + " is not a finite number within +-" +
                                            std::to_string(limit));
            }
        }
        for (const auto& pt : p.points()) {
            for (double v : {pt.x(), pt.y(), pt.z()}) {
                if (!std::isfinite(v) || std::abs(v) > limit) {
                    throw std::invalid_argument(at + ".points: " + std::to_string(v) +
                                                " is not a finite coordinate within +-" + std::to_string(limit) + " m");
                }
            }
        }
    }
}

}  // namespace

DisplayCore::DisplayCore(DisplayConfig config, web::Hub& hub, Outputs& out, Clock now, std::string instance)
    : config_(std::move(config)), hub_(hub), out_(out), now_(std::move(now)), instance_(std::move(instance))
{
}

std::string DisplayCore::encode_map(const msg::GridMap& m)
{
    static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto& occ = m.occupancy();
    std::string cells;
    cells.reserve((occ.size() + 2) / 3 * 4);
    auto byte = [&](std::size_t i) -> uint32_t {
        const float p = occ[i];
        return std::isfinite(p) ? static_cast<uint32_t>(std::lround(std::clamp(p, 0.0f, 1.0f) * 255)) : 128u;
    };
    for (std::size_t i = 0; i < occ.size(); i += 3) {
        const uint32_t n = (byte(i) << 16) | (i + 1 < occ.size() ? byte(i + 1) << 8 : 0) | (i + 2 < occ.size() ? byte(i + 2) : 0);
        cells += b64[(n >> 18) & 63];
        cells += b64[(n >> 12) & 63];
        cells += i + 1 < occ.size() ? b64[(n >> 6) & 63] : '=';
        cells += i + 2 < occ.size() ? b64[n & 63] : '=';
    }
    json j;
    j["robot_id"] = m.robot_id();
    j["stamp"] = m.stamp();
    j["resolution"] = m.resolution();
    j["width"] = m.width();
    j["height"] = m.height();
    j["origin"] = to_json(m.origin());
    j["cells"] = std::move(cells);
    return dump(j);
}

void DisplayCore::on_robot_state(const msg::RobotState& s)
{
    const int64_t now = now_();
    bool send_state = false, send_trail = false;
    json trail;
    {
        std::lock_guard lock(mutex_);
        RobotView& r = robots_[s.robot_id()];
        r.pose = s.pose();
        r.have_pose = true;
        const double x = r3(s.pose().x()), y = r3(s.pose().y());
        if (r.trail.empty() || std::hypot(x - r.trail.back().first, y - r.trail.back().second) >= config_.trail_spacing - 1e-9) {
            r.trail.emplace_back(x, y);
            if (r.trail.size() > config_.trail_length) {
                r.trail.erase(r.trail.begin(), r.trail.begin() + static_cast<long>(r.trail.size() - config_.trail_length));
            }
            r.trail_dirty = true;
        }
        const int64_t state_period =
            config_.max_state_rate_hz > 0 ? static_cast<int64_t>(1e9 / config_.max_state_rate_hz) : 0;
        if (now - r.last_state_ns >= state_period) {
            r.last_state_ns = now;
            send_state = true;
        }
        if (r.trail_dirty && now - r.last_trail_ns >= static_cast<int64_t>(config_.trail_period * 1e9)) {
            r.last_trail_ns = now;
            r.trail_dirty = false;
            send_trail = true;
            trail = json::array();
            for (const auto& [px, py] : r.trail) {
                trail.push_back(json::array({px, py}));
            }
        }
    }
    if (send_state) {
        hub_.set_state("robot/state", s.robot_id(), dump(to_json(s)));
    }
    if (send_trail) {
        hub_.set_state("robot/trail", s.robot_id(), dump(json{{"robot_id", s.robot_id()}, {"points", std::move(trail)}}));
    }
}

void DisplayCore::on_map(const msg::GridMap& m)
{
    {
        std::lock_guard lock(mutex_);
        robots_[m.robot_id()].map = std::make_unique<msg::GridMap>(m);
    }
    hub_.set_state("robot/map", m.robot_id(), encode_map(m));
}

void DisplayCore::on_path(const msg::RobotPath& p)
{
    hub_.set_state("robot/path", p.robot_id(), dump(to_json(p)));
}

void DisplayCore::on_capabilities(const msg::RobotCapabilities& c)
{
    {
        std::lock_guard lock(mutex_);
        robots_[c.robot_id()].kind = c.robot_kind();
    }
    hub_.set_state("robot/capabilities", c.robot_id(), dump(to_json(c)));
}

void DisplayCore::on_task_status(const msg::ArbitrationStatus& s)
{
    hub_.set_state("task/status", s.robot_id(), dump(to_json(s)));
}

void DisplayCore::on_primitive_status(const msg::PrimitiveStatus& s)
{
    if (s.state() == msg::PRIMITIVE_ACCEPTED || s.state() == msg::PRIMITIVE_RUNNING) {
        return;  // the feed shows how primitives end; progress is on the robot's state
    }
    hub_.event("primitive", dump(to_json(s)));
}

void DisplayCore::on_speech(const msg::SpeechEvent& e) { hub_.event("speech", dump(to_json(e))); }
void DisplayCore::on_gesture(const msg::GestureEvent& e) { hub_.event("gesture", dump(to_json(e))); }
void DisplayCore::on_interpretation(const msg::Interpretation& i) { hub_.event("interpretation", dump(to_json(i))); }
void DisplayCore::on_program(const msg::Program& p) { hub_.set_state("program", p.name(), dump(to_json(p))); }

void DisplayCore::on_program_removed(const msg::Program& p) { hub_.clear_state("program", p.name()); }

void DisplayCore::on_trellis(const msg::IntentionTrellis& t)
{
    // Every frame (intention publishes ~5 Hz); a slow browser's outbox keeps the newest.
    hub_.set_state("intention/trellis", t.robot_id(), dump(to_json(t)));
}

void DisplayCore::on_suggestion(const msg::Suggestion& s)
{
    msg::Pose2 start;
    std::unique_ptr<msg::GridMap> map;
    {
        std::lock_guard lock(mutex_);
        RobotView& r = robots_[s.robot_id()];
        r.suggestion_id = s.suggestion_id();
        r.suggestion = s;
        start = r.pose;
        if (r.map) {
            map = std::make_unique<msg::GridMap>(*r.map);
        }
    }
    hub_.set_state("intention/suggestion", s.robot_id(), dump(to_json(s)));
    const GhostRun run = simulate_ghost(map.get(), start, s.remaining(), config_.ghost);
    json poses = json::array();
    for (const auto& p : run.poses) {
        poses.push_back(json::array({r3(p.x()), r3(p.y()), r3(p.theta())}));
    }
    json steps = json::array();
    for (const auto& st : run.steps) {
        steps.push_back({{"primitive", st.primitive}, {"first_pose", st.first_pose}, {"state", st.state}, {"message", st.message}});
    }
    json g{{"robot_id", s.robot_id()},       {"suggestion_id", s.suggestion_id()}, {"program_name", s.program_name()},
           {"period", config_.ghost.sample_period}, {"duration", run.duration},   {"complete", run.complete},
           {"poses", std::move(poses)},      {"steps", std::move(steps)}};
    {
        std::lock_guard lock(mutex_);
        if (robots_[s.robot_id()].suggestion_id != s.suggestion_id()) {
            return;  // answered or replaced while the ghost ran
        }
    }
    hub_.set_state("intention/ghost", s.robot_id(), dump(g));
}

void DisplayCore::on_response(const msg::SuggestionResponse& r)
{
    hub_.event("intention/response", dump(to_json(r)));
    clear_suggestion(r);
}

void DisplayCore::clear_suggestion(const msg::SuggestionResponse& r)
{
    {
        std::lock_guard lock(mutex_);
        auto it = robots_.find(r.robot_id());
        if (it == robots_.end() || it->second.suggestion_id != r.suggestion_id()) {
            return;
        }
        it->second.suggestion_id.clear();
    }
    hub_.clear_state("intention/suggestion", r.robot_id());
    hub_.clear_state("intention/ghost", r.robot_id());
}

std::string DisplayCore::next_id(const std::string& client_id)
{
    std::lock_guard lock(mutex_);
    return instance_ + "/" + client_id + "/" + std::to_string(++counter_);
}

msg::TaskRequest DisplayCore::request(const std::string& client_id, const std::string& robot, const std::string& task,
                                      long priority, std::vector<msg::PrimitiveCall> calls)
{
    msg::TaskRequest q;
    q.robot_id(robot);
    q.request_id(next_id(client_id));
    q.stamp(now_());
    q.action(msg::TASK_EXECUTE);
    q.task(task);
    q.priority(priority);
    q.primitives(std::move(calls));
    q.source("gui");
    return q;
}

std::string DisplayCore::on_client_message(const std::string& client_id, const std::string& message)
{
    json reply{{"ok", true}};
    try {
        json j;
        try {
            j = json::parse(message);
        } catch (const json::parse_error& e) {
            throw std::invalid_argument(std::string("not JSON: ") + e.what());
        }
        if (!j.is_object()) {
            throw std::invalid_argument("expected a JSON object");
        }
        const std::string op = text(j, "op", 32);
        reply["op"] = op;
        if (j.contains("tag")) {
            const json& tag = j["tag"];
            if (!(tag.is_number() || (tag.is_string() && tag.get<std::string>().size() <= config_.max_text))) {
                throw std::invalid_argument("field 'tag' must be a number or a string of at most " +
                                            std::to_string(config_.max_text) + " characters");
            }
            reply["tag"] = tag;
        }
        const bool control = op == "goto" || op == "move" || op == "stop" || op == "run_program" || op == "save_program" ||
                             op == "respond";
        const bool authorised = config_.access_token.empty() ||
                                (j.contains("token") && j["token"].is_string() &&
                                 web::same_token(config_.access_token, j["token"].get<std::string>()));
        if (op == "auth") {
            reply["control"] = authorised;
            if (!authorised) {
                throw Unauthorised("wrong access token: this browser may watch but not command");
            }
        } else if (control && !authorised) {
            throw Unauthorised(std::string(j.contains("token") ? "wrong access token" : "no access token") +
                               ": this browser may watch but not command (open the page as /?token=<the display's "
                               "access token>)");
        }
        if (op == "auth") {
        } else if (op == "goto" || op == "move" || op == "stop" || op == "run_program") {
            const std::string robot = text(j, "robot", config_.max_text);
            msg::TaskRequest q;
            if (op == "goto") {
                q = request(client_id, robot, "Goto", config_.priority_medium,
                            {msg::primitive_call("Goto", {msg::point_parameter("position", bounded(number(j, "x"), "x", config_.max_coordinate),
                                                                   bounded(number(j, "y"), "y", config_.max_coordinate))})});
            } else if (op == "move") {
                const double d = number(j, "duration");
                if (d <= 0 || d > config_.max_move_duration) {
                    throw std::invalid_argument("field 'duration' must be in (0, " + std::to_string(config_.max_move_duration) +
                                                "] s, got " + std::to_string(d));
                }
                q = request(client_id, robot, "Move", config_.priority_medium,
                            {msg::primitive_call("Move", {msg::scalar_parameter("velocity", bounded(number(j, "velocity"), "velocity", config_.max_velocity)),
                                                          msg::scalar_parameter("duration", d)})});
            } else if (op == "stop") {
                q = request(client_id, robot, "Stop", config_.priority_high, {msg::primitive_call("Stop")});
            } else {
                q = request(client_id, robot, "ExecuteProgram", config_.priority_low, {});
                q.action(msg::TASK_EXECUTE_PROGRAM);
                q.program_name(text(j, "name", config_.max_text));
            }
            out_.task(q);
            reply["id"] = q.request_id();
            hub_.event("gui", dump(json{{"client", client_id}, {"op", op}, {"robot_id", robot}, {"request", to_json(q)}}));
        } else if (op == "save_program") {
            msg::ProgramCommand c;
            c.command_id(next_id(client_id));
            c.stamp(now_());
            c.action(msg::PROGRAM_SAVE);
            c.source("gui");
            msg::Program p;
            p.name(text(j, "name", config_.max_text));
            const json& prims = field(j, "primitives");
            if (!prims.is_array() || prims.empty() || prims.size() > config_.max_primitives) {
                throw std::invalid_argument("field 'primitives' must be a non-empty array of at most " +
                                            std::to_string(config_.max_primitives) + " primitives");
            }
            std::vector<msg::PrimitiveCall> calls;
            for (std::size_t i = 0; i < prims.size(); ++i) {
                msg::PrimitiveCall call;
                from_json(prims[i], call, "primitives[" + std::to_string(i) + "]");
                check_call(call, "primitives[" + std::to_string(i) + "]", config_.max_coordinate, config_.max_text);
                calls.push_back(std::move(call));
            }
            p.primitives(std::move(calls));
            p.author(client_id);
            p.created(c.stamp());
            p.modified(c.stamp());
            {
                std::lock_guard lock(mutex_);
                const std::string robot = j.contains("robot") && j["robot"].is_string() ? j["robot"].get<std::string>() : "";
                auto it = robots_.find(robot);
                p.robot_kind(it != robots_.end() && !it->second.kind.empty() ? it->second.kind : "mobile-vacuum");
            }
            c.target(std::move(p));
            out_.program(c);
            reply["id"] = c.command_id();
            hub_.event("gui", dump(json{{"client", client_id}, {"op", op}, {"command", to_json(c)}}));
        } else if (op == "respond") {
            const std::string robot = text(j, "robot", config_.max_text);
            const std::string answer = text(j, "answer", config_.max_text);
            if (answer != "accept" && answer != "decline") {
                throw std::invalid_argument("field 'answer' must be \"accept\" or \"decline\", got \"" + answer + "\"");
            }
            msg::SuggestionResponse r;
            r.robot_id(robot);
            r.suggestion_id(text(j, "suggestion_id", config_.max_text));
            r.stamp(now_());
            r.answer(answer == "accept" ? msg::SUGGESTION_ACCEPT : msg::SUGGESTION_DECLINE);
            r.responder(client_id);
            std::optional<msg::Suggestion> shown;
            {
                std::lock_guard lock(mutex_);
                auto it = robots_.find(robot);
                if (it != robots_.end() && it->second.suggestion_id == r.suggestion_id()) {
                    shown = it->second.suggestion;
                }
            }
            // "one or three?": an accept may pick one of the candidates shown.
            std::string program = shown ? shown->program_name() : "";
            auto remaining = shown ? shown->remaining() : std::vector<msg::PrimitiveCall>{};
            if (answer == "accept" && j.contains("program")) {
                program = text(j, "program", config_.max_text);
                bool known = false;
                std::string names;
                for (const auto& c : shown ? shown->candidates() : std::vector<msg::SuggestionCandidate>{}) {
                    names += (names.empty() ? "" : ", ") + c.program_name();
                    if (c.program_name() == program) {
                        known = true;
                        remaining = c.remaining();
                    }
                }
                if (!known) {
                    throw std::invalid_argument("field 'program': \"" + program + "\" is not a candidate of suggestion \"" +
                                                r.suggestion_id() + "\" (" + (names.empty() ? "none shown" : names) + ")");
                }
                r.program_name(program);
            }
            out_.response(r);
            reply["id"] = r.suggestion_id();
            if (answer == "accept" && config_.run_accepted && shown && !remaining.empty()) {
                msg::TaskRequest q = request(client_id, robot, "Suggestion " + program, config_.priority_low, remaining);
                q.source("suggestion");
                out_.task(q);
                reply["request_id"] = q.request_id();
            }
            clear_suggestion(r);  // at once here; other displays clear on the bus sample
        } else {
            throw std::invalid_argument("unknown op \"" + op +
                                        "\" (auth, goto, move, stop, run_program, save_program, respond)");
        }
    } catch (const Unauthorised& e) {
        ++refused_;
        ++unauthorised_;
        reply["ok"] = false;
        reply["error"] = e.what();
    } catch (const std::exception& e) {
        ++refused_;
        reply["ok"] = false;
        reply["error"] = e.what();
    }
    return "{\"ch\":\"reply\",\"data\":" + dump(reply) + "}";
}

uint64_t DisplayCore::refused() const
{
    return refused_.load();
}

uint64_t DisplayCore::refused_unauthorised() const
{
    return unauthorised_.load();
}

}  // namespace pbi::display_service
