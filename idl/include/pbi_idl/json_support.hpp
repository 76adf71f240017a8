// Helpers for the JSON conversion that idl/gen_json.py generates. Reading is strict:
// an unknown field, a value of the wrong type or out of range throws FieldError whose
// message names the field's path and the value, e.g.
//   field 'call.parameters[0].kind': unknown value "PARAMETER_FOO" (expected one of ...)
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace pbi::json_support {

class FieldError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline std::string join(const std::string& path, const char* field)
{
    return path.empty() ? std::string(field) : path + "." + field;
}

inline std::string shown(const nlohmann::ordered_json& j)
{
    std::string s = j.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

[[noreturn]] inline void fail(const std::string& path, const std::string& what)
{
    throw FieldError("field '" + (path.empty() ? std::string("<sample>") : path) + "': " + what);
}

template <std::size_t N>
void require_object(const nlohmann::ordered_json& j, const std::string& path, const char* type,
                    const char* const (&fields)[N])
{
    if (!j.is_object()) {
        fail(path, std::string("expected an object (") + type + "), got " + shown(j));
    }
    for (const auto& item : j.items()) {
        bool known = false;
        for (const char* f : fields) {
            known = known || item.key() == f;
        }
        if (!known) {
            std::string list;
            for (const char* f : fields) {
                list += (list.empty() ? "" : ", ") + std::string(f);
            }
            throw FieldError("unknown field '" + join(path, item.key().c_str()) + "' (" + type +
                             " has: " + list + ")");
        }
    }
}

template <class T>
void scalar_from_json(const nlohmann::ordered_json& j, T& out, const std::string& path)
{
    if constexpr (std::is_same_v<T, std::string>) {
        if (!j.is_string()) {
            fail(path, "expected a string, got " + shown(j));
        }
        out = j.get<std::string>();
    } else if constexpr (std::is_same_v<T, bool>) {
        if (!j.is_boolean()) {
            fail(path, "expected true or false, got " + shown(j));
        }
        out = j.get<bool>();
    } else if constexpr (std::is_floating_point_v<T>) {
        if (j.is_string()) {  // the spelling number_to_json gives non-finite values
            const auto s = j.get<std::string>();
            if (s == "nan" || s == "inf" || s == "-inf") {
                out = s == "nan" ? std::numeric_limits<T>::quiet_NaN()
                                 : (s == "inf" ? 1 : -1) * std::numeric_limits<T>::infinity();
                return;
            }
        }
        if (!j.is_number()) {
            fail(path, "expected a number, got " + shown(j));
        }
        out = j.get<T>();
    } else {
        if (j.is_number_float()) {
            const double d = j.get<double>();
            if (d != std::floor(d)) {
                fail(path, "expected an integer, got " + shown(j));
            }
        } else if (!j.is_number_integer()) {
            fail(path, "expected an integer, got " + shown(j));
        }
        const bool in_range = j.is_number_unsigned()
            ? j.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<T>::max())
            : j.get<double>() >= static_cast<double>(std::numeric_limits<T>::min()) &&
              j.get<double>() <= static_cast<double>(std::numeric_limits<T>::max());
        if (!in_range) {
            fail(path, "value " + shown(j) + " is out of range");
        }
        out = j.is_number_unsigned() ? static_cast<T>(j.get<uint64_t>()) : static_cast<T>(j.get<int64_t>());
    }
}

template <class E, std::size_t N>
E enum_from_json(const nlohmann::ordered_json& j, const std::string& path,
                 const std::pair<const char*, E> (&names)[N])
{
    if (j.is_string()) {
        for (const auto& [name, value] : names) {
            if (j.get<std::string>() == name) {
                return value;
            }
        }
    } else if (j.is_number_integer()) {
        const auto i = j.get<int64_t>();
        if (i >= 0 && i < static_cast<int64_t>(N)) {
            return names[i].second;
        }
    }
    std::string list;
    for (const auto& [name, value] : names) {
        list += (list.empty() ? "" : ", ") + std::string(name);
    }
    fail(path, "unknown value " + shown(j) + " (expected one of " + list + ")");
}

template <class Seq, class F>
nlohmann::ordered_json seq_to_json(const Seq& seq, F&& element)
{
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& e : seq) {
        a.push_back(element(e));
    }
    return a;
}

// JSON has no NaN or infinity; they print as strings so that nothing is lost silently.
template <class T>
nlohmann::ordered_json number_to_json(T v)
{
    if (std::isfinite(v)) {
        return v;
    }
    return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

template <class T, class F>
void seq_from_json(const nlohmann::ordered_json& j, std::vector<T>& out, const std::string& path, F&& element)
{
    if (!j.is_array()) {
        fail(path, "expected an array, got " + shown(j));
    }
    out.assign(j.size(), T{});
    for (std::size_t i = 0; i < j.size(); ++i) {
        element(j[i], out[i], path + "[" + std::to_string(i) + "]");
    }
}

template <class T, std::size_t N, class F>
void array_from_json(const nlohmann::ordered_json& j, std::array<T, N>& out, const std::string& path, F&& element)
{
    if (!j.is_array() || j.size() != N) {
        fail(path, "expected an array of " + std::to_string(N) + " values, got " + shown(j));
    }
    for (std::size_t i = 0; i < N; ++i) {
        element(j[i], out[i], path + "[" + std::to_string(i) + "]");
    }
}

}  // namespace pbi::json_support
