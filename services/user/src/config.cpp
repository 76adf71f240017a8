#include "user_service/config.hpp"

#include <filesystem>

#include "app/config.hpp"

namespace pbi::user_service {

UserConfig UserConfig::load(const std::string& path, const std::string& scenario_override)
{
    UserConfig c;
    app::ConfigFile f(path);
    f.read("user_id", c.user_id);
    f.read("user_seed", c.user_seed, {.min = 0});
    f.read("robot_id", c.robot_id);
    f.read("voice", c.voice);
    f.read("microphone", c.microphone);
    f.read("noise_rms", c.noise_rms, {.min = 0, .max = 10000});
    f.read("transmitter", c.transmitter);
    f.read("transmitter_error", c.transmitter_error);
    if (scenario_override.empty()) {
        f.require("scenario", c.scenario);
    } else {
        f.read("scenario", c.scenario);
    }
    f.read("listen_timeout", c.listen_timeout, {.min = 0, .max = 3600});
    f.read("log_level", c.log_level);
    f.reject_unknown();
    if (c.transmitter.size() != 4) {
        throw app::ConfigError(f.where("transmitter") + "expected [x, y, z, yaw]");
    }
    if (c.transmitter_error.size() != 3) {
        throw app::ConfigError(f.where("transmitter_error") + "expected [x, y, z]");
    }
    std::filesystem::path scenario = scenario_override.empty() ? c.scenario : scenario_override;
    if (scenario.is_relative() && scenario_override.empty()) {
        scenario = std::filesystem::path(path).parent_path() / scenario;
    }
    c.scenario = scenario.string();
    app::ConfigFile s(c.scenario);
    std::vector<std::string> steps;
    s.require("steps", steps);
    s.reject_unknown();
    auto parsed = user::parse_scenario(steps);
    if (!parsed) {
        throw app::ConfigError(s.where("steps") + parsed.error().message());
    }
    c.steps = std::move(*parsed);
    return c;
}

}  // namespace pbi::user_service
