// pbi-interpret: speech and gesture events become prioritized TaskRequests through the
// semantics database (thesis 5.2); the program library's one writer; intention
// recognition suggests the rest of a stored program (thesis 6). The service is
// interpret_service::InterpretService (services/interpret/include/interpret_service/).
#include <string>

#include <CLI/CLI.hpp>

#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "interpret_service/config.hpp"
#include "interpret_service/service.hpp"

using namespace pbi;

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-interpret: speech and gesture in, prioritized TaskRequests out (semantics database); "
                 "the program library's writer"};
    interpret_service::Flags flags;
    cli.add_option("--config", flags.config, "YAML config file (e.g. deploy/interpret.yaml); defaults without one");
    cli.add_option("--library", flags.library, "program library file (overrides the config)");
    cli.add_option("--log-level", flags.log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-interpret", [&] {
        const auto config = interpret_service::InterpretConfig::load(flags);
        app::init_logging("pbi-interpret", config.log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-interpret"));
        interpret_service::InterpretService service(config, participant);
        return service.run(stop);
    });
}
