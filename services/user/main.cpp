// pbi-user: a simulated person who performs a scenario (deploy/scenarios/*.yaml) with both
// gloves and a voice, watching the robot to know when to act
// (include/user_service/service.hpp says what it reads and writes).
// Prints DONE at the scenario's end and exits 0 (with --stay it rests on until a signal);
// 1 if a wait timed out,
// 2 on a bad configuration or scenario (one line naming file, line, step).
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "user_service/config.hpp"
#include "user_service/service.hpp"

using namespace pbi;

int main(int argc, char** argv)
{
    app::ShutdownSignal shutdown;
    CLI::App cli("pbi-user: a simulated person performing a scenario with gloves and voice", "pbi-user");
    std::string config_path, scenario, log_level;
    bool stay = false;
    cli.add_option("-c,--config", config_path, "Config file, e.g. deploy/user.yaml")->required();
    cli.add_option("--scenario", scenario, "Scenario file instead of the config's");
    cli.add_flag("--stay", stay, "At the scenario's end keep resting (and sending room noise) until a signal");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-user", [&] {
        auto config = user_service::UserConfig::load(config_path, scenario);
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-user", config.log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-user"));
        user_service::UserService service(config, participant, stay);
        return service.run(shutdown);
    });
}
