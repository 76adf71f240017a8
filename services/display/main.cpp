// pbi-display: the web GUI (thesis 3.4, 6.2, Figure 5). Serves the page from assets
// built into the binary, pushes live state to every browser over WebSocket, and sends
// what the browsers do back as topics with source "gui". Topics and browser messages:
// display.hpp; server: common/web. Prints its URL on start; runs until SIGINT/SIGTERM.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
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

// The access token: the file's first line, without surrounding blanks; at least 16
// characters (e.g. `openssl rand -hex 16 > token`).
std::string read_token(const std::string& where, const std::string& path)
{
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) {
        throw app::ConfigError(where + "cannot read the access token file '" + path + "'");
    }
    const auto b = line.find_first_not_of(" \t\r");
    const auto e = line.find_last_not_of(" \t\r");
    const std::string token = b == std::string::npos ? "" : line.substr(b, e - b + 1);
    if (token.size() < 16) {
        throw app::ConfigError(where + "the access token in '" + path + "' has " + std::to_string(token.size()) +
                               " characters; at least 16 are needed");
    }
    return token;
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
    cli.add_option("--address", address,
                   "address to listen on (overrides the config; default 127.0.0.1, 0.0.0.0 for every interface)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    ServiceConfig cfg;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        auto& d = cfg.display;
        auto& s = cfg.server;
        long text_limit = static_cast<long>(d.max_text), primitive_limit = static_cast<long>(d.max_primitives);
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
        std::string token_file;
        file.read("access_token_file", token_file);
        file.read("limits.max_text", text_limit, {.min = 1, .max = 10000});
        file.read("limits.max_primitives", primitive_limit, {.min = 1, .max = 100000});
        file.read("limits.max_coordinate", d.max_coordinate, {.min = 0.1, .max = 1e6});
        file.read("limits.max_velocity", d.max_velocity, {.min = 0.01, .max = 100});
        d.max_text = static_cast<std::size_t>(text_limit);
        d.max_primitives = static_cast<std::size_t>(primitive_limit);
        if (!token_file.empty()) {
            d.access_token = read_token(file.where("access_token_file"), token_file);
        }
        if (const char* env = std::getenv("PBI_DISPLAY_TOKEN"); env != nullptr && *env != 0) {
            d.access_token = env;
        }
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
                                                       const uint64_t before = core.refused();
                                                       std::string reply = core.on_client_message(client, text);
                                                       const uint64_t after = core.refused();
                                                       // The first refusals, then every 100th (a flood stays quiet).
                                                       if (after != before && (after <= 10 || after % 100 == 0)) {
                                                           spdlog::warn("refused client={} refused={} unauthorised={} reply={:.200}",
                                                                        client, after, core.refused_unauthorised(), reply);
                                                       }
                                                       return reply;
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
            spdlog::info("active url=http://{}:{}/ address={} partition={} control={}", shown, server->port(),
                         cfg.server.address, participant.config().partition,
                         cfg.display.access_token.empty() ? "anyone" : "token");
            if (!cfg.display.access_token.empty()) {
                std::cout << "pbi-display: control needs the access token: open http://" << shown << ":" << server->port()
                          << "/?token=<token>" << std::endl;
            }
            const int sig = stop.wait();
            spdlog::info("stopping signal={} clients={} refused={} unauthorised={}", sig, server->clients(), core.refused(),
                         core.refused_unauthorised());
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
