// pbi-user's configuration: one YAML file (deploy/user.yaml) naming the person and the
// scenario they perform. Read once at start; every error is one app::ConfigError line that
// names the file and line (exit 2).
#pragma once

#include <string>
#include <vector>

#include "user/scenario.hpp"

namespace pbi::user_service {

struct UserConfig {
    std::string user_id = "sim-user";          // GloveSample.user_id
    int user_seed = 7;                         // the person's hands: size, speed, style, tremor, glove errors
    std::string robot_id = "cye";              // the robot the person watches for `wait until`
    std::string voice = "slt";                 // flite voice
    std::string microphone = "sim-user-mic";   // AudioChunk.source_id
    double noise_rms = 30;                     // room noise between utterances, 16-bit units
    // The tracker's transmitter as measured from the robot's home: x, y, z (m), yaw (rad).
    std::vector<double> transmitter = {-0.5, -1.5, 0.9, 0.0};
    // Where the transmitter really is minus where it was measured: x, y, z (m).
    std::vector<double> transmitter_error = {0.01, -0.005, 0.0};
    std::string scenario;                      // the scenario file, as opened (see load)
    std::vector<user::ScenarioStep> steps;     // its `steps:`, parsed
    double listen_timeout = 30;                // s for pbi-gesture and pbi-speech to listen (0: no wait)
    std::string log_level = "info";

    // Reads every key above from `path`, then the scenario file and its steps. The
    // scenario is the config's `scenario` key, relative to the config file, unless
    // `scenario_override` (--scenario) names one: that one is relative to the working
    // directory, and the key is then optional. Throws app::ConfigError for an unreadable
    // file, a wrong type, a value out of range, an unknown key, a transmitter that is not
    // [x, y, z, yaw] or an error that is not [x, y, z], and a step that does not parse
    // ("scenario.yaml:3: key 'steps': step 2 ...", the step's number and what was expected).
    static UserConfig load(const std::string& path, const std::string& scenario_override = "");
};

}  // namespace pbi::user_service
