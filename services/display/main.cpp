// pbi-display: the web GUI (thesis 3.4, 6.2, Figure 5). Serves the page from assets
// built into the binary, pushes live state to every browser over WebSocket, and sends
// what the browsers do back as topics with source "gui" (display_service/service.hpp;
// topics and browser messages: display_service/core.hpp; server: common/web). Prints
// its URL on start; runs until SIGINT/SIGTERM.
#include <cstdint>
#include <cstdlib>

#include <CLI/CLI.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "assets.hpp"
#include "bus/bus.hpp"
#include "display_service/service.hpp"

int main(int argc, char** argv)
{
    using namespace pbi;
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

    return app::run_service("pbi-display", [&] {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        auto config = display_service::DisplayConfig::load(file, std::getenv("PBI_DISPLAY_TOKEN"));
        if (port >= 0) config.server.port = static_cast<uint16_t>(port);
        if (!address.empty()) config.server.address = address;
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-display", config.log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-display"));
        display_service::DisplayService service(config, participant, display_assets());
        return service.run(stop);
    });
}
