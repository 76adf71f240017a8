#include "primitive/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace pbi::primitive {

namespace {

std::string num(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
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

std::optional<std::string> check_values(const std::string& where, const msg::Parameter& p, const msg::ParameterSpec& spec)
{
    switch (p.kind()) {
    case msg::PARAMETER_SCALAR:
        if (p.values().size() != 1) {
            return where + " takes one value, got " + std::to_string(p.values().size());
        }
        [[fallthrough]];
    case msg::PARAMETER_VECTOR:
        for (std::size_t i = 0; i < p.values().size(); ++i) {
            if (auto e = check_value(where, spec, p.values()[i], index_text(p.kind() != msg::PARAMETER_SCALAR, i))) {
                return e;
            }
        }
        return std::nullopt;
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
            if (auto e = check_value(where, spec, q.x(), idx + " x")) {
                return e;
            }
            if (auto e = check_value(where, spec, q.y(), idx + " y")) {
                return e;
            }
            if (!std::isfinite(q.z())) {
                return where + idx + " z = " + num(q.z()) + " is not a finite number";
            }
        }
        return std::nullopt;
    case msg::PARAMETER_WORD: {
        const auto& w = spec.words();
        if (!w.empty() && std::find(w.begin(), w.end(), p.word()) == w.end()) {
            return where + " = '" + p.word() + "' is not one of " + join(w, [](const std::string& x) { return x; }, "'");
        }
        return std::nullopt;
    }
    }
    return where + " has an unknown kind " + std::to_string(static_cast<int>(p.kind()));
}

}  // namespace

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

std::optional<std::string> check_call(const msg::PrimitiveCall& call, const msg::PrimitiveSpec& spec,
                                      const MayOmit& may_omit)
{
    const std::string& name = call.primitive();
    const auto& specs = spec.parameters();
    std::set<std::string> seen;
    for (const msg::Parameter& p : call.parameters()) {
        const auto s = std::find_if(specs.begin(), specs.end(), [&](const msg::ParameterSpec& x) { return x.name() == p.name(); });
        if (s == specs.end()) {
            const std::string known = join(specs, [](const msg::ParameterSpec& x) { return x.name(); });
            return name + ": unknown parameter '" + p.name() + "'" + (known.empty() ? "; it takes none" : "; it takes " + known);
        }
        if (!seen.insert(p.name()).second) {
            return name + ": parameter '" + p.name() + "' given twice";
        }
        const std::string where = name + ": parameter '" + p.name() + "'";
        if (p.kind() != s->kind()) {
            return where + " must be " + kind_name(s->kind()) + ", got " + kind_name(p.kind());
        }
        if (auto e = check_values(where, p, *s)) {
            return e;
        }
    }
    for (const auto& s : specs) {
        if (!seen.count(s.name()) && !may_omit(s.name())) {
            return name + ": parameter '" + s.name() + "' (" + kind_name(s.kind()) + ") is missing";
        }
    }
    return std::nullopt;
}

std::optional<std::string> check_call(const msg::PrimitiveCall& call, const std::vector<msg::PrimitiveSpec>& specs,
                                      const std::string& robot_kind, const MayOmit& may_omit)
{
    const auto spec = std::find_if(specs.begin(), specs.end(), [&](const msg::PrimitiveSpec& s) { return s.name() == call.primitive(); });
    if (spec == specs.end()) {
        const std::string known = join(specs, [](const msg::PrimitiveSpec& s) { return s.name(); });
        return "unknown primitive '" + call.primitive() + "': this robot (" + robot_kind + ") runs " + known;
    }
    return check_call(call, *spec, may_omit);
}

}  // namespace pbi::primitive
