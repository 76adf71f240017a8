#include "app/config.hpp"

#include <cmath>
#include <sstream>

namespace pbi::app {

namespace {

std::string shown(const YAML::Node& n)
{
    if (n.IsScalar()) {
        return "\"" + n.Scalar() + "\"";
    }
    return n.IsSequence() ? "a list" : n.IsMap() ? "a map" : "nothing";
}

// A key that is a list or a map ("? [a, b]: 1") names no setting: refused with its line.
void collect_keys(const std::string& path, const YAML::Node& node, const std::string& prefix,
                  std::vector<std::pair<std::string, int>>& out)
{
    for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
            throw ConfigError(path + ":" + std::to_string(kv.first.Mark().line + 1) + ": a key must be a name, got " +
                              shown(kv.first) + (prefix.empty() ? "" : " under '" + prefix.substr(0, prefix.size() - 1) + "'"));
        }
        const std::string key = prefix + kv.first.Scalar();
        if (kv.second.IsMap()) {
            collect_keys(path, kv.second, key + ".", out);
        } else {
            out.emplace_back(key, kv.first.Mark().line + 1);
        }
    }
}

}  // namespace

ConfigFile::ConfigFile() : path_("<defaults>"), root_(YAML::NodeType::Map) {}

ConfigFile::ConfigFile(std::string path) : path_(std::move(path))
{
    try {
        root_ = YAML::LoadFile(path_);
    } catch (const YAML::BadFile&) {
        throw ConfigError(path_ + ": cannot read the config file");
    } catch (const YAML::Exception& e) {
        throw ConfigError(path_ + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
    }
    if (root_.IsNull()) {
        root_ = YAML::Node(YAML::NodeType::Map);
    }
    if (!root_.IsMap()) {
        throw ConfigError(path_ + ":1: expected a map of settings, got " + shown(root_));
    }
}

// Recursion rather than a loop: assigning one YAML::Node to another writes into the
// node it refers to, so a cursor variable would edit the document.
static std::optional<YAML::Node> find_in(const YAML::Node& node, const std::string& key)
{
    if (!node.IsMap()) {
        return std::nullopt;
    }
    const std::size_t dot = key.find('.');
    const YAML::Node child = node[key.substr(0, dot)];
    if (!child.IsDefined()) {
        return std::nullopt;
    }
    if (dot == std::string::npos) {
        return child;
    }
    return find_in(child, key.substr(dot + 1));
}

std::optional<YAML::Node> ConfigFile::find(const std::string& key) const
{
    return find_in(root_, key);
}

std::string ConfigFile::where(const std::string& key) const
{
    const auto node = find(key);
    const int line = node ? node->Mark().line + 1 : 0;
    return path_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": key '" + key + "': ";
}

void ConfigFile::fail(const std::string& key, const std::string& what) const { throw ConfigError(where(key) + what); }

void ConfigFile::check_range(const std::string& key, double value, Range range) const
{
    if (!std::isfinite(value) || value < range.min || value > range.max) {
        std::ostringstream s;
        s << "value " << value << " is out of range [" << range.min << ", " << range.max << "]";
        fail(key, s.str());
    }
}

template <class T>
T ConfigFile::convert(const std::string& key, const YAML::Node& node, Range range) const
{
    if constexpr (std::is_same_v<T, std::string>) {
        if (!node.IsScalar()) {
            fail(key, "expected text, got " + shown(node));
        }
        return node.Scalar();
    } else {
        if (!node.IsScalar()) {
            fail(key, std::string("expected ") + (std::is_same_v<T, bool> ? "true or false" : "a number") + ", got " +
                          shown(node));
        }
        T value{};
        if (!YAML::convert<T>::decode(node, value)) {
            fail(key, std::string("expected ") +
                          (std::is_same_v<T, bool> ? "true or false"
                           : std::is_integral_v<T> ? "an integer"
                                                   : "a number") +
                          ", got " + shown(node));
        }
        if constexpr (!std::is_same_v<T, bool>) {
            check_range(key, static_cast<double>(value), range);
        }
        return value;
    }
}

template <class T>
void ConfigFile::read(const std::string& key, T& out, Range range)
{
    asked_.insert(key);
    const auto node = find(key);
    if (!node) {
        return;
    }
    if constexpr (requires { typename T::value_type; } && !std::is_same_v<T, std::string>) {
        using E = typename T::value_type;
        if (!node->IsSequence()) {
            fail(key, "expected a list, got " + shown(*node));
        }
        T values;
        for (std::size_t i = 0; i < node->size(); ++i) {
            values.push_back(convert<E>(key + "[" + std::to_string(i) + "]", (*node)[i], range));
        }
        out = std::move(values);
    } else {
        out = convert<T>(key, *node, range);
    }
}

template <class T>
void ConfigFile::require(const std::string& key, T& out, Range range)
{
    if (!find(key)) {
        asked_.insert(key);
        throw ConfigError(path_ + ": key '" + key + "' is required");
    }
    read(key, out, range);
}

void ConfigFile::reject_unknown() const
{
    std::vector<std::pair<std::string, int>> keys;
    collect_keys(path_, root_, "", keys);
    for (const auto& [key, line] : keys) {
        if (!asked_.contains(key)) {
            std::string known;
            for (const auto& k : asked_) {
                known += (known.empty() ? "" : ", ") + k;
            }
            throw ConfigError(path_ + ":" + std::to_string(line) + ": unknown key '" + key + "' (known: " + known + ")");
        }
    }
}

#define PBI_CONFIG_TYPES(T)                                                   \
    template void ConfigFile::read<T>(const std::string&, T&, Range);         \
    template void ConfigFile::require<T>(const std::string&, T&, Range);      \
    template void ConfigFile::read<std::vector<T>>(const std::string&, std::vector<T>&, Range); \
    template void ConfigFile::require<std::vector<T>>(const std::string&, std::vector<T>&, Range);
PBI_CONFIG_TYPES(bool)
PBI_CONFIG_TYPES(int)
PBI_CONFIG_TYPES(long)
PBI_CONFIG_TYPES(double)
PBI_CONFIG_TYPES(std::string)
#undef PBI_CONFIG_TYPES

}  // namespace pbi::app
