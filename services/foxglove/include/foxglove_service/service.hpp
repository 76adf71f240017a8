// pbi-foxglove as a service: every PBI topic live in Foxglove over the Foxglove WebSocket
// protocol, without ROS (the role foxglove_bridge has for ROS 2). The protocol and the
// bridge are common/foxglove's; this is their bus side:
//   - every look at the bus (discovery_period) offers each PBI topic some other
//     participant publishes in this partition, as CDR with the omgidl schema of
//     idl/pbi.idl (the bytes and schema the MCAP recorder writes), and the derived
//     channels (/pbi/scene, /pbi/tf, /pbi/map, foxglove/scene.hpp) whose sources are there;
//   - a topic's reader exists while some client subscribes to it or to a channel made from it;
//   - a client holding the token may publish pbi/task/request, as JSON or CDR.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "foxglove/bridge.hpp"
#include "foxglove_service/config.hpp"
#include "web/server.hpp"

namespace pbi::foxglove_service {

class FoxgloveService {
public:
    // Listens on config.server at once: an address or port it cannot listen on is an
    // app::ConfigError naming them. Borrows the participant.
    FoxgloveService(const FoxgloveConfig& config, bus::Participant& participant);
    ~FoxgloveService();

    // Serves, prints the URL to connect to on stdout, and runs until SIGINT or SIGTERM.
    int run(app::ShutdownSignal& stop);
    uint16_t port() const { return server_->port(); }

private:
    class Tap;
    // The channels on offer for what the bus has now.
    std::vector<foxglove::Offer> offers() const;

    const FoxgloveConfig config_;
    bus::Participant& participant_;
    std::unique_ptr<Tap> tap_;
    std::unique_ptr<foxglove::Bridge> bridge_;
    std::unique_ptr<web::Server> server_;
};

}  // namespace pbi::foxglove_service
