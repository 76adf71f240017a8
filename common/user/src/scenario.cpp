#include "user/scenario.hpp"

#include <cmath>
#include <sstream>

namespace pbi::user {

namespace {

base::Error bad(const std::string& text, const std::string& what)
{
    return base::Error("scenario step '" + text + "': " + what);
}

// The quoted text at `pos` (which must be a '"'); npos in `end` if unterminated.
std::string quoted(const std::string& s, std::size_t pos, std::size_t& end)
{
    end = s.find('"', pos + 1);
    return end == std::string::npos ? std::string() : s.substr(pos + 1, end - pos - 1);
}

bool number(std::istringstream& in, double& v) { return static_cast<bool>(in >> v) && std::isfinite(v); }

}  // namespace

base::Expected<ScenarioStep> parse_scenario_step(const std::string& text)
{
    ScenarioStep step;
    step.text = text;
    std::istringstream in(text);
    std::string first;
    in >> first;
    if (first == "say") {
        step.kind = ScenarioStep::Kind::kSay;
        const std::size_t q = text.find('"');
        std::size_t end = 0;
        step.speech = q == std::string::npos ? std::string() : quoted(text, q, end);
        if (q == std::string::npos || end == std::string::npos || step.speech.empty()) {
            return bad(text, "expected say \"words\"");
        }
        if (text.find_first_not_of(' ', end + 1) != std::string::npos) {
            return bad(text, "unexpected '" + text.substr(end + 1) + "' after the words");
        }
        return step;
    }
    if (first == "place" || first == "remove") {
        step.kind = ScenarioStep::Kind::kObstacle;
        step.present = first == "place";
        std::string what;
        if (!(in >> what) || what != "box") return bad(text, "expected " + first + " box ...");
        if (step.present) {
            for (double& v : step.box) {
                if (!number(in, v)) return bad(text, "expected place box XMIN YMIN XMAX YMAX [as ID] (metres)");
            }
            if (!(step.box[0] < step.box[2] && step.box[1] < step.box[3])) {
                return bad(text, "expected XMIN < XMAX and YMIN < YMAX");
            }
            std::string as;
            if (in >> as) {
                if (as != "as" || !(in >> step.obstacle_id)) return bad(text, "expected as ID after the box");
            }
        } else if (!(in >> step.obstacle_id)) {
            return bad(text, "expected remove box ID");
        }
        std::string extra;
        if (in >> extra) return bad(text, "unexpected '" + extra + "' at the end");
        return step;
    }
    if (first == "wait") {
        step.kind = ScenarioStep::Kind::kWait;
        Condition& c = step.condition;
        std::string until, what;
        in >> until;
        if (until == "on") {
            if (!(in >> c.robot) || c.robot == "until") return bad(text, "expected wait on ROBOT until ...");
            in >> until;
        }
        if (until != "until" || !(in >> what)) {
            return bad(text, "expected wait [on ROBOT] until idle|moving|bumper|running PROGRAM|suggestion|near X Y "
                             "[R]|vacuum on|off");
        }
        if (what == "idle") {
            c.kind = Condition::Kind::kIdle;
        } else if (what == "moving") {
            c.kind = Condition::Kind::kMoving;
        } else if (what == "bumper") {
            c.kind = Condition::Kind::kBumper;
        } else if (what == "suggestion") {
            c.kind = Condition::Kind::kSuggestion;
        } else if (what == "running") {
            c.kind = Condition::Kind::kRunning;
            if (!(in >> c.program) || c.program == "timeout") return bad(text, "expected running PROGRAM");
        } else if (what == "near") {
            c.kind = Condition::Kind::kNear;
            if (!number(in, c.x) || !number(in, c.y)) return bad(text, "expected near X Y [R] (metres)");
            in >> std::ws;
            if (in.peek() != EOF && in.peek() != 't') {
                if (!number(in, c.radius) || c.radius <= 0) return bad(text, "expected a radius > 0 after near X Y");
            }
        } else if (what == "vacuum") {
            c.kind = Condition::Kind::kVacuum;
            std::string state;
            if (!(in >> state) || (state != "on" && state != "off")) return bad(text, "expected vacuum on|off");
            c.vacuum_on = state == "on";
        } else {
            return bad(text,
                       "unknown condition '" + what + "' (idle, moving, bumper, running, suggestion, near, vacuum)");
        }
        std::string word;
        if (in >> word) {
            if (word != "timeout" || !number(in, c.timeout) || c.timeout <= 0) {
                return bad(text, "expected timeout S (seconds > 0), got '" + word + "'");
            }
            if (in >> word) return bad(text, "unexpected '" + word + "' at the end");
        }
        return step;
    }
    // A hand step, perhaps saying something.
    std::string hands = text;
    if (const std::size_t at = text.find(" saying "); at != std::string::npos) {
        hands = text.substr(0, at);
        const std::size_t q = text.find('"', at);
        std::size_t end = 0;
        step.speech = q == std::string::npos ? std::string() : quoted(text, q, end);
        if (q == std::string::npos || end == std::string::npos || step.speech.empty()) {
            return bad(text, "expected saying \"words\" [after S]");
        }
        std::istringstream rest(text.substr(end + 1));
        std::string word;
        if (rest >> word) {
            if (word != "after" || !number(rest, step.speech_after) || step.speech_after < 0) {
                return bad(text, "expected after S (seconds >= 0) behind the words, got '" + word + "'");
            }
            if (rest >> word) return bad(text, "unexpected '" + word + "' at the end");
        }
    }
    auto parsed = hand::parse_step(hands);
    if (!parsed) return bad(text, parsed.error().message());
    step.hands = *parsed;
    return step;
}

base::Expected<std::vector<ScenarioStep>> parse_scenario(const std::vector<std::string>& steps)
{
    std::vector<ScenarioStep> out;
    for (std::size_t i = 0; i < steps.size(); ++i) {
        auto s = parse_scenario_step(steps[i]);
        if (!s) return base::Error("step " + std::to_string(i + 1) + ": " + s.error().message());
        out.push_back(std::move(*s));
    }
    return out;
}

bool holds(const Condition& c, const Observation& o, const Observation& start)
{
    switch (c.kind) {
    case Condition::Kind::kIdle: return o.robot_known && o.arbiter_known && !o.task_running;
    case Condition::Kind::kMoving: return o.task_running;
    case Condition::Kind::kBumper: return o.bumps > start.bumps;
    case Condition::Kind::kRunning: return o.running_program == c.program;
    case Condition::Kind::kSuggestion: return o.suggestions > start.suggestions;
    case Condition::Kind::kNear: return o.robot_known && std::hypot(o.x - c.x, o.y - c.y) <= c.radius;
    case Condition::Kind::kVacuum: return o.robot_known && o.vacuum_on == c.vacuum_on;
    }
    return false;
}

}  // namespace pbi::user
