// pbi-glove's configuration (one YAML file, deploy/glove.yaml; every key optional) and the
// source it builds from it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "glove/source.hpp"

namespace pbi::glove_service {

struct GloveConfig {
    std::string source = "simulated";   // simulated | recording | serial
    // simulated
    std::string user_id = "sim-user";   // GloveSample.user_id
    int user_seed = 7;                  // the simulated person (anatomy, speed, glove errors)
    bool repeat = true;                 // start the script or recording over at its end
    std::vector<std::string> script = {  // hand/script.hpp's steps
        "pause 1.0",
        "right PTI at 2.0 1.5 hold 1.0",
        "pause 1.0",
        "right WVF for 2.0",
        "pause 1.0",
        "both PTI at 1.0 0.5 and 3.0 2.0 hold 1.0",
        "pause 1.0",
        "right TNO cycles 2",
        "garbage 2.0",
        "both GPW hold 0.8",
        "pause 1.5",
    };
    // The tracker's transmitter as measured from the robot's home: x, y, z (m), yaw (rad).
    std::vector<double> transmitter = {-0.5, -1.5, 0.9, 0.0};
    // simulated: where the transmitter really is minus where it was measured (m).
    std::vector<double> transmitter_error = {0.01, -0.005, 0.0};
    // recording
    std::string recording;              // JSON lines as `pbi topic echo pbi/glove` writes them
    // serial
    std::string device;                 // e.g. /dev/ttyUSB0
    int baud = 115200;
    // every source
    double max_age = 0.5;               // s: a sample older than this when it is sent is dropped
    std::string log_level = "info";     // trace, debug, info, warn or error

    // Reads every key above; throws app::ConfigError (file:line:key) on a bad value or an
    // unknown key, and on a script step that does not parse.
    static GloveConfig load(app::ConfigFile& file);
    // Replaces the script with `steps` (pbi-glove --step); throws app::ConfigError
    // "--step: ..." naming the step that does not parse.
    void use_script(const std::vector<std::string>& steps);
};

// The configured source. Throws app::ConfigError with a one-line reason (a missing
// recording, a device that does not open).
std::unique_ptr<glove::GloveSource> make_source(const GloveConfig& config, const app::ConfigFile& file);

}  // namespace pbi::glove_service
