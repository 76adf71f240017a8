// pbi-robot: the executor of one robot (thesis 3.3, Table 6). Reads its config, builds
// the executor of the configured kind (the simulated Cye by default), and runs
// robot::RobotNode over the bus until SIGINT or SIGTERM. The service:
// include/robot_service/service.hpp; topics, deadman and lifecycle:
// common/robot/include/robot/node.hpp. On every exit path the robot is braked (zero
// velocity) before the process ends.
#include <string>

#include <CLI/CLI.hpp>

#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "robot_service/config.hpp"
#include "robot_service/service.hpp"

using namespace pbi;

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-robot: the executor of one robot; runs its primitives from pbi/primitive/command"};
    std::string config_path;
    robot_service::RobotServiceConfig::Overrides flags;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/robot.yaml); defaults without one");
    cli.add_option("--robot-id", flags.robot_id,
                   "robot id, the DDS key of its samples (overrides the config's robot_id)");
    cli.add_option("--kind", flags.kind,
                   "executor kind: mobile-vacuum, arm, ros2 (overrides the config's kind; its keys come from the same file)");
    cli.add_option("--log-level", flags.log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-robot", [&] {
        robot_service::RobotSetup setup = robot_service::configure(config_path, flags);
        bus::Participant participant(bus::BusConfig::from_env("pbi-robot"));
        robot_service::RobotService service(setup.config, std::move(setup.executor), participant);
        return service.run(stop);
    });
}
