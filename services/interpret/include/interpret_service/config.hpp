// pbi-interpret's configuration: one YAML file (deploy/interpret.yaml documents every key),
// every key optional, and three flags over it. Each value is range-checked as it is read;
// a bad one, or a key it does not know, is an app::ConfigError naming the file, the line,
// the key and the value:
//   deploy/interpret.yaml:9: key 'binding_window': value 40 is out of range [0, 30]
// Relative paths in the file are relative to its folder; without a file, to the shipped
// deploy/ folder (so the shipped semantics.xml is used).
#pragma once

#include <filesystem>
#include <string>

#include "app/config.hpp"
#include "intention/monitor_seam.hpp"
#include "interpret_service/gesture_gate.hpp"
#include "interpretation/interpreter.hpp"

namespace pbi::interpret_service {

// The command line's part: each, when not empty, wins over the file.
struct Flags {
    std::string config;     // --config: the YAML file; empty: every default
    std::string library;    // --library: the program library file
    std::string log_level;  // --log-level
};

struct InterpretConfig {
    std::string log_level = "info";  // log_level: trace, debug, info, warn, error or off (app::init_logging checks it)
    std::string semantics;           // semantics: the database file (default semantics.xml), resolved
    std::string library;             // library: the program library file, resolved (default_library())
    // binding_window (s, 0..30), gesture_latency (s, 0..10), gesture_history (s, 1..3600),
    // robots (ids, at least one; the first is addressed at start), names.<id> (words that
    // address it, default the id), address_words; their meaning in interpretation/interpreter.hpp.
    // id_prefix is not read: the service makes one per process.
    interpretation::InterpreterConfig interpreter;
    // gesture_rate (events/s per user, 0..1e6, 0: no limit), gesture_burst (events, 1..1e6),
    // inbox_gestures (events waiting, 1..1e7); their meaning in gesture_gate.hpp.
    GestureGateConfig gestures;
    bool intention = true;  // intention.enable: recognise programs and suggest their rest
    // intention.min_posterior (0..1), intention.goal_arcs (a Goto's arc as a cone to its
    // goal, intention/model.hpp), intention.min_confidence (0..1; the first version's
    // rule only), intention.min_steps (5 Hz ticks, 1..10000),
    // intention.min_state (primitive index, 0..1000), intention.priority (0..100),
    // intention.reset_jump (m, at least 0.01), intention.models (file; default next to the
    // library, programs.pb -> programs.models.pb); meaning in intention/monitor_seam.hpp.
    // robots and id_prefix are not read: the service sets them.
    intention::MonitorSeamConfig seam;

    // Reads the file `flags.config` names (none: the defaults), then the flags over it.
    // Throws app::ConfigError on a wrong type, a value out of range or an unknown key.
    static InterpretConfig load(const Flags& flags);
    // As load(), from an open file whose relative paths start at `dir`.
    static InterpretConfig load(app::ConfigFile& file, const std::filesystem::path& dir, const Flags& flags);
};

// $XDG_DATA_HOME/pbi/programs.pb, else ~/.local/share/pbi/programs.pb ($HOME unset: ./.local/...).
std::filesystem::path default_library();

}  // namespace pbi::interpret_service
