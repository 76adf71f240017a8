#include "robot_service/config.hpp"

#include <exception>
#include <filesystem>

#include "app/log.hpp"
#include "robot_service/ros2_kind.hpp"

namespace pbi::robot_service {

RobotServiceConfig RobotServiceConfig::load(app::ConfigFile& file, const Overrides& overrides)
{
    RobotServiceConfig c;
    file.read("robot_id", c.node.robot_id);
    file.read("kind", c.kind);
    file.read("log_level", c.log_level);
    file.read("control_rate_hz", c.node.control_rate_hz, {.min = 20, .max = 1000});
    file.read("time_scale", c.node.time_scale, {.min = 0.01, .max = 1000});
    file.read("deadman_timeout", c.node.deadman_timeout, {.min = 0.01, .max = 3600});
    file.read("map_period", c.node.map_period, {.min = 0.01, .max = 3600});
    auto set = [](std::string& value, const std::string& flag) {
        if (!flag.empty()) {
            value = flag;
        }
    };
    set(c.node.robot_id, overrides.robot_id);
    set(c.kind, overrides.kind);
    set(c.log_level, overrides.log_level);
    return c;
}

RobotSetup configure(const std::string& config_path, const RobotServiceConfig::Overrides& overrides)
{
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        RobotSetup setup;
        setup.config = RobotServiceConfig::load(file, overrides);
        if (config_path.empty()) {
            throw app::ConfigError("pbi-robot needs --config FILE (deploy/robot.yaml names the world and the robot)");
        }
        register_ros2_kind(setup.config.node.robot_id);
        const std::string dir = std::filesystem::absolute(config_path).parent_path().string();
        setup.executor = robot::make_executor(setup.config.kind, file, dir);
        file.reject_unknown();
        if (setup.config.node.robot_id.empty()) {
            throw app::ConfigError(file.where("robot_id") + "the robot id must not be empty");
        }
        app::init_logging("pbi-robot", setup.config.log_level);
        return setup;
    } catch (const app::ConfigError&) {
        throw;
    } catch (const std::exception& e) {
        // Whatever else an executor's factory throws (a world file it cannot read):
        // configuring failed, and the message says where.
        throw app::ConfigError(e.what());
    }
}

}  // namespace pbi::robot_service
