// pbi-robot: the executor of one robot (thesis 3.3, Table 6). Reads its config,
// builds the executor of the configured kind (the simulated Cye by default), and
// runs robot::RobotNode over the bus until SIGINT or SIGTERM. Topics, deadman and
// lifecycle: common/robot/include/robot/node.hpp. On every exit path the robot is
// braked (zero velocity) before the process ends.
#include <poll.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "bus_adapter.hpp"
#include "entry_gate.hpp"
#include "robot/executor.hpp"
#include "robot/node.hpp"

using namespace pbi;

namespace {

struct ServiceConfig {
    robot::NodeConfig node;
    std::string kind = "mobile-vacuum";  // executor kind, see robot::executor_kinds()
    std::string log_level = "info";
};

int64_t steady_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Publishes the executor's planned path when it changed since `revision`.
void publish_path(robot::RobotNode& node, robot_service::BusOutputs& outputs, uint64_t& revision)
{
    const robot::Executor& ex = node.executor();
    if (ex.path_revision() == revision) {
        return;
    }
    revision = ex.path_revision();
    const robot::PlannedPath planned = ex.planned_path();
    msg::RobotPath p;
    p.robot_id(node.config().robot_id);
    p.stamp(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    p.command_id(planned.command_id);
    std::vector<msg::Point3> points;
    for (const auto& w : planned.waypoints) {
        msg::Point3 q;
        q.x(w.x);
        q.y(w.y);
        points.push_back(q);
    }
    p.waypoints(std::move(points));
    outputs.path(p);
}

int run(app::ShutdownSignal& stop, robot::RobotNode& node, robot_service::Inbox& inbox, robot_service::BusOutputs& outputs)
{
    uint64_t path_revision = node.executor().path_revision();
    node.activate();
    spdlog::info("active robot_id={} kind={} time_scale={} deadman_s={}", node.config().robot_id, node.executor().kind(),
                 node.config().time_scale, node.config().deadman_timeout);
    const int64_t period = node.tick_period_wall_ns();
    int64_t next = steady_ns() + period;
    pollfd fds[2] = {{stop.fd(), POLLIN, 0}, {inbox.fd(), POLLIN, 0}};
    for (;;) {
        const int64_t wait = std::max<int64_t>(0, next - steady_ns());
        const timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
        if (::ppoll(fds, 2, &ts, nullptr) < 0 && errno != EINTR) {
            throw std::system_error(errno, std::generic_category(), "ppoll");
        }
        if (fds[0].revents & POLLIN) {
            return stop.wait_for(std::chrono::nanoseconds(0));
        }
        if (fds[1].revents & POLLIN) {
            for (auto& item : inbox.drain()) {
                if (auto* c = std::get_if<msg::PrimitiveCommand>(&item)) {
                    node.on_command(*c);
                } else if (auto* o = std::get_if<msg::SimObstacle>(&item)) {
                    if (const std::string what = node.on_obstacle(*o); !what.empty()) spdlog::info("{}", what);
                } else {
                    node.on_heartbeat(std::get<msg::ArbitrationStatus>(item));
                }
            }
        }
        const int64_t now = steady_ns();
        if (now - next > 50 * period) {
            spdlog::warn("control loop behind by {:.3f} s; skipping ahead", static_cast<double>(now - next) * 1e-9);
            next = now;
        }
        while (now >= next) {
            node.tick();
            next += period;
        }
        publish_path(node, outputs, path_revision);
    }
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-robot: the executor of one robot; runs its primitives from pbi/primitive/command"};
    std::string config_path, robot_id, kind, log_level;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/robot.yaml); defaults without one");
    cli.add_option("--robot-id", robot_id, "robot id, the DDS key of its samples (overrides the config's robot_id)");
    cli.add_option("--kind", kind,
                   "executor kind: mobile-vacuum, arm, ros2 (overrides the config's kind; its keys come from the same file)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    ServiceConfig cfg;
    std::unique_ptr<robot::Executor> executor;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        const std::string dir =
            config_path.empty() ? "." : std::filesystem::absolute(config_path).parent_path().string();
        file.read("robot_id", cfg.node.robot_id);
        file.read("kind", cfg.kind);
        if (!kind.empty()) {
            cfg.kind = kind;
        }
        file.read("log_level", cfg.log_level);
        file.read("control_rate_hz", cfg.node.control_rate_hz, {.min = 20, .max = 1000});
        file.read("time_scale", cfg.node.time_scale, {.min = 0.01, .max = 1000});
        file.read("deadman_timeout", cfg.node.deadman_timeout, {.min = 0.01, .max = 3600});
        file.read("map_period", cfg.node.map_period, {.min = 0.01, .max = 3600});
        if (config_path.empty()) {
            throw app::ConfigError("pbi-robot needs --config FILE (deploy/robot.yaml names the world and the robot)");
        }
        executor = robot::make_executor(cfg.kind, file, dir);
        file.reject_unknown();
        if (!robot_id.empty()) {
            cfg.node.robot_id = robot_id;
        }
        if (!log_level.empty()) {
            cfg.log_level = log_level;
        }
        if (cfg.node.robot_id.empty()) {
            throw app::ConfigError(file.where("robot_id") + "the robot id must not be empty");
        }
        app::init_logging("pbi-robot", cfg.log_level);
    } catch (const std::exception& e) {
        std::cerr << "pbi-robot: " << e.what() << '\n';
        return 2;
    }

    int code = 0;
    try {
        bus::Participant participant(bus::BusConfig::from_env("pbi-robot"));
        robot_service::BusOutputs outputs(participant);
        robot_service::Inbox inbox;
        const int64_t epoch =
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        robot::RobotNode node(cfg.node, std::move(executor), outputs, steady_ns, epoch);
        // The entry gate (entry_gate.hpp): a sample with a NaN or infinite field, or an
        // absurd value, is refused here, counted and logged, and never reaches the node. A
        // refused command for this robot is answered with PRIMITIVE_REJECTED naming the
        // field, so that its sender does not wait for it.
        app::Refusals refusals;
        auto refused = [&refusals](const auto& sample) {
            using T = std::decay_t<decltype(sample)>;
            return refusals.refuse(msg::TypeName<T>::value, robot_service::why_refused(sample));
        };
        const std::string self = cfg.node.robot_id;
        auto commands = participant.subscriber(
            bus::topics::kPrimitiveCommand, [&, self](const msg::PrimitiveCommand& c, const bus::SampleInfo& info) {
                if (!info.valid_data) {
                    return;
                }
                const std::optional<std::string> why = robot_service::why_refused(c);
                if (!refusals.refuse(msg::TypeName<msg::PrimitiveCommand>::value, why)) {
                    inbox.push(c);
                } else if (c.robot_id() == self) {
                    const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count();
                    outputs.status(robot_service::refusal_status(c, *why, now));
                }
            });
        auto heartbeats = participant.subscriber(bus::topics::kTaskStatus,
                                                 [&](const msg::ArbitrationStatus& s, const bus::SampleInfo& info) {
                                                     if (info.valid_data && !refused(s)) {
                                                         inbox.push(s);
                                                     }
                                                 });
        auto obstacles = participant.subscriber(bus::topics::kSimObstacle,
                                                [&](const msg::SimObstacle& o, const bus::SampleInfo& info) {
                                                    if (info.valid_data && !refused(o)) {
                                                        inbox.push(o);
                                                    }
                                                });
        try {
            const int sig = run(stop, node, inbox, outputs);
            node.deactivate("shutdown: pbi-robot received signal " + std::to_string(sig));
            spdlog::info("stopped signal={}", sig);
            if (refusals.total() > 0) {
                spdlog::warn("stopped refused={} (samples with a non-finite or absurd value)", refusals.total());
            }
        } catch (const std::exception& e) {
            node.deactivate(std::string("pbi-robot failed: ") + e.what());
            spdlog::error("failed reason=\"{}\"", e.what());
            code = 1;
        }
        outputs.flush(std::chrono::milliseconds(1000));
    } catch (const bus::ConfigError& e) {
        std::cerr << "pbi-robot: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbi-robot: " << e.what() << '\n';
        return 1;
    }
    return code;
}
