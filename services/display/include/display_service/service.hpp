// pbi-display as a service: the web server and its page, the core between the browsers
// and the bus, the subscriptions and publishers (bus_adapter.hpp); the topics and the
// browser messages are listed in core.hpp. The core runs on the service loop's thread,
// the ghosts on a worker thread, the web server on its own I/O thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "display_service/bus_adapter.hpp"
#include "display_service/config.hpp"
#include "display_service/core.hpp"
#include "web/hub.hpp"
#include "web/server.hpp"

namespace pbi::display_service {

class DisplayService {
public:
    // Publishes on `participant` (borrowed, must outlive the service) and listens on
    // config.server at once: an address or port it cannot listen on is an app::ConfigError
    // naming them. `assets` are the page's files (/index.html, /app.js, /style.css).
    DisplayService(const DisplayConfig& config, bus::Participant& participant, web::Assets assets,
                   DisplayCore::Clock now = nullptr);

    // Subscribes, serves, prints the page's URL on stdout, and runs until SIGINT or SIGTERM;
    // then disconnects the browsers, unsubscribes, and waits up to 0.5 s per topic for the
    // commands sent to be acknowledged. Returns 0.
    int run(app::ShutdownSignal& stop);

private:
    // A browser's message through the core; refusals logged (the first ten, then every 100th).
    std::string on_client_message(const std::string& client, const std::string& text);

    const DisplayConfig config_;
    bus::Participant& participant_;
    BusOutputs outputs_;
    web::Hub hub_;
    DisplayCore core_;
    std::unique_ptr<web::Server> server_;
};

}  // namespace pbi::display_service
