// RobotServiceConfig::load and configure(): the service's keys with their ranges and the
// flags over them; a missing --config and an empty robot id refused as pbi-robot always
// refused them; the executor built from the same file, its kind among the known ones.
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot/executor.hpp"
#include "robot_service/config.hpp"
#include "stub_executor.hpp"
#include "config_text.hpp"

namespace pbi::robot_service {
namespace {

using ::testing::StartsWith;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

// Kind "unit-stub": reads one key of its own, as every factory reads its keys from the file.
void register_stub()
{
    robot::register_executor("unit-stub", [](app::ConfigFile& file, const std::string&) {
        double x = 0;
        file.read("stub.x", x);
        return std::make_unique<testing::StubExecutor>();
    });
}

// The message configure() throws for a file holding `text`, its path shown as FILE.
std::string configure_error(const std::string& text)
{
    return pbi::testing::config_error<app::ConfigError>(text, [](const std::string& path) { configure(path, {}); });
}

TEST(RobotServiceConfig, ReadsTheServiceKeysAndTheFlagsWin)
{
    app::ConfigFile file = pbi::testing::from_config_text(
        "robot_id: yellow\nkind: arm\nlog_level: warn\ncontrol_rate_hz: 100\ntime_scale: 2\ndeadman_timeout: 0.5\nmap_period: 3\n",
        [](const std::string& path) { return app::ConfigFile(path); });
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
    EXPECT_EQ(pbi::testing::config_error<app::ConfigError>("robot_id: cye\ncontrol_rate_hz: 10\n",
                                                           [](const std::string& path) {
                                                               app::ConfigFile f(path);
                                                               RobotServiceConfig::load(f, {});
                                                           }),
              "FILE:2: key 'control_rate_hz': value 10 is out of range [20, 1000]");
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
    EXPECT_EQ(configure_error("kind: unit-stub\nrobot_id: \"\"\nstub:\n  x: 1\n"),
              "FILE:2: key 'robot_id': the robot id must not be empty");
}

TEST(RobotServiceConfigure, TheExecutorsKeysAreKnownOthersAreNot)
{
    register_stub();
    EXPECT_THAT(configure_error("kind: unit-stub\nstub:\n  x: 1\n  y: 2\n"), StartsWith("FILE:4: unknown key 'stub.y' (known: "));
}

TEST(RobotServiceConfigure, AnUnknownKindNamesTheKnownOnesRos2Among)
{
    register_stub();
    EXPECT_EQ(configure_error("robot_id: cye\nkind: hovercraft\n"),
              "FILE:2: key 'kind': unknown executor kind \"hovercraft\"; known: arm, mobile-vacuum, ros2, unit-stub");
}

}  // namespace
}  // namespace pbi::robot_service
