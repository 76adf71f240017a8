// ArbiterServiceConfig::load and configure(): every key read with its range, the error
// naming file, line, key and value; max_pending bounded by status_list_limit; a bad
// policy file or log level an app::ConfigError like every other configuration error.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "arbiter_service/config.hpp"
#include "config_text.hpp"
#include "temp_dir.hpp"

namespace pbi::arbiter_service {
namespace {

using ::testing::StartsWith;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

ArbiterServiceConfig load_file(const std::string& path)
{
    app::ConfigFile file(path);
    return ArbiterServiceConfig::load(file);
}
// The message load() throws for a file holding `text`, its path shown as FILE.
std::string load_error(const std::string& text) { return pbi::testing::config_error<app::ConfigError>(text, load_file); }

TEST(ArbiterServiceConfig, WithoutAFileEveryValueIsTheDefault)
{
    app::ConfigFile none;
    const ArbiterServiceConfig c = ArbiterServiceConfig::load(none);
    EXPECT_EQ(c.policy, "");
    EXPECT_EQ(c.log_level, "info");
    EXPECT_EQ(c.batch_limit, 256);
    EXPECT_EQ(c.arbiter.heartbeat_period, 0.2);
    EXPECT_EQ(c.arbiter.status_list_limit, 1000u);
    EXPECT_EQ(c.overload.max_pending, 256u);
    EXPECT_EQ(c.overload.stop_lane, 1024u);
    EXPECT_EQ(c.overload.request_lane, 2048u);
}

TEST(ArbiterServiceConfig, ReadsEveryKeyAndTheUrgentLaneSizesBothUrgentLanes)
{
    const ArbiterServiceConfig c = pbi::testing::from_config_text(
        "log_level: debug\n"
        "policy: p.yaml\n"
        "heartbeat_period: 0.5\n"
        "status_min_period: 0.25\n"
        "status_coalesce_above: 7\n"
        "status_list_limit: 50\n"
        "batch_limit: 9\n"
        "unknown_robot_limit: 3\n"
        "max_pending: 50\n"
        "inbox_requests: 11\n"
        "inbox_urgent: 12\n"
        "inbox_service: 13\n"
        "request_rate: 0\n"
        "request_burst: 2\n"
        "robot_request_rate: 4\n"
        "robot_request_burst: 5\n",
        load_file);
    EXPECT_EQ(c.log_level, "debug");
    EXPECT_EQ(c.policy, "p.yaml");
    EXPECT_EQ(c.arbiter.heartbeat_period, 0.5);
    EXPECT_EQ(c.arbiter.status_min_period, 0.25);
    EXPECT_EQ(c.arbiter.status_coalesce_above, 7u);
    EXPECT_EQ(c.arbiter.status_list_limit, 50u);
    EXPECT_EQ(c.batch_limit, 9);
    EXPECT_EQ(c.arbiter.unknown_robot_limit, 3u);
    EXPECT_EQ(c.overload.max_pending, 50u);
    EXPECT_EQ(c.overload.request_lane, 11u);
    EXPECT_EQ(c.overload.stop_lane, 12u);
    EXPECT_EQ(c.overload.outranking_lane, 12u);
    EXPECT_EQ(c.overload.service_lane, 13u);
    EXPECT_EQ(c.overload.request_rate, 0);
    EXPECT_EQ(c.overload.request_burst, 2);
    EXPECT_EQ(c.overload.robot_request_rate, 4);
    EXPECT_EQ(c.overload.robot_request_burst, 5);
}

TEST(ArbiterServiceConfig, ABadValueNamesTheFileTheLineTheKeyAndTheValue)
{
    EXPECT_EQ(load_error("log_level: info\nheartbeat_period: 20\n"),
              "FILE:2: key 'heartbeat_period': value 20 is out of range [0.005, 10]");
    EXPECT_EQ(load_error("\n\nbatch_limit: many\n"), "FILE:3: key 'batch_limit': expected an integer, got \"many\"");
}

TEST(ArbiterServiceConfig, MaxPendingAboveTheStatusListLimitIsRefused)
{
    EXPECT_EQ(load_error("status_list_limit: 100\nmax_pending: 101\n"),
              "FILE:2: key 'max_pending': value 101 is out of range [0, 100]");
    EXPECT_EQ(pbi::testing::from_config_text("status_list_limit: 100\nmax_pending: 100\n", load_file).overload.max_pending,
              100u);
}

TEST(ArbiterServiceConfig, AnUnknownKeyIsRefusedWithItsLine)
{
    EXPECT_THAT(load_error("log_level: info\nheartbeat: 1\n"),
                StartsWith("FILE:2: unknown key 'heartbeat' (known: batch_limit, heartbeat_period,"));
}

TEST(ArbiterServiceConfigure, ABadPolicyFileOrLogLevelIsAConfigError)
{
    // The policy's path is the config file's folder and the name in it.
    const pbi::testing::TempDir dir("arbiter-service-config");
    const std::string path = dir.write("nopolicy.yaml", "policy: missing-policy.yaml\n");
    EXPECT_THAT([&] { configure(path, ""); },
                ThrowsMessage<app::ConfigError>(
                    StrEq(dir.file("missing-policy.yaml") + ": cannot read the arbitration policy file")));
    EXPECT_THAT([] { configure("", "loud"); },
                ThrowsMessage<app::ConfigError>(StrEq("log level 'loud': expected trace, debug, info, warn, error or off")));
}

}  // namespace
}  // namespace pbi::arbiter_service
