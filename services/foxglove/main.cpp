// pbi-foxglove: every PBI topic live in Foxglove (ws://localhost:8765 by default), with
// the robot, its path, the map, the pointing and the suggestion's ghost in 3D; a client
// holding the access token may send task requests (foxglove_service/service.hpp; the
// protocol: common/foxglove). Runs until SIGINT/SIGTERM.
#include <cstdint>
#include <cstdlib>

#include <CLI/CLI.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "foxglove_service/service.hpp"

int main(int argc, char** argv)
{
    using namespace pbi;
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-foxglove: PBI's topics over the Foxglove WebSocket protocol"};
    std::string config_path, log_level, address;
    long port = -1;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/foxglove.yaml); defaults without one");
    cli.add_option("--port", port, "port (overrides the config; default 8765, 0 picks a free one)")->check(CLI::Range(0, 65535));
    cli.add_option("--address", address, "address to listen on (overrides the config; default 127.0.0.1)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-foxglove", [&] {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        auto config = foxglove_service::FoxgloveConfig::load(file, std::getenv("PBI_FOXGLOVE_TOKEN"));
        if (port >= 0) config.server.port = static_cast<uint16_t>(port);
        if (!address.empty()) config.server.address = address;
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-foxglove", config.log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-foxglove"));
        foxglove_service::FoxgloveService service(config, participant);
        return service.run(stop);
    });
}
