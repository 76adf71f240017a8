#include "robot/executor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "robot/arm_executor.hpp"
#include "robot/mobile_executor.hpp"

namespace pbi::robot {

namespace {

std::string num(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

const char* kind_name(msg::ParameterKind k)
{
    switch (k) {
    case msg::PARAMETER_SCALAR: return "a scalar";
    case msg::PARAMETER_VECTOR: return "a vector";
    case msg::PARAMETER_POINT: return "a point";
    case msg::PARAMETER_POINTS: return "points";
    case msg::PARAMETER_WORD: return "a word";
    }
    return "an unknown kind";
}

std::optional<std::string> check_value(const std::string& where, const msg::ParameterSpec& spec, double v,
                                       const std::string& what)
{
    if (!std::isfinite(v)) {
        return where + what + " = " + num(v) + " is not a finite number";
    }
    if (v < spec.min_value() || v > spec.max_value()) {
        return where + what + " = " + num(v) + (spec.unit().empty() ? "" : " " + spec.unit()) + " is outside [" +
               num(spec.min_value()) + ", " + num(spec.max_value()) + "]";
    }
    return std::nullopt;
}

// Names joined with ", " (written out: GCC 12 warns falsely on `a + ", " + b` here).
template <class Range, class F>
std::string join(const Range& items, F name, const char* quote = "")
{
    std::string out;
    for (const auto& item : items) {
        if (!out.empty()) {
            out += ", ";
        }
        out += quote;
        out += name(item);
        out += quote;
    }
    return out;
}

std::string index_text(bool indexed, std::size_t i)
{
    char buf[32] = "";
    if (indexed) {
        std::snprintf(buf, sizeof buf, "[%zu]", i);
    }
    return buf;
}

}  // namespace

std::optional<std::string> validate_call(const msg::PrimitiveCall& call, const std::vector<PrimitiveDef>& defs,
                                         const std::string& robot_kind)
{
    const auto def = std::find_if(defs.begin(), defs.end(), [&](const PrimitiveDef& d) { return d.spec.name() == call.primitive(); });
    if (def == defs.end()) {
        const std::string known = join(defs, [](const PrimitiveDef& d) { return d.spec.name(); });
        return "unknown primitive '" + call.primitive() + "': this robot (" + robot_kind + ") runs " + known;
    }
    const std::string& name = call.primitive();
    std::set<std::string> seen;
    for (const msg::Parameter& p : call.parameters()) {
        const auto& specs = def->spec.parameters();
        const auto spec = std::find_if(specs.begin(), specs.end(), [&](const msg::ParameterSpec& s) { return s.name() == p.name(); });
        if (spec == specs.end()) {
            const std::string known = join(specs, [](const msg::ParameterSpec& x) { return x.name(); });
            return name + ": unknown parameter '" + p.name() + "'" + (known.empty() ? "; it takes none" : "; it takes " + known);
        }
        if (!seen.insert(p.name()).second) {
            return name + ": parameter '" + p.name() + "' given twice";
        }
        const std::string where = name + ": parameter '" + p.name() + "'";
        if (p.kind() != spec->kind()) {
            return where + " must be " + kind_name(spec->kind()) + ", got " + kind_name(p.kind());
        }
        switch (p.kind()) {
        case msg::PARAMETER_SCALAR:
            if (p.values().size() != 1) {
                return where + " takes one value, got " + std::to_string(p.values().size());
            }
            [[fallthrough]];
        case msg::PARAMETER_VECTOR:
            for (std::size_t i = 0; i < p.values().size(); ++i) {
                if (auto e = check_value(where, *spec, p.values()[i],
                                         index_text(p.kind() != msg::PARAMETER_SCALAR, i))) {
                    return e;
                }
            }
            break;
        case msg::PARAMETER_POINT:
            if (p.points().size() != 1) {
                return where + " takes one point, got " + std::to_string(p.points().size());
            }
            [[fallthrough]];
        case msg::PARAMETER_POINTS:
            if (p.points().empty()) {
                return where + " takes at least one point, got none";
            }
            for (std::size_t i = 0; i < p.points().size(); ++i) {
                const auto& q = p.points()[i];
                const std::string idx = index_text(p.kind() != msg::PARAMETER_POINT, i);
                if (auto e = check_value(where, *spec, q.x(), idx + " x")) {
                    return e;
                }
                if (auto e = check_value(where, *spec, q.y(), idx + " y")) {
                    return e;
                }
                if (!std::isfinite(q.z())) {
                    return where + idx + " z = " + num(q.z()) + " is not a finite number";
                }
            }
            break;
        case msg::PARAMETER_WORD: {
            const auto& w = spec->words();
            if (!w.empty() && std::find(w.begin(), w.end(), p.word()) == w.end()) {
                const std::string allowed = join(w, [](const std::string& x) { return x; }, "'");
                return where + " = '" + p.word() + "' is not one of " + allowed;
            }
            break;
        }
        default: return where + " has an unknown kind " + std::to_string(static_cast<int>(p.kind()));
        }
    }
    for (const auto& s : def->spec.parameters()) {
        if (!seen.count(s.name()) &&
            std::find(def->optional.begin(), def->optional.end(), s.name()) == def->optional.end()) {
            return name + ": parameter '" + s.name() + "' (" + kind_name(s.kind()) + ") is missing";
        }
    }
    return std::nullopt;
}

const msg::Parameter* find_parameter(const msg::PrimitiveCall& call, const std::string& name)
{
    for (const auto& p : call.parameters()) {
        if (p.name() == name) {
            return &p;
        }
    }
    return nullptr;
}

double scalar_parameter(const msg::PrimitiveCall& call, const std::string& name, double fallback)
{
    const auto* p = find_parameter(call, name);
    return p && !p->values().empty() ? p->values()[0] : fallback;
}

Vec2 point_parameter(const msg::PrimitiveCall& call, const std::string& name)
{
    const auto* p = find_parameter(call, name);
    return p && !p->points().empty() ? Vec2{p->points()[0].x(), p->points()[0].y()} : Vec2{};
}

std::string word_parameter(const msg::PrimitiveCall& call, const std::string& name, const std::string& fallback)
{
    const auto* p = find_parameter(call, name);
    return p ? p->word() : fallback;
}

msg::ParameterSpec parameter_spec(const std::string& name, msg::ParameterKind kind, const std::string& unit,
                                  double min_value, double max_value, const std::string& description,
                                  std::vector<std::string> words)
{
    msg::ParameterSpec s;
    s.name(name);
    s.kind(kind);
    s.unit(unit);
    s.min_value(min_value);
    s.max_value(max_value);
    s.words(std::move(words));
    s.description(description);
    return s;
}

// ---------------------------------------------------------------- registry

namespace {
struct Registry {
    std::mutex mutex;
    std::map<std::string, ExecutorFactory> factories;  // guarded by mutex
};
Registry& registry()
{
    static Registry r;
    static std::once_flag builtins;
    std::call_once(builtins, [] {
        r.factories["mobile-vacuum"] = make_mobile_vacuum_executor;
        r.factories["arm"] = make_arm_executor;
    });
    return r;
}
}  // namespace

void register_executor(const std::string& kind, ExecutorFactory factory)
{
    auto& r = registry();
    std::lock_guard lock(r.mutex);
    r.factories[kind] = std::move(factory);
}

std::vector<std::string> executor_kinds()
{
    auto& r = registry();
    std::lock_guard lock(r.mutex);
    std::vector<std::string> kinds;
    for (const auto& [k, f] : r.factories) {
        kinds.push_back(k);
    }
    return kinds;
}

std::unique_ptr<Executor> make_executor(const std::string& kind, app::ConfigFile& file, const std::string& config_dir)
{
    ExecutorFactory factory;
    {
        auto& r = registry();
        std::lock_guard lock(r.mutex);
        const auto it = r.factories.find(kind);
        if (it != r.factories.end()) {
            factory = it->second;
        }
    }
    if (!factory) {
        const std::string known = join(executor_kinds(), [](const std::string& x) { return x; });
        throw app::ConfigError(file.where("kind") + "unknown executor kind \"" + kind + "\"; known: " + known);
    }
    return factory(file, config_dir);
}

}  // namespace pbi::robot
