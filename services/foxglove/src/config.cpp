#include "foxglove_service/config.hpp"

#include "web/access.hpp"

namespace pbi::foxglove_service {

FoxgloveConfig FoxgloveConfig::load(app::ConfigFile& file, const char* env_token)
{
    FoxgloveConfig c;
    web::ServerConfig& s = c.server;
    long port = s.port, max_clients = static_cast<long>(s.max_clients), event_limit = static_cast<long>(s.event_limit);
    double queue_mib = static_cast<double>(s.byte_limit) / (1 << 20);
    std::string token_file;
    file.read("log_level", c.log_level);
    file.read("address", s.address);
    file.read("port", port, {.min = 0, .max = 65535});
    file.read("max_clients", max_clients, {.min = 1, .max = 10000});
    file.read("event_limit", event_limit, {.min = 1, .max = 1000000});
    file.read("queue_mib", queue_mib, {.min = 0.01, .max = 4096});
    file.read("access_token_file", token_file);
    file.read("discovery_period", c.discovery_period, {.min = 0.01, .max = 60});
    file.read("scene.robot_radius", c.scene.robot_radius, {.min = 0.01, .max = 10});
    file.read("scene.gesture_lifetime", c.scene.gesture_lifetime, {.min = 0, .max = 3600});
    file.read("scene.ghost_lifetime", c.scene.ghost_lifetime, {.min = 0, .max = 3600});
    file.reject_unknown();
    if (!token_file.empty()) {
        c.access_token = web::read_token_file(file.where("access_token_file"), token_file);
    }
    if (env_token != nullptr && *env_token != 0) {
        c.access_token = env_token;
    }
    s.port = static_cast<uint16_t>(port);
    s.max_clients = static_cast<std::size_t>(max_clients);
    s.event_limit = static_cast<std::size_t>(event_limit);
    s.byte_limit = static_cast<std::size_t>(queue_mib * (1 << 20));
    return c;
}

}  // namespace pbi::foxglove_service
