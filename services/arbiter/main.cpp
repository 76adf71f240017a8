// pbi-arbiter: prioritized, preemptive task execution (thesis 5.3). Reads its config and
// the arbitration policy tree, then runs arbitration::Arbiter over the bus until SIGINT
// or SIGTERM. The service: include/arbiter_service/service.hpp; the arbiter's topics and
// behaviour: common/arbitration/include/arbitration/arbiter.hpp. On exit every robot with
// a primitive running gets a Stop.
#include <string>

#include <CLI/CLI.hpp>

#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "arbiter_service/config.hpp"
#include "arbiter_service/service.hpp"
#include "bus/bus.hpp"

using namespace pbi;

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-arbiter: prioritized, preemptive task execution; TaskRequest in, PrimitiveCommand out"};
    std::string config_path, log_level;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/arbiter.yaml); defaults without one");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-arbiter", [&] {
        arbiter_service::ArbiterSetup setup = arbiter_service::configure(config_path, log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-arbiter"));
        arbiter_service::ArbiterService service(setup.config, std::move(setup.policy), participant);
        return service.run(stop);
    });
}
