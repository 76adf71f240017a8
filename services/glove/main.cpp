// pbi-glove: publishes pbi/glove at 60 Hz per hand from a simulated user following a
// script, a recording, or a serial glove (glove_service/service.hpp).
#include <CLI/CLI.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "glove_service/service.hpp"

int main(int argc, char** argv)
{
    using namespace pbi;
    app::ShutdownSignal stop;
    CLI::App cli("pbi-glove: glove and wrist tracker samples on pbi/glove, 60 Hz per hand");
    std::string config_path, log_level;
    std::vector<std::string> steps;
    bool once = false;
    glove_service::StartWhen start;
    cli.add_option("--config", config_path, "YAML config (deploy/glove.yaml)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    cli.add_option("--step", steps, "A script step (repeatable), replacing the config's script");
    cli.add_flag("--once", once, "Play the script or recording once, then exit");
    cli.add_option("--wait-readers", start.readers, "Start once this many readers of pbi/glove are matched")
        ->check(CLI::Range(0, 100));
    cli.add_option("--wait-timeout", start.timeout, "Seconds to wait for them");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-glove", [&] {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        auto config = glove_service::GloveConfig::load(file);
        if (!steps.empty()) config.use_script(steps);
        if (once) config.repeat = false;
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-glove", config.log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-glove"));
        glove_service::GloveService service(config, file, participant, start);
        return service.run(stop);
    });
}
