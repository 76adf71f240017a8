#include "robot/executor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "primitive/validate.hpp"
#include "robot/arm_executor.hpp"
#include "robot/mobile_executor.hpp"

namespace pbi::robot {

std::optional<std::string> validate_call(const msg::PrimitiveCall& call, const std::vector<PrimitiveDef>& defs,
                                         const std::string& robot_kind)
{
    const auto def = std::find_if(defs.begin(), defs.end(), [&](const PrimitiveDef& d) { return d.spec.name() == call.primitive(); });
    if (def == defs.end()) {
        std::vector<msg::PrimitiveSpec> specs;
        for (const PrimitiveDef& d : defs) specs.push_back(d.spec);
        return primitive::check_call(call, specs, robot_kind, primitive::any_may_be_omitted);  // names what it runs
    }
    return primitive::check_call(call, def->spec, [&](const std::string& name) {
        return std::find(def->optional.begin(), def->optional.end(), name) != def->optional.end();
    });
}

Updates rejected(const std::string& command_id, const msg::PrimitiveCall& call, const std::string& why)
{
    return {{command_id, call.primitive(), msg::PRIMITIVE_REJECTED, 0, why}};
}

std::optional<Updates> refused_or_stopped(Executor& e, const std::vector<PrimitiveDef>& defs,
                                          const std::string& command_id, const msg::PrimitiveCall& call)
{
    if (auto why = validate_call(call, defs, e.kind())) {
        return rejected(command_id, call, *why);
    }
    if (call.primitive() != "Stop") {
        return std::nullopt;
    }
    Updates out = e.halt(msg::PRIMITIVE_PREEMPTED, "stopped by Stop (command " + command_id + ")");
    out.push_back({command_id, "Stop", msg::PRIMITIVE_ACCEPTED, 0, ""});
    out.push_back({command_id, "Stop", msg::PRIMITIVE_SUCCEEDED, 1.0, "stopped"});
    return out;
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
        std::string known;
        for (const std::string& k : executor_kinds()) {
            known += known.empty() ? "" : ", ";
            known += k;
        }
        throw app::ConfigError(file.where("kind") + "unknown executor kind \"" + kind + "\"; known: " + known);
    }
    return factory(file, config_dir);
}

}  // namespace pbi::robot
