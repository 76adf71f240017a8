// ArbiterServiceConfig::load and configure(): every key read with its range, the error
// naming file, line, key and value; max_pending bounded by status_list_limit; a bad
// policy file or log level an app::ConfigError like every other configuration error.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "arbiter_service/config.hpp"

namespace pbi::arbiter_service {
namespace {

using ::testing::StartsWith;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

// A folder of its own, so that a path in a message can be written out by hand.
std::filesystem::path dir()
{
    const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / "arbiter_service_config";
    std::filesystem::create_directories(d);
    return d;
}

std::string write_file(const std::string& name, const std::string& text)
{
    const std::string path = (dir() / name).string();
    std::ofstream(path) << text;
    return path;
}

ArbiterServiceConfig load_file(const std::string& path)
{
    app::ConfigFile file(path);
    return ArbiterServiceConfig::load(file);
}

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
    const ArbiterServiceConfig c = load_file(write_file("all.yaml",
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
                                                        "robot_request_burst: 5\n"));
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
    const std::string range = write_file("range.yaml", "log_level: info\nheartbeat_period: 20\n");
    EXPECT_THAT([&] { load_file(range); },
                ThrowsMessage<app::ConfigError>(
                    StrEq(range + ":2: key 'heartbeat_period': value 20 is out of range [0.005, 10]")));
    const std::string typed = write_file("typed.yaml", "\n\nbatch_limit: many\n");
    EXPECT_THAT([&] { load_file(typed); },
                ThrowsMessage<app::ConfigError>(StrEq(typed + ":3: key 'batch_limit': expected an integer, got \"many\"")));
}

TEST(ArbiterServiceConfig, MaxPendingAboveTheStatusListLimitIsRefused)
{
    const std::string path = write_file("pending.yaml", "status_list_limit: 100\nmax_pending: 101\n");
    EXPECT_THAT([&] { load_file(path); },
                ThrowsMessage<app::ConfigError>(StrEq(path + ":2: key 'max_pending': value 101 is out of range [0, 100]")));
    EXPECT_EQ(load_file(write_file("pending_ok.yaml", "status_list_limit: 100\nmax_pending: 100\n")).overload.max_pending,
              100u);
}

TEST(ArbiterServiceConfig, AnUnknownKeyIsRefusedWithItsLine)
{
    const std::string path = write_file("unknown.yaml", "log_level: info\nheartbeat: 1\n");
    EXPECT_THAT([&] { load_file(path); },
                ThrowsMessage<app::ConfigError>(
                    StartsWith(path + ":2: unknown key 'heartbeat' (known: batch_limit, heartbeat_period,")));
}

TEST(ArbiterServiceConfigure, ABadPolicyFileOrLogLevelIsAConfigError)
{
    const std::string path = write_file("nopolicy.yaml", "policy: missing-policy.yaml\n");
    EXPECT_THAT([&] { configure(path, ""); },
                ThrowsMessage<app::ConfigError>(
                    StrEq((dir() / "missing-policy.yaml").string() + ": cannot read the arbitration policy file")));
    EXPECT_THAT([] { configure("", "loud"); },
                ThrowsMessage<app::ConfigError>(StrEq("log level 'loud': expected trace, debug, info, warn, error or off")));
}

}  // namespace
}  // namespace pbi::arbiter_service
