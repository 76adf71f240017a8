// pbi-gesture's configuration: one YAML file (deploy/gesture.yaml), every key optional.
#pragma once

#include <string>

#include "app/config.hpp"
#include "gesture/spotter.hpp"

namespace pbi::gesture_service {

struct GestureConfig {
    std::string models = "deploy/models/gesture.hmm";  // pbi-gesture train's output
    std::string transform;        // optional: a user's adaptation (pbi-gesture adapt / pbi model adapt)
    std::string user_id;          // only this user's samples ("" every user)
    double beam = 300;            // gesture::SpotterOptions, log units
    double penalty = -10;         // word insertion penalty, log
    int max_delay = 120;          // frames (decision_margin <= 0 only)
    double decision_margin = 5;   // log units; <= 0: common/hmm's recognizer decides (slower, see gesture/decoder.hpp)
    double pair_window = 0.5;     // s: how long one hand's pointing or fist waits for the other's
    double max_gap = 0.25;        // s: a longer gap between a hand's sample stamps restarts its recognizer
    double idle_timeout = 1.0;    // s: a hand that sent nothing this long is finished (its last gesture reported)
    double max_age = 0.5;         // s: samples older than this on arrival are dropped
    bool adapt_online = false;    // unsupervised adaptation while running (gesture/online.hpp)
    double adapt_chunk = 30;      // s of one hand's motion per adaptation step
    std::string log_level = "info";  // trace, debug, info, warn or error

    // Throws app::ConfigError (file:line:key) on a bad value or unknown key.
    static GestureConfig load(app::ConfigFile& file);
    gesture::SpotterOptions spotter_options() const;
};

}  // namespace pbi::gesture_service
