// One config file per service, in YAML. Reading is strict and every error is one line
// that names the file, the line, the key and the value:
//   deploy/robot.yaml:7: key 'max_speed': expected a number, got "fast"
//
//   app::ConfigFile file("deploy/robot.yaml");          // throws ConfigError
//   RobotConfig c;                                      // defaults in-class
//   file.read("max_speed", c.max_speed, {.min = 0});    // optional key, range-checked
//   file.read("robot_id", c.robot_id);
//   file.reject_unknown();                              // a misspelt key is an error
#pragma once

#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "base/error.hpp"

namespace pbi::app {

using base::ConfigError;  // one type for every configuration error (base/error.hpp)

struct Range {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
};

class ConfigFile {
public:
    // Loads `path`; an unreadable file or bad YAML throws ConfigError with file and line.
    explicit ConfigFile(std::string path);
    // A config of defaults only (no file given).
    ConfigFile();

    // Reads `key` (dotted for nested maps, "planner.resolution") into `out` when present;
    // absent keys leave `out` unchanged. T is bool, int, long, double, std::string or a
    // std::vector of those. Throws ConfigError on a wrong type or a value outside `range`.
    template <class T>
    void read(const std::string& key, T& out, Range range = {});
    // As read(), but the key must be present.
    template <class T>
    void require(const std::string& key, T& out, Range range = {});

    // Throws ConfigError naming the first key no read()/require() asked for.
    void reject_unknown() const;

    const std::string& path() const { return path_; }
    // "file:line: key 'k': " for messages about a value that was read.
    std::string where(const std::string& key) const;

private:
    std::optional<YAML::Node> find(const std::string& key) const;
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    void check_range(const std::string& key, double value, Range range) const;
    template <class T>
    T convert(const std::string& key, const YAML::Node& node, Range range) const;

    std::string path_;
    YAML::Node root_;
    std::set<std::string> asked_;
};

}  // namespace pbi::app
