// pbi-arbiter's configuration: one YAML file (deploy/arbiter.yaml documents every key),
// every key optional. Each value is range-checked as it is read; a bad one is an
// app::ConfigError naming the file, the line, the key and the value:
//   deploy/arbiter.yaml:4: key 'heartbeat_period': value 20 is out of range [0.005, 10]
#pragma once

#include <string>

#include "app/config.hpp"
#include "arbiter_service/overload.hpp"
#include "arbitration/arbiter.hpp"
#include "arbitration/policy.hpp"

namespace pbi::arbiter_service {

struct ArbiterServiceConfig {
    // heartbeat_period (s, 0.005..10), status_min_period (s, 0..1), status_coalesce_above
    // (tasks, 0..1e6), status_list_limit (tasks, 1..1e5), unknown_robot_limit (robots,
    // 0..1e5); their meaning in arbitration/arbiter.hpp.
    arbitration::ArbiterConfig arbiter;
    // The arbitration policy tree's file as the config names it, relative to the config
    // file's folder (an absolute path stays as it is); empty: the built-in tree.
    std::string policy;
    std::string log_level = "info";  // trace, debug, info, warn, error or off
    long batch_limit = 256;          // inbound samples handled between status publications, 1..1e6
    // Inbox lanes (inbox_requests, inbox_urgent for both the Stop and the outranking lane,
    // inbox_service: samples, 1..1e7), max_pending (tasks per robot, 0..status_list_limit:
    // the statuses list at most that many, the count admit() sees), request_rate and
    // robot_request_rate (requests/s, 0..1e6), request_burst and robot_request_burst
    // (requests, 1..1e7); their meaning in overload.hpp.
    OverloadConfig overload;

    // Reads every key of `file`, then refuses a key it does not know. Throws
    // app::ConfigError (file:line: key 'k': ...) on a wrong type or a value out of range.
    static ArbiterServiceConfig load(app::ConfigFile& file);
};

// Everything pbi-arbiter runs with.
struct ArbiterSetup {
    ArbiterServiceConfig config;
    arbitration::PolicyTree policy;  // the tree config.policy names
};

// The configure step of pbi-arbiter: the file at `config_path` (empty: the defaults),
// `log_level` over the file's when not empty, the policy tree the file names, and the
// service's logger installed at that level. Any failure in it is an app::ConfigError
// with one line naming what to fix (a bad policy file: its file and line; a bad log level).
ArbiterSetup configure(const std::string& config_path, const std::string& log_level);

}  // namespace pbi::arbiter_service
