// pbi-foxglove's configuration: one YAML file (deploy/foxglove.yaml documents every key),
// every key optional.
#pragma once

#include <cstddef>
#include <string>

#include "app/config.hpp"
#include "foxglove/scene.hpp"
#include "web/server.hpp"

namespace pbi::foxglove_service {

struct FoxgloveConfig {
    // address, port (8765, Foxglove's default), max_clients, queue_bytes (bytes of events
    // waiting per client), event_limit (events waiting per client).
    web::ServerConfig server{.address = "127.0.0.1",
                             .port = 8765,
                             .ws_path = "/",
                             .event_limit = 1000,
                             .max_message = 1 << 20,
                             .client_prefix = "foxglove",
                             .byte_limit = 8u << 20,
                             .max_clients = 32,
                             .subprotocol = "foxglove.websocket.v1"};
    // Non-empty: a client may publish only when it connected with ?token=<it>. From the
    // first line of access_token_file, or PBI_FOXGLOVE_TOKEN.
    std::string access_token;
    double discovery_period = 0.5;  // s between looks at the bus for topics that came or went
    foxglove::SceneParams scene;    // scene.robot_radius, scene.gesture_lifetime, scene.ghost_lifetime
    std::string log_level = "info";

    // Reads every key above; a non-empty `env_token` replaces the file's token. Throws
    // app::ConfigError (file:line:key and the value) on a bad value or an unknown key.
    static FoxgloveConfig load(app::ConfigFile& file, const char* env_token = nullptr);
};

}  // namespace pbi::foxglove_service
