// RobotServiceConfig::load and configure(): the service's keys with their ranges and the
// flags over them; a missing --config and an empty robot id refused as pbi-robot always
// refused them; the executor built from the same file, its kind among the known ones.
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot/executor.hpp"
#include "robot_service/config.hpp"
#include "stub_executor.hpp"

namespace pbi::robot_service {
namespace {

using ::testing::StartsWith;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

// A folder of its own, so that a path in a message can be written out by hand.
std::string write_file(const std::string& name, const std::string& text)
{
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "robot_service_config";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
}

// Kind "unit-stub": reads one key of its own, as every factory reads its keys from the file.
void register_stub()
{
    robot::register_executor("unit-stub", [](app::ConfigFile& file, const std::string&) {
        double x = 0;
        file.read("stub.x", x);
        return std::make_unique<testing::StubExecutor>();
    });
}

TEST(RobotServiceConfig, ReadsTheServiceKeysAndTheFlagsWin)
{
    app::ConfigFile file(write_file("keys.yaml",
                                    "robot_id: yellow\nkind: arm\nlog_level: warn\ncontrol_rate_hz: 100\n"
                                    "time_scale: 2\ndeadman_timeout: 0.5\nmap_period: 3\n"));
    const RobotServiceConfig c = RobotServiceConfig::load(file, {});
    EXPECT_EQ(c.node.robot_id, "yellow");
    EXPECT_EQ(c.kind, "arm");
    EXPECT_EQ(c.log_level, "warn");
    EXPECT_EQ(c.node.control_rate_hz, 100);
    EXPECT_EQ(c.node.time_scale, 2);
    EXPECT_EQ(c.node.deadman_timeout, 0.5);
    EXPECT_EQ(c.node.map_period, 3);

    const RobotServiceConfig o = RobotServiceConfig::load(file, {.robot_id = "green", .kind = "ros2", .log_level = "debug"});
    EXPECT_EQ(o.node.robot_id, "green");
    EXPECT_EQ(o.kind, "ros2");
    EXPECT_EQ(o.log_level, "debug");
    EXPECT_EQ(o.node.control_rate_hz, 100);
}

TEST(RobotServiceConfig, AValueOutOfRangeNamesTheFileTheLineAndTheKey)
{
    const std::string path = write_file("rate.yaml", "robot_id: cye\ncontrol_rate_hz: 10\n");
    EXPECT_THAT(
        [&] {
            app::ConfigFile f(path);
            RobotServiceConfig::load(f, {});
        },
        ThrowsMessage<app::ConfigError>(StrEq(path + ":2: key 'control_rate_hz': value 10 is out of range [20, 1000]")));
}

TEST(RobotServiceConfigure, WithoutAConfigFileItIsRefused)
{
    const auto refused = ThrowsMessage<app::ConfigError>(
        StrEq("pbi-robot needs --config FILE (deploy/robot.yaml names the world and the robot)"));
    EXPECT_THAT([] { configure("", {}); }, refused);
    EXPECT_THAT([] { configure("", {.robot_id = "cye", .kind = "arm", .log_level = "warn"}); }, refused);
}

TEST(RobotServiceConfigure, AnEmptyRobotIdIsRefusedWithItsLine)
{
    register_stub();
    const std::string path = write_file("empty_id.yaml", "kind: unit-stub\nrobot_id: \"\"\nstub:\n  x: 1\n");
    EXPECT_THAT([&] { configure(path, {}); },
                ThrowsMessage<app::ConfigError>(StrEq(path + ":2: key 'robot_id': the robot id must not be empty")));
}

TEST(RobotServiceConfigure, TheExecutorsKeysAreKnownOthersAreNot)
{
    register_stub();
    const std::string path = write_file("unknown.yaml", "kind: unit-stub\nstub:\n  x: 1\n  y: 2\n");
    EXPECT_THAT([&] { configure(path, {}); },
                ThrowsMessage<app::ConfigError>(StartsWith(path + ":4: unknown key 'stub.y' (known: ")));
}

TEST(RobotServiceConfigure, AnUnknownKindNamesTheKnownOnesRos2Among)
{
    register_stub();
    const std::string path = write_file("kind.yaml", "robot_id: cye\nkind: hovercraft\n");
    EXPECT_THAT([&] { configure(path, {}); },
                ThrowsMessage<app::ConfigError>(StrEq(
                    path + ":2: key 'kind': unknown executor kind \"hovercraft\"; known: arm, mobile-vacuum, ros2, unit-stub")));
}

}  // namespace
}  // namespace pbi::robot_service
