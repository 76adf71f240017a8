// pbi-display: the web GUI (thesis 3.4, 6.2, Figure 5). Serves the page from assets
// built into the binary, pushes live state to every browser over WebSocket, and sends
// what the browsers do back as topics with source "gui". Topics and browser messages:
// display.hpp; server: common/web. Prints its URL on start; runs until SIGINT/SIGTERM.
#include <unistd.h>

#include <chrono>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/shutdown.hpp"
#include "assets.hpp"
#include "bus/bus.hpp"
#include "bus_adapter.hpp"
#include "display.hpp"
#include "web/server.hpp"

using namespace pbi;

namespace {

struct ServiceConfig {
    display::DisplayConfig display;
    web::ServerConfig server;
    long event_history = 200;   // events kept for browsers that join late
    std::string log_level = "info";
};

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name()
{
    char buf[256] = {};
    return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string("localhost");
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-display: the web GUI for any number of browsers; live state over WebSocket, commands as topics"};
    std::string config_path, log_level, address;
    long port = -1;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/display.yaml); defaults without one");
    cli.add_option("--port", port, "HTTP port (overrides the config; 0 picks a free one)")->check(CLI::Range(0, 65535));
    cli.add_option("--address", address, "address to listen on (overrides the config)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    ServiceConfig cfg;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        auto& d = cfg.display;
        auto& s = cfg.server;
        long file_port = s.port, event_limit = static_cast<long>(s.event_limit), trail_length = static_cast<long>(d.trail_length);
        file.read("log_level", cfg.log_level);
        file.read("address", s.address);
        file.read("port", file_port, {.min = 0, .max = 65535});
        file.read("event_limit", event_limit, {.min = 1, .max = 100000});
        file.read("event_history", cfg.event_history, {.min = 0, .max = 100000});
        file.read("priority.high", d.priority_high);
        file.read("priority.medium", d.priority_medium);
        file.read("priority.low", d.priority_low);
        file.read("max_state_rate_hz", d.max_state_rate_hz, {.min = 0, .max = 1000});
        file.read("trail.spacing", d.trail_spacing, {.min = 0.001, .max = 10});
        file.read("trail.length", trail_length, {.min = 0, .max = 1000000});
        file.read("trail.period", d.trail_period, {.min = 0, .max = 60});
        file.read("max_move_duration", d.max_move_duration, {.min = 0.1, .max = 60});
        file.read("run_accepted", d.run_accepted);
        file.read("ghost.max_time", d.ghost.max_time, {.min = 1, .max = 3600});
        file.read("ghost.sample_period", d.ghost.sample_period, {.min = 0.02, .max = 10});
        file.read("ghost.occupied_above", d.ghost.occupied_above, {.min = 0.5, .max = 1});
        file.reject_unknown();
        s.port = static_cast<uint16_t>(port >= 0 ? port : file_port);
        s.event_limit = static_cast<std::size_t>(event_limit);
        d.trail_length = static_cast<std::size_t>(trail_length);
        if (!address.empty()) {
            s.address = address;
        }
        if (!log_level.empty()) {
            cfg.log_level = log_level;
        }
        if (d.priority_high <= d.priority_medium || d.priority_medium <= d.priority_low) {
            throw app::ConfigError(file.where("priority.medium") + "priorities must be high > medium > low, got " +
                                   std::to_string(d.priority_high) + " " + std::to_string(d.priority_medium) + " " +
                                   std::to_string(d.priority_low));
        }
        app::init_logging("pbi-display", cfg.log_level);
    } catch (const std::exception& e) {
        std::cerr << "pbi-display: " << e.what() << '\n';
        return 2;
    }

    try {
        const std::string instance = "pbi-display@" + host_name() + ":" + std::to_string(::getpid());
        bus::Participant participant(bus::BusConfig::from_env("pbi-display"));
        display_service::BusOutputs outputs(participant);
        web::Hub hub({.event_history = static_cast<std::size_t>(cfg.event_history)});
        display::DisplayCore core(cfg.display, hub, outputs, now_ns, instance);
        std::unique_ptr<web::Server> server;
        try {
            server = std::make_unique<web::Server>(cfg.server, hub, display_assets(),
                                                   [&core](const std::string& client, const std::string& text) {
                                                       return core.on_client_message(client, text);
                                                   });
        } catch (const std::system_error& e) {
            std::cerr << "pbi-display: " << e.what() << '\n';
            return 2;
        }
        {
            display_service::Worker worker, ghosts(64);
            display_service::BusInputs inputs(participant, core, worker, ghosts);
            server->start();
            const std::string shown = cfg.server.address == "0.0.0.0" || cfg.server.address == "::" ? "localhost" : cfg.server.address;
            std::cout << "pbi-display: open http://" << shown << ":" << server->port() << "/" << std::endl;
            spdlog::info("active url=http://{}:{}/ address={} partition={}", shown, server->port(), cfg.server.address,
                         participant.config().partition);
            const int sig = stop.wait();
            spdlog::info("stopping signal={} clients={}", sig, server->clients());
            server->stop();
        }
        outputs.flush(std::chrono::milliseconds(500));
    } catch (const bus::ConfigError& e) {
        std::cerr << "pbi-display: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbi-display: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
