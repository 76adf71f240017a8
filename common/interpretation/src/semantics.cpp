#include "interpretation/semantics.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <tinyxml2.h>

namespace pbi::interpretation {

namespace {

using tinyxml2::XMLElement;

struct Ctx {
    std::string origin;
    std::string rule;  // the rule being read, for messages
    [[noreturn]] void fail(const XMLElement* e, const std::string& what) const
    {
        std::string where = origin + ":" + std::to_string(e ? e->GetLineNum() : 0) + ": ";
        if (!rule.empty()) {
            where += "rule '" + rule + "': ";
        }
        throw SemanticsError(where + what);
    }
};

void only_attributes(const Ctx& c, const XMLElement* e, std::initializer_list<const char*> allowed)
{
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
        bool ok = false;
        for (const char* n : allowed) {
            ok = ok || std::string(n) == a->Name();
        }
        if (!ok) {
            std::string text = "<";
            text.append(e->Name()).append("> has unknown attribute '").append(a->Name()).append("' (allowed:");
            for (const char* n : allowed) {
                text.append(" ").append(n);
            }
            text.append(")");
            c.fail(e, text);
        }
    }
}

std::string attr(const XMLElement* e, const char* name, const std::string& fallback = "")
{
    const char* v = e->Attribute(name);
    return v ? std::string(v) : fallback;
}

std::string required(const Ctx& c, const XMLElement* e, const char* name)
{
    const char* v = e->Attribute(name);
    if (!v || !*v) {
        c.fail(e, "<" + std::string(e->Name()) + "> needs " + name + "=\"...\"");
    }
    return v;
}

constexpr int kMaxPriority = 1000000;

double number(const Ctx& c, const XMLElement* e, const char* name, double fallback)
{
    const char* v = e->Attribute(name);
    if (!v) {
        return fallback;
    }
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(v, &end);
    if (end == v || *end != '\0' || errno == ERANGE) {
        c.fail(e, std::string(name) + ": expected a number, got \"" + v + "\"");
    }
    return d;
}

// A whole number in [lo, hi] (checked before the conversion: 1e70 is no int).
int integer(const Ctx& c, const XMLElement* e, const char* name, int fallback, int lo, int hi)
{
    const double d = number(c, e, name, fallback);
    if (!(d >= lo && d <= hi) || d != std::floor(d)) {
        c.fail(e, std::string(name) + ": expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got \"" + (e->Attribute(name) ? e->Attribute(name) : "") + "\"");
    }
    return static_cast<int>(d);
}

std::vector<std::string> split(const std::string& s, char sep)
{
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep)) {
        if (!cur.empty()) {
            out.push_back(cur);
        }
    }
    return out;
}

ParamSpec read_param(const Ctx& c, const XMLElement* e)
{
    ParamSpec p;
    p.line = e->GetLineNum();
    const std::string tag = e->Name();
    p.name = required(c, e, "name");
    const std::string from = attr(e, "from");
    if (!from.empty() && from != "gesture") {
        c.fail(e, "<" + tag + "> from=\"" + from + "\": only from=\"gesture\" binds a parameter");
    }
    p.from_gesture = from == "gesture";
    if (tag == "scalar") {
        only_attributes(c, e, {"name", "value", "from", "param", "default", "scale", "min", "max"});
        if (p.from_gesture) {
            p.gesture_param = required(c, e, "param");
            p.has_default = e->Attribute("default") != nullptr;
            p.value = number(c, e, "default", 0);
            p.scale = number(c, e, "scale", 1);
            p.min = number(c, e, "min", p.min);
            p.max = number(c, e, "max", p.max);
            if (p.min > p.max) {
                c.fail(e, "<scalar name=\"" + p.name + "\"> min is above max");
            }
        } else {
            if (!e->Attribute("value")) {
                c.fail(e, "<scalar name=\"" + p.name + "\"> needs value=\"...\" or from=\"gesture\"");
            }
            p.value = number(c, e, "value", 0);
        }
        p.kind = ParamSpec::Kind::kScalar;
    } else if (tag == "point") {
        only_attributes(c, e, {"name", "from", "param", "index"});
        if (!p.from_gesture) {
            c.fail(e, "<point> needs from=\"gesture\"");
        }
        p.gesture_param = required(c, e, "param");
        p.index = integer(c, e, "index", 0, 0, 15);
        if (p.index < 0 || p.index > 15) {
            c.fail(e, "<point> index " + std::to_string(p.index) + " is not 0..15");
        }
        p.kind = ParamSpec::Kind::kPoint;
    } else if (tag == "word") {
        only_attributes(c, e, {"name", "value"});
        if (p.from_gesture) {
            c.fail(e, "<word> takes value=\"...\" only");
        }
        p.word = required(c, e, "value");
        p.kind = ParamSpec::Kind::kWord;
    } else {
        c.fail(e, "unknown parameter element <" + tag + "> (scalar, point or word)");
    }
    return p;
}

}  // namespace

Semantics Semantics::parse(const std::string& xml, const std::string& origin)
{
    tinyxml2::XMLDocument doc;
    Ctx c{origin, ""};
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
        throw SemanticsError(origin + ":" + std::to_string(doc.ErrorLineNum()) + ": " +
                             (doc.ErrorStr() ? doc.ErrorStr() : "XML error"));
    }
    const XMLElement* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "semantics") {
        c.fail(root, "the root element must be <semantics>");
    }
    only_attributes(c, root, {"version"});
    Semantics s;
    s.levels_ = {{"high", 10}, {"medium", 5}, {"low", 3}};
    std::set<std::string> names;
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string tag = e->Name();
        c.rule.clear();
        if (tag == "priorities") {
            only_attributes(c, e, {"high", "medium", "low"});
            for (const char* level : {"high", "medium", "low"}) {
                s.levels_[level] = integer(c, e, level, s.levels_[level], -kMaxPriority, kMaxPriority);
            }
            if (!(s.levels_["high"] > s.levels_["medium"] && s.levels_["medium"] > s.levels_["low"])) {
                c.fail(e, "<priorities> must be high > medium > low");
            }
            continue;
        }
        if (tag != "rule") {
            c.fail(e, "unknown element <" + tag + "> (priorities or rule)");
        }
        Rule r;
        r.line = e->GetLineNum();
        r.name = required(c, e, "name");
        c.rule = r.name;
        only_attributes(c, e, {"name", "task", "priority", "postcondition", "action"});
        if (!names.insert(r.name).second) {
            c.fail(e, "a second rule of this name");
        }
        r.priority_name = required(c, e, "priority");
        r.postcondition = attr(e, "postcondition");
        const std::string action = attr(e, "action", "execute");
        static const std::map<std::string, Rule::Action> actions = {
            {"execute", Rule::Action::kExecute},
            {"start_programming", Rule::Action::kStartProgramming},
            {"finish_programming", Rule::Action::kFinishProgramming},
            {"execute_program", Rule::Action::kExecuteProgram},
            {"accept", Rule::Action::kAccept},
            {"decline", Rule::Action::kDecline}};
        const auto a = actions.find(action);
        if (a == actions.end()) {
            c.fail(e, "unknown action \"" + action +
                          "\" (execute, start_programming, finish_programming, execute_program, accept, decline)");
        }
        r.action = a->second;
        r.task = attr(e, "task");
        if (r.task.empty() && r.action == Rule::Action::kExecute) {
            c.fail(e, "<rule> needs task=\"...\"");
        }
        // Written before the levels of a later <priorities> are known: resolved below.
        for (const XMLElement* k = e->FirstChildElement(); k; k = k->NextSiblingElement()) {
            const std::string kt = k->Name();
            if (kt == "speech") {
                only_attributes(c, k, {"parse", "words"});
                if (r.parse) {
                    c.fail(k, "a second <speech>");
                }
                r.parse = required(c, k, "parse");
                for (const std::string& group : split(attr(k, "words"), ' ')) {
                    r.words.push_back(split(group, '|'));
                }
            } else if (kt == "gesture") {
                only_attributes(c, k, {"symbol", "class", "near", "requires", "missing"});
                if (r.gesture) {
                    c.fail(k, "a second <gesture>");
                }
                GestureSpec g;
                g.symbol = attr(k, "symbol");
                g.cls = attr(k, "class");
                if (g.symbol.empty() == g.cls.empty()) {
                    c.fail(k, "<gesture> needs exactly one of symbol=\"...\" or class=\"...\"");
                }
                g.near = split(attr(k, "near"), ' ');
                g.requires_param = attr(k, "requires");
                g.missing = attr(k, "missing", "a " + (g.cls.empty() ? g.symbol : g.cls) + " gesture");
                r.gesture = g;
            } else if (kt == "call") {
                only_attributes(c, k, {"primitive"});
                if (r.action != Rule::Action::kExecute) {
                    c.fail(k, "<call> in a rule whose action is \"" + action + "\"");
                }
                CallSpec call;
                call.primitive = required(c, k, "primitive");
                std::set<std::string> pnames;
                for (const XMLElement* p = k->FirstChildElement(); p; p = p->NextSiblingElement()) {
                    ParamSpec ps = read_param(c, p);
                    if (!pnames.insert(ps.name).second) {
                        c.fail(p, "parameter '" + ps.name + "' twice in <call primitive=\"" + call.primitive + "\">");
                    }
                    if (ps.from_gesture && !r.gesture) {
                        c.fail(p, "parameter '" + ps.name + "' binds from the gesture, but the rule has no <gesture> (put it first)");
                    }
                    call.params.push_back(std::move(ps));
                }
                r.calls.push_back(std::move(call));
            } else {
                c.fail(k, "unknown element <" + kt + "> in <rule> (speech, gesture, call)");
            }
        }
        if (!r.parse && !r.gesture) {
            c.fail(e, "the rule has no input: <speech> and/or <gesture>");
        }
        if (r.action == Rule::Action::kExecute && r.calls.empty()) {
            c.fail(e, "the rule has no <call>");
        }
        if (r.action != Rule::Action::kExecute && !r.parse) {
            c.fail(e, "a programming or suggestion rule needs <speech>");
        }
        s.rules_.push_back(std::move(r));
    }
    // Priorities by level name, or a number.
    for (Rule& r : s.rules_) {
        const auto l = s.levels_.find(r.priority_name);
        if (l != s.levels_.end()) {
            r.priority = l->second;
            continue;
        }
        char* end = nullptr;
        const long v = std::strtol(r.priority_name.c_str(), &end, 10);
        if (end == r.priority_name.c_str() || *end != '\0') {
            throw SemanticsError(origin + ":" + std::to_string(r.line) + ": rule '" + r.name + "': priority \"" +
                                 r.priority_name + "\" is not high, medium, low or a number");
        }
        if (v < -kMaxPriority || v > kMaxPriority) {
            throw SemanticsError(origin + ":" + std::to_string(r.line) + ": rule '" + r.name + "': priority " +
                                 r.priority_name + " is outside [-" + std::to_string(kMaxPriority) + ", " +
                                 std::to_string(kMaxPriority) + "]");
        }
        r.priority = static_cast<int>(v);
    }
    if (s.rules_.empty()) {
        c.rule.clear();
        c.fail(root, "no <rule>");
    }
    return s;
}

Semantics Semantics::load(const std::string& path)
{
    std::ifstream in(path);
    if (!in) {
        throw SemanticsError(path + ":0: cannot read the semantics database");
    }
    std::ostringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
}

const Rule* Semantics::find(const std::string& name) const
{
    for (const Rule& r : rules_) {
        if (r.name == name) {
            return &r;
        }
    }
    return nullptr;
}

int Semantics::priority(const std::string& level) const
{
    const auto it = levels_.find(level);
    return it == levels_.end() ? 0 : it->second;
}

}  // namespace pbi::interpretation
