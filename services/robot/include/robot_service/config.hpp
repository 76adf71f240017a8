// pbi-robot's configuration: one YAML file (deploy/robot.yaml documents every key) holds the
// service's keys, read here, and the executor's own keys, read by the factory of its kind
// (robot::make_executor). A bad value is an app::ConfigError naming the file, the line, the
// key and the value:
//   deploy/robot.yaml:3: key 'robot_id': the robot id must not be empty
#pragma once

#include <memory>
#include <string>

#include "app/config.hpp"
#include "robot/executor.hpp"
#include "robot/node.hpp"

namespace pbi::robot_service {

struct RobotServiceConfig {
    // robot_id (the DDS key of every sample), control_rate_hz (ticks per simulated second,
    // 20..1000), time_scale (simulated seconds per wall second, 0.01..1000),
    // deadman_timeout (s of wall time, 0.01..3600), map_period (s of wall time between map
    // samples, 0.01..3600); their meaning in robot/node.hpp.
    robot::NodeConfig node;
    std::string kind = "mobile-vacuum";  // the executor's kind, one of robot::executor_kinds()
    std::string log_level = "info";      // trace, debug, info, warn, error or off

    // What pbi-robot's flags set over the file (empty: the file's value).
    struct Overrides {
        std::string robot_id;   // --robot-id
        std::string kind;       // --kind: the executor's keys still come from the file
        std::string log_level;  // --log-level
    };

    // Reads the service's keys of `file` and applies `overrides`. Throws app::ConfigError
    // (file:line: key 'k': ...) on a wrong type or a value out of range. Leaves the
    // executor's keys, and the check for keys nobody knows, to configure().
    static RobotServiceConfig load(app::ConfigFile& file, const Overrides& overrides);
};

// Everything pbi-robot runs with: the settings and the executor they chose, both from one file.
struct RobotSetup {
    RobotServiceConfig config;
    std::unique_ptr<robot::Executor> executor;
};

// The configure step of pbi-robot: the file at `config_path` (required: it names the world
// and the robot), the executor of the chosen kind built from the same file (paths in it
// relative to the file's folder; the "ros2" kind registered first), no key left unknown, a
// robot id that is not empty, and the service's logger installed at its level. Any failure
// in it is an app::ConfigError with one line naming what to fix (a bad world file: its
// line; an unknown kind: the known ones).
RobotSetup configure(const std::string& config_path, const RobotServiceConfig::Overrides& overrides);

}  // namespace pbi::robot_service
