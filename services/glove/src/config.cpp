#include "glove_service/config.hpp"

#include "glove/serial.hpp"
#include "hand/script.hpp"

namespace pbi::glove_service {

GloveConfig GloveConfig::load(app::ConfigFile& f)
{
    GloveConfig c;
    f.read("source", c.source);
    if (c.source != "simulated" && c.source != "recording" && c.source != "serial") {
        throw app::ConfigError(f.where("source") + "expected simulated, recording or serial, got \"" + c.source + "\"");
    }
    f.read("user_id", c.user_id);
    f.read("user_seed", c.user_seed, {.min = 0, .max = 1e9});
    f.read("repeat", c.repeat);
    f.read("script", c.script);
    f.read("transmitter", c.transmitter);
    if (c.transmitter.size() != 4) {
        throw app::ConfigError(f.where("transmitter") + "expected [x, y, z, yaw], got " +
                               std::to_string(c.transmitter.size()) + " numbers");
    }
    f.read("transmitter_error", c.transmitter_error);
    if (c.transmitter_error.size() != 3) {
        throw app::ConfigError(f.where("transmitter_error") + "expected [dx, dy, dz], got " +
                               std::to_string(c.transmitter_error.size()) + " numbers");
    }
    f.read("recording", c.recording);
    f.read("device", c.device);
    f.read("baud", c.baud, {.min = 1200, .max = 4000000});
    f.read("max_age", c.max_age, {.min = 0.001, .max = 60});
    f.read("log_level", c.log_level);
    f.reject_unknown();
    if (c.source == "simulated") {
        auto steps = hand::parse_script(c.script);
        if (!steps) throw app::ConfigError(f.where("script") + steps.error().message());
    }
    if (c.source == "recording" && c.recording.empty()) {
        throw app::ConfigError(f.path() + ": source recording needs 'recording: FILE'");
    }
    if (c.source == "serial" && c.device.empty()) {
        throw app::ConfigError(f.path() + ": source serial needs 'device: /dev/...'");
    }
    return c;
}

void GloveConfig::use_script(const std::vector<std::string>& steps)
{
    if (auto parsed = hand::parse_script(steps); !parsed) {
        throw app::ConfigError("--step: " + parsed.error().message());
    }
    script = steps;
}

std::unique_ptr<glove::GloveSource> make_source(const GloveConfig& c, const app::ConfigFile& f)
{
    hand::TransmitterMount mount;
    mount.position = Eigen::Vector3d(c.transmitter[0], c.transmitter[1], c.transmitter[2]);
    mount.yaw = c.transmitter[3];
    if (c.source == "recording") {
        auto r = glove::RecordingSource::open(c.recording, c.repeat);
        if (!r) throw app::ConfigError(f.where("recording") + r.error().message());
        return std::move(*r);
    }
    if (c.source == "serial") {
        auto s = glove::SerialGloveSource::open(c.device, c.baud, mount, c.user_id);
        if (!s) throw app::ConfigError(f.where("device") + s.error().message());
        return std::move(*s);
    }
    auto steps = hand::parse_script(c.script);
    if (!steps) throw app::ConfigError(f.where("script") + steps.error().message());
    hand::SimulatedWorld world;
    world.configured = mount;
    world.transmitter_error = Eigen::Vector3d(c.transmitter_error[0], c.transmitter_error[1], c.transmitter_error[2]);
    hand::UserProfile user = hand::UserProfile::random(c.user_id, static_cast<std::uint64_t>(c.user_seed));
    return std::make_unique<glove::ScriptSource>(std::move(user), std::move(*steps), world,
                                                 static_cast<std::uint64_t>(c.user_seed), c.repeat);
}

}  // namespace pbi::glove_service
