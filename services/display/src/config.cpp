#include "display_service/config.hpp"

#include "web/access.hpp"

namespace pbi::display_service {

DisplayConfig DisplayConfig::load(app::ConfigFile& file, const char* env_token)
{
    DisplayConfig d;
    web::ServerConfig& s = d.server;
    long text_limit = static_cast<long>(d.max_text), primitive_limit = static_cast<long>(d.max_primitives);
    long port = s.port, event_limit = static_cast<long>(s.event_limit), trail_length = static_cast<long>(d.trail_length);
    long event_history = static_cast<long>(d.event_history);
    file.read("log_level", d.log_level);
    file.read("address", s.address);
    file.read("port", port, {.min = 0, .max = 65535});
    file.read("event_limit", event_limit, {.min = 1, .max = 100000});
    file.read("event_history", event_history, {.min = 0, .max = 100000});
    file.read("priority.high", d.priority_high);
    file.read("priority.medium", d.priority_medium);
    file.read("priority.low", d.priority_low);
    file.read("max_state_rate_hz", d.max_state_rate_hz, {.min = 0, .max = 1000});
    file.read("trail.spacing", d.trail_spacing, {.min = 0.001, .max = 10});
    file.read("trail.length", trail_length, {.min = 0, .max = 1000000});
    file.read("trail.period", d.trail_period, {.min = 0, .max = 60});
    file.read("max_move_duration", d.max_move_duration, {.min = 0.1, .max = 60});
    file.read("run_accepted", d.run_accepted);
    std::string token_file;
    file.read("access_token_file", token_file);
    file.read("limits.max_text", text_limit, {.min = 1, .max = 10000});
    file.read("limits.max_primitives", primitive_limit, {.min = 1, .max = 100000});
    file.read("limits.max_coordinate", d.max_coordinate, {.min = 0.1, .max = 1e6});
    file.read("limits.max_velocity", d.max_velocity, {.min = 0.01, .max = 100});
    d.max_text = static_cast<std::size_t>(text_limit);
    d.max_primitives = static_cast<std::size_t>(primitive_limit);
    if (!token_file.empty()) {
        d.access_token = web::read_token_file(file.where("access_token_file"), token_file);
    }
    if (env_token != nullptr && *env_token != 0) {
        d.access_token = env_token;
    }
    file.read("ghost.max_time", d.ghost.max_time, {.min = 1, .max = 3600});
    file.read("ghost.sample_period", d.ghost.sample_period, {.min = 0.02, .max = 10});
    file.read("ghost.occupied_above", d.ghost.occupied_above, {.min = 0.5, .max = 1});
    file.reject_unknown();
    s.port = static_cast<uint16_t>(port);
    s.event_limit = static_cast<std::size_t>(event_limit);
    d.event_history = static_cast<std::size_t>(event_history);
    d.trail_length = static_cast<std::size_t>(trail_length);
    if (d.priority_high <= d.priority_medium || d.priority_medium <= d.priority_low) {
        throw app::ConfigError(file.where("priority.medium") + "priorities must be high > medium > low, got " +
                               std::to_string(d.priority_high) + " " + std::to_string(d.priority_medium) + " " +
                               std::to_string(d.priority_low));
    }
    return d;
}

}  // namespace pbi::display_service
