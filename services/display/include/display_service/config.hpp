// pbi-display's configuration: one YAML file (deploy/display.yaml documents every key),
// every key optional. The core's part (priorities, rates, limits, the access token, the
// ghost) and the service's (the web server, late joiners' history, the log level).
// Keys are the field names, except: priority.high / .medium / .low, trail.spacing /
// .length / .period, limits.max_text / .max_primitives / .max_coordinate / .max_velocity,
// ghost.max_time / .sample_period / .occupied_above, access_token_file (a path), and
// address, port, event_limit for the server.
#pragma once

#include <cstddef>
#include <string>

#include "app/config.hpp"
#include "display_service/ghost.hpp"
#include "web/server.hpp"

namespace pbi::display_service {

struct DisplayConfig {
    long priority_high = 10;         // Stop (Table 5: High)
    long priority_medium = 5;        // single primitives: Goto, Move (Table 5: Medium)
    long priority_low = 3;           // programs (Table 5: Low)
    double max_state_rate_hz = 25;   // Hz, robot/state to browsers at most (per robot); 0: every sample
    double trail_spacing = 0.05;     // m between trail points
    std::size_t trail_length = 2000; // points kept per robot
    double trail_period = 0.5;       // s between trail updates to browsers, at most
    double max_move_duration = 10;   // s, a Move from the GUI
    bool run_accepted = false;       // on Accept, also send the remainder as a TaskRequest
                                     // (source "suggestion"); off when pbi-interpret runs it
    // Non-empty: every control message (goto, move, stop, run_program, save_program,
    // respond) must carry it as "token"; a browser without it may only watch. From the
    // first line of access_token_file, or PBI_DISPLAY_TOKEN.
    std::string access_token;
    // Limits on what a browser sends (a message outside them is refused, nothing sent on).
    std::size_t max_text = 200;         // characters of a robot id, name, suggestion id or tag
    std::size_t max_primitives = 200;   // primitives in a program saved from the editor
    double max_coordinate = 1000;       // m, |x| and |y| of a Goto and of editor points
    double max_velocity = 5;            // m/s, |velocity| of a Move
    GhostParams ghost;                  // the suggestion's ghost (ghost.hpp)

    web::ServerConfig server;           // address, port, event_limit (events per browser)
    std::size_t event_history = 200;    // events kept for browsers that join late
    std::string log_level = "info";     // trace, debug, info, warn or error

    // Reads every key above from `file`; a non-empty `env_token` (PBI_DISPLAY_TOKEN)
    // replaces the file's token. Throws app::ConfigError (file:line:key and the value) on a
    // bad value, an unknown key, an access token file that cannot be read or holds fewer
    // than 16 characters, and priorities not high > medium > low.
    static DisplayConfig load(app::ConfigFile& file, const char* env_token = nullptr);
};

}  // namespace pbi::display_service
