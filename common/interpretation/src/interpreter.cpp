#include "interpretation/interpreter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pbi::interpretation {

namespace {

constexpr double kNs = 1e9;

// 'text' (spelled out: GCC 12 warns falsely with -Wrestrict on "'" + temporary under -O3).
std::string quote(const std::string& text)
{
    std::string q = "'";
    q.append(text).append("'");
    return q;
}

int64_t ns(double seconds) { return static_cast<int64_t>(std::llround(seconds * kNs)); }

std::string fixed(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

const msg::Parameter* find_param(const msg::GestureEvent& e, const std::string& name)
{
    for (const auto& p : e.parameters()) {
        if (p.name() == name) {
            return &p;
        }
    }
    return nullptr;
}

// The gesture's class: its "class" parameter, else from the symbol's family.
std::string gesture_class(const msg::GestureEvent& e)
{
    if (const msg::Parameter* p = find_param(e, "class"); p && !p->word().empty()) {
        return p->word();
    }
    const std::string s = e.symbol().substr(0, 2);
    if (s == "PT") return "Point";
    if (s == "GP") return "Grasp";
    if (s == "WV") return "Waive";
    if (s == "TN") return "Turn";
    if (s == "OP") return "Open";
    return "";
}

// The gap between two intervals, 0 when they overlap.
int64_t gap(int64_t a0, int64_t a1, int64_t b0, int64_t b1) { return std::max<int64_t>({0, b0 - a1, a0 - b1}); }

bool has_word(const msg::SpeechEvent& e, const std::string& w)
{
    return std::any_of(e.words().begin(), e.words().end(), [&](const msg::RecognizedWord& x) { return x.text() == w; });
}

// The word after `after` in the utterance ("program one" -> "one"), empty if none.
std::string word_after(const msg::SpeechEvent& e, const std::string& after)
{
    for (std::size_t i = 0; i + 1 < e.words().size(); ++i) {
        if (e.words()[i].text() == after) {
            return e.words()[i + 1].text();
        }
    }
    return "";
}

}  // namespace

std::string utterance(const msg::SpeechEvent& e)
{
    std::string s;
    for (const auto& w : e.words()) {
        s += (s.empty() ? "" : " ") + w.text();
    }
    return s;
}

std::string describe(const std::vector<msg::PrimitiveCall>& calls)
{
    std::string out;
    for (const auto& c : calls) {
        out += (out.empty() ? "" : ", ") + c.primitive();
        for (const auto& p : c.parameters()) {
            switch (p.kind()) {
            case msg::PARAMETER_SCALAR:
            case msg::PARAMETER_VECTOR:
                for (double v : p.values()) {
                    out.append(" ").append(fixed(v));
                }
                break;
            case msg::PARAMETER_POINT:
            case msg::PARAMETER_POINTS:
                for (const auto& q : p.points()) {
                    out += " (" + fixed(q.x()) + ", " + fixed(q.y()) + ")";
                }
                break;
            case msg::PARAMETER_WORD: out += " " + p.word(); break;
            }
        }
    }
    return out;
}

Interpreter::Interpreter(Semantics semantics, InterpreterConfig config, Outputs& out)
    : semantics_(std::move(semantics)), config_(std::move(config)), out_(out)
{
    if (!config_.robots.empty()) {
        addressed_ = config_.robots.front().id;
    }
}

std::string Interpreter::next_id(const char* kind) { return config_.id_prefix + kind + std::to_string(++seq_); }

std::string Interpreter::recording(const std::string& robot) const
{
    const auto it = recording_.find(robot);
    return it == recording_.end() ? std::string() : it->second;
}

msg::Interpretation Interpreter::base(const std::string& robot, const std::string& rule, const msg::SpeechEvent* s,
                                      const msg::GestureEvent* g, int64_t now)
{
    msg::Interpretation i;
    i.robot_id(robot);
    i.interpretation_id(next_id("i"));
    i.stamp(now);
    i.rule(rule);
    if (s) {
        i.speech_event_ids({s->event_id()});
    }
    if (g) {
        i.gesture_event_ids({g->event_id()});
    }
    return i;
}

void Interpreter::refuse(const std::string& robot, const std::string& rule, const std::string& reason,
                         const msg::SpeechEvent* s, const msg::GestureEvent* g, int64_t now)
{
    msg::Interpretation i = base(robot, rule, s, g, now);
    i.understood(false);
    i.reason(reason);
    out_.interpretation(i);
}

std::optional<std::string> Interpreter::address(const msg::SpeechEvent& e, std::string& robot) const
{
    robot.clear();
    for (const auto& w : e.words()) {
        for (const RobotEntry& r : config_.robots) {
            if (std::find(r.names.begin(), r.names.end(), w.text()) != r.names.end()) {
                robot = r.id;
                return std::nullopt;
            }
        }
        if (std::find(config_.address_words.begin(), config_.address_words.end(), w.text()) !=
            config_.address_words.end()) {
            return "no robot called '" + w.text() + "'";
        }
    }
    return std::nullopt;
}

bool Interpreter::words_match(const Rule& r, const msg::SpeechEvent& e) const
{
    for (const auto& group : r.words) {
        if (std::none_of(group.begin(), group.end(), [&](const std::string& w) { return has_word(e, w); })) {
            return false;
        }
    }
    return true;
}

bool Interpreter::matches(const GestureSpec& g, const msg::GestureEvent& e) const
{
    if (!g.symbol.empty() ? e.symbol() != g.symbol : gesture_class(e) != g.cls) {
        return false;
    }
    return g.requires_param.empty() || find_param(e, g.requires_param) != nullptr;
}

Interpreter::Gesture* Interpreter::bind(const Rule& r, const msg::SpeechEvent& e, bool allow_joined)
{
    int64_t a0 = e.start_time(), a1 = e.end_time();
    if (!e.words().empty()) {
        a0 = e.words().front().start_time();
        a1 = e.words().back().end_time();
    }
    for (const auto& w : e.words()) {
        if (std::find(r.gesture->near.begin(), r.gesture->near.end(), w.text()) != r.gesture->near.end()) {
            a0 = w.start_time();
            a1 = w.end_time();
            break;
        }
    }
    const int64_t window = ns(config_.binding_window);
    Gesture* best_unused = nullptr;
    Gesture* best_joined = nullptr;
    int64_t gu = std::numeric_limits<int64_t>::max(), gj = gu;
    for (Gesture& g : gestures_) {
        if (!matches(*r.gesture, g.event)) {
            continue;
        }
        const int64_t d = gap(a0, a1, g.event.start_time(), g.event.end_time());
        if (d > window) {
            continue;
        }
        if (!g.used && d < gu) {
            gu = d;
            best_unused = &g;
        } else if (g.used && g.alone && d < gj) {
            gj = d;
            best_joined = &g;
        }
    }
    return best_unused ? best_unused : (allow_joined ? best_joined : nullptr);
}

std::optional<std::vector<msg::PrimitiveCall>> Interpreter::calls(const Rule& r, const msg::GestureEvent* g,
                                                                  std::string& why) const
{
    std::vector<msg::PrimitiveCall> out;
    for (const CallSpec& c : r.calls) {
        msg::PrimitiveCall call;
        call.primitive(c.primitive);
        std::vector<msg::Parameter> params;
        for (const ParamSpec& p : c.params) {
            msg::Parameter m;
            m.name(p.name);
            const msg::Parameter* src = (p.from_gesture && g) ? find_param(*g, p.gesture_param) : nullptr;
            switch (p.kind) {
            case ParamSpec::Kind::kScalar: {
                double v = p.value;
                if (p.from_gesture) {
                    if (src && !src->values().empty() && std::isfinite(src->values()[0])) {
                        v = std::clamp(src->values()[0] * p.scale, p.min, p.max);
                    } else if (p.has_default) {
                        v = std::clamp(p.value * p.scale, p.min, p.max);
                    } else {
                        why = "the gesture has no '" + p.gesture_param + "'";
                        return std::nullopt;
                    }
                }
                m.kind(msg::PARAMETER_SCALAR);
                m.values({v});
                break;
            }
            case ParamSpec::Kind::kPoint: {
                if (!src || src->points().size() <= static_cast<std::size_t>(p.index)) {
                    why = "the gesture has no '" + p.gesture_param + "'" +
                          (p.index > 0 ? " point " + std::to_string(p.index) : std::string());
                    return std::nullopt;
                }
                msg::Point3 q = src->points()[static_cast<std::size_t>(p.index)];
                if (!std::isfinite(q.x()) || !std::isfinite(q.y())) {
                    why = "the gesture's '" + p.gesture_param + "' is not a finite point";
                    return std::nullopt;
                }
                q.z(0);
                m.kind(msg::PARAMETER_POINT);
                m.points({q});
                break;
            }
            case ParamSpec::Kind::kWord:
                m.kind(msg::PARAMETER_WORD);
                m.word(p.word);
                break;
            }
            params.push_back(std::move(m));
        }
        call.parameters(std::move(params));
        out.push_back(std::move(call));
    }
    return out;
}

void Interpreter::execute(const Rule& r, const std::string& robot, std::vector<msg::PrimitiveCall> prims,
                          const std::string& source, const msg::SpeechEvent* s, Gesture* g, int64_t now)
{
    msg::TaskRequest q;
    q.robot_id(robot);
    q.request_id(next_id("r"));
    q.stamp(now);
    q.action(msg::TASK_EXECUTE);
    q.task(r.task);
    q.priority(r.priority);
    q.postcondition(r.postcondition);
    q.source(source);
    const std::string summary = describe(prims);
    if (auto x = executions_.find(robot); x != executions_.end() && x->second.active && x->second.seen && r.task != "Stop") {
        for (const auto& c : prims) {
            x->second.adjustments.push_back({x->second.next, c, q.request_id()});
        }
    }
    q.primitives(std::move(prims));
    out_.request(q);
    if (g) {
        g->used = true;
        g->used_by = q.request_id();
        g->alone = source == "gesture";
    }
    msg::Interpretation i = base(robot, r.name, s, g ? &g->event : nullptr, now);
    i.understood(true);
    i.summary(summary);
    i.request_id(q.request_id());
    out_.interpretation(i);
}

void Interpreter::programming(const Rule& r, const std::string& robot, const msg::SpeechEvent& s, int64_t now)
{
    const std::string said = utterance(s);
    const std::string name = word_after(s, "program");
    const std::string current = recording(robot);
    msg::TaskRequest q;
    q.robot_id(robot);
    q.stamp(now);
    q.priority(r.priority);
    q.source("voice");
    std::string summary;
    if (r.action == Rule::Action::kStartProgramming) {
        if (name.empty()) {
            return refuse(robot, r.name, "'" + said + "' names no program", &s, nullptr, now);
        }
        if (!current.empty()) {
            return refuse(robot, r.name, "'" + said + "' while recording program '" + current + "' (say complete first)",
                          &s, nullptr, now);
        }
        q.action(msg::TASK_START_PROGRAMMING);
        q.task("Program");
        q.program_name(name);
        recording_[robot] = name;
        summary = "recording program " + name;
    } else if (r.action == Rule::Action::kFinishProgramming) {
        if (current.empty()) {
            if (keep_adjustments(r, robot, s, name, now)) {
                return;
            }
            return refuse(robot, r.name, "'" + said + "' while no program is being recorded", &s, nullptr, now);
        }
        if (!name.empty() && name != current) {
            return refuse(robot, r.name, "'" + said + "' while recording program '" + current + "'", &s, nullptr, now);
        }
        q.action(msg::TASK_FINISH_PROGRAMMING);
        q.task("Complete");
        q.program_name(current);
        recording_.erase(robot);
        summary = "finish program " + current;
    } else {
        if (name.empty()) {
            return refuse(robot, r.name, "'" + said + "' names no program", &s, nullptr, now);
        }
        if (find_program_ && !find_program_(name)) {
            return refuse(robot, r.name, "'" + said + "': no program '" + name + "' in the library", &s, nullptr, now);
        }
        q.action(msg::TASK_EXECUTE_PROGRAM);
        q.task("ExecuteProgram");
        q.program_name(name);
        summary = "execute program " + name;
    }
    q.request_id(next_id("r"));
    if (q.action() == msg::TASK_EXECUTE_PROGRAM) {
        Execution x;
        x.program = name;
        x.request_id = q.request_id();
        executions_[robot] = std::move(x);
    }
    out_.request(q);
    msg::Interpretation i = base(robot, r.name, &s, nullptr, now);
    i.understood(true);
    i.summary(summary);
    i.request_id(q.request_id());
    out_.interpretation(i);
}

bool Interpreter::keep_adjustments(const Rule& r, const std::string& robot, const msg::SpeechEvent& s,
                                   const std::string& name, int64_t now)
{
    const auto it = executions_.find(robot);
    if (it == executions_.end() || (!name.empty() && name != it->second.program)) {
        return false;
    }
    const Execution& x = it->second;
    const std::string said = utterance(s);
    if (x.adjustments.empty()) {
        refuse(robot, r.name, "'" + said + "': program " + x.program + " ran without adjustments, nothing to keep", &s,
               nullptr, now);
        return true;
    }
    const msg::Program* stored = find_program_ ? find_program_(x.program) : nullptr;
    if (!stored) {
        refuse(robot, r.name, "'" + said + "': program " + x.program + " is no longer in the library", &s, nullptr, now);
        return true;
    }
    msg::Program p = *stored;
    std::vector<msg::PrimitiveCall> prims;
    const auto& old = stored->primitives();
    for (std::size_t k = 0; k <= old.size(); ++k) {
        for (const Adjustment& a : x.adjustments) {
            if (a.before == k || (k == old.size() && a.before > k)) {
                prims.push_back(a.call);
            }
        }
        if (k < old.size()) {
            prims.push_back(old[k]);
        }
    }
    p.primitives(prims);
    p.author("voice");
    msg::Interpretation i = base(robot, r.name, &s, nullptr, now);
    i.understood(true);
    i.summary("keeping " + std::to_string(x.adjustments.size()) + " adjustments of program " + x.program + ": " +
              std::to_string(prims.size()) + " primitives");
    out_.interpretation(i);
    out_.save_program(p);  // the library answers "saved program one rev 2"
    executions_.erase(it);
    return true;
}

namespace {
// Whether `s` knows of request `id`: its last decision, or a task in one of its lists.
bool shows(const msg::ArbitrationStatus& s, const std::string& id)
{
    if (s.last_request_id() == id) return true;
    for (const auto* list : {&s.running(), &s.suspended(), &s.queued()}) {
        for (const msg::TaskSummary& t : *list) {
            if (t.request_id() == id) return true;
        }
    }
    return false;
}
}  // namespace

void Interpreter::on_task_status(const msg::ArbitrationStatus& s)
{
    const auto it = executions_.find(s.robot_id());
    if (it == executions_.end() || !it->second.active) {
        return;
    }
    Execution& x = it->second;
    bool present = false;
    for (const auto* list : {&s.running(), &s.suspended(), &s.queued()}) {
        for (const msg::TaskSummary& t : *list) {
            if (t.request_id() == x.request_id) {
                present = true;
                x.next = t.next_primitive();
            }
        }
    }
    if (present) {
        x.seen = true;
        for (Adjustment& a : x.adjustments) {
            if (!a.placed && shows(s, a.request_id)) {
                a.before = x.next;
                a.placed = true;
            }
        }
    } else if (x.seen) {
        x.active = false;  // finished or dropped: later commands are not adjustments
    }
}

void Interpreter::answer(const Rule& r, const std::string& robot, const msg::SpeechEvent& s, int64_t now)
{
    const auto it = suggestions_.find(robot);
    if (it == suggestions_.end()) {
        return refuse(robot, r.name, quote(utterance(s)) + " but no suggestion is open", &s, nullptr, now);
    }
    if (r.action == Rule::Action::kAccept && it->second.candidates().size() > 1) {
        // "one or three?" is not answered by a yes: which one is the person's to say.
        std::string names;
        for (const auto& c : it->second.candidates()) {
            names += (names.empty() ? "" : " or ") + c.program_name();
        }
        return refuse(robot, r.name,
                      quote(utterance(s)) + " but the suggestion names " + std::to_string(it->second.candidates().size()) +
                          " programs (" + names + "): pick one in the GUI, or say no",
                      &s, nullptr, now);
    }
    msg::SuggestionResponse a;
    a.robot_id(robot);
    a.suggestion_id(it->second.suggestion_id());
    a.stamp(now);
    a.answer(r.action == Rule::Action::kAccept ? msg::SUGGESTION_ACCEPT : msg::SUGGESTION_DECLINE);
    a.responder("voice");
    out_.suggestion_response(a);
    msg::Interpretation i = base(robot, r.name, &s, nullptr, now);
    i.understood(true);
    i.summary(std::string(r.action == Rule::Action::kAccept ? "accepted" : "declined") + " suggestion " +
              it->second.suggestion_id() + " (program " + it->second.program_name() + ")");
    out_.interpretation(i);
    suggestions_.erase(it);
}

Interpreter::Outcome Interpreter::interpret(const msg::SpeechEvent& e, const std::string& robot, bool last_chance,
                                            int64_t now)
{
    const std::string said = utterance(e);
    const Rule* needs_gesture = nullptr;
    bool any = false;
    // Two passes: a rule whose gesture is unused wins over one that would join a gesture
    // already turned into a request.
    for (const bool allow_joined : {false, true}) {
        for (const Rule& r : semantics_.rules()) {
            if (!r.parse || *r.parse != e.parse() || !words_match(r, e)) {
                continue;
            }
            any = true;
            if (r.gesture) {
                Gesture* g = bind(r, e, allow_joined);
                if (!g) {
                    needs_gesture = needs_gesture ? needs_gesture : &r;
                    continue;
                }
                if (g->used) {
                    // "go" after the waive that already became a request: the same command.
                    msg::Interpretation i = base(robot, r.name, &e, &g->event, now);
                    i.understood(true);
                    i.summary("'" + said + "' joins the " + g->event.symbol() + " already requested");
                    i.request_id(g->used_by);
                    out_.interpretation(i);
                    return Outcome::kDone;
                }
                std::string why;
                auto prims = calls(r, &g->event, why);
                if (!prims) {
                    refuse(robot, r.name, "'" + said + "': " + why, &e, &g->event, now);
                    g->used = true;
                    return Outcome::kDone;
                }
                execute(r, robot, std::move(*prims), "voice+gesture", &e, g, now);
                return Outcome::kDone;
            }
            if (allow_joined) {
                continue;  // speech-only rules were tried in the first pass
            }
            if (r.action == Rule::Action::kExecute) {
                std::string why;
                auto prims = calls(r, nullptr, why);
                if (!prims) {
                    refuse(robot, r.name, "'" + said + "': " + why, &e, nullptr, now);
                } else {
                    execute(r, robot, std::move(*prims), "voice", &e, nullptr, now);
                }
            } else if (r.action == Rule::Action::kAccept || r.action == Rule::Action::kDecline) {
                answer(r, robot, e, now);
            } else {
                programming(r, robot, e, now);
            }
            return Outcome::kDone;
        }
        if (!any) {
            break;
        }
    }
    if (!any) {
        refuse(robot, "", "no rule for '" + said + "' (parse '" + e.parse() + "')", &e, nullptr, now);
        return Outcome::kDone;
    }
    if (!last_chance) {
        return Outcome::kWait;
    }
    refuse(robot, needs_gesture->name, "'" + said + "' without " + needs_gesture->gesture->missing, &e, nullptr, now);
    return Outcome::kDone;
}

void Interpreter::on_speech(const msg::SpeechEvent& e, int64_t now)
{
    if (!e.accepted()) {
        return refuse(addressed_, "", quote(utterance(e)) + " is outside the grammar (speech rejected it)", &e, nullptr,
                      now);
    }
    std::string robot;
    if (auto err = address(e, robot)) {
        return refuse("", "", quote(utterance(e)) + ": " + *err, &e, nullptr, now);
    }
    if (robot.empty()) {
        robot = addressed_;
    } else {
        addressed_ = robot;
    }
    if (interpret(e, robot, false, now) == Outcome::kWait) {
        const int64_t end = e.words().empty() ? e.end_time() : e.words().back().end_time();
        pending_.push_back({e, robot, std::max(now, end + ns(config_.binding_window)) + ns(config_.gesture_latency)});
    }
}

void Interpreter::on_gesture(const msg::GestureEvent& e, int64_t now)
{
    const int64_t keep = ns(config_.history);
    while (!gestures_.empty() && gestures_.front().event.end_time() < e.end_time() - keep) {
        gestures_.pop_front();
    }
    gestures_.push_back({e, "", false, false});
    // Waiting utterances first: the gesture completes them.
    for (auto it = pending_.begin(); it != pending_.end();) {
        if (interpret(it->event, it->robot, false, now) == Outcome::kDone) {
            it = pending_.erase(it);
        } else {
            ++it;
        }
    }
    Gesture& g = gestures_.back();
    if (g.used) {
        return;
    }
    for (const Rule& r : semantics_.rules()) {
        if (r.parse || !r.gesture || !matches(*r.gesture, e)) {
            continue;
        }
        std::string why;
        auto prims = calls(r, &e, why);
        if (!prims) {
            refuse(addressed_, r.name, e.symbol() + " gesture: " + why, nullptr, &e, now);
            g.used = true;
            return;
        }
        execute(r, addressed_, std::move(*prims), "gesture", nullptr, &g, now);
        return;
    }
}

void Interpreter::on_suggestion(const msg::Suggestion& s)
{
    if (!s.robot_id().empty()) {
        suggestions_[s.robot_id()] = s;
    }
}

void Interpreter::tick(int64_t now)
{
    for (auto it = pending_.begin(); it != pending_.end();) {
        if (it->deadline <= now) {
            const Pending p = *it;
            it = pending_.erase(it);
            interpret(p.event, p.robot, true, now);
        } else {
            ++it;
        }
    }
}

int64_t Interpreter::next_deadline() const
{
    int64_t t = std::numeric_limits<int64_t>::max();
    for (const Pending& p : pending_) {
        t = std::min(t, p.deadline);
    }
    return t;
}

}  // namespace pbi::interpretation
