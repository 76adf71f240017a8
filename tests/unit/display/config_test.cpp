// pbi-display's configuration: every key, its range, the access token, the priorities.
#include <gtest/gtest.h>

#include <string>

#include "display_service/config.hpp"
#include "temp_dir.hpp"

namespace pbi::display_service {
namespace {

std::string load_error(const std::string& path, const char* env_token = nullptr)
{
    app::ConfigFile f(path);
    try {
        (void)DisplayConfig::load(f, env_token);
    } catch (const app::ConfigError& e) {
        return e.what();
    }
    return "no error";
}

TEST(DisplayConfig, NestedKeysReachTheCoreTheServerAndTheGhost)
{
    const testing::TempDir dir("display-config");
    app::ConfigFile f(dir.write("display_all.yaml",
                                 "address: 0.0.0.0\nport: 0\nevent_limit: 32\nevent_history: 7\nlog_level: warn\n"
                                 "priority:\n  high: 20\n  medium: 8\n  low: 1\nmax_state_rate_hz: 0\n"
                                 "trail:\n  spacing: 0.2\n  length: 10\n  period: 1\nmax_move_duration: 3\n"
                                 "run_accepted: true\nlimits:\n  max_text: 20\n  max_primitives: 5\n"
                                 "  max_coordinate: 50\n  max_velocity: 1\n"
                                 "ghost:\n  max_time: 30\n  sample_period: 0.5\n  occupied_above: 0.9\n"));
    const DisplayConfig c = DisplayConfig::load(f);
    EXPECT_EQ(c.server.address, "0.0.0.0");
    EXPECT_EQ(c.server.port, 0);
    EXPECT_EQ(c.server.event_limit, 32u);
    EXPECT_EQ(c.event_history, 7u);
    EXPECT_EQ(c.log_level, "warn");
    EXPECT_EQ(c.priority_high, 20);
    EXPECT_EQ(c.priority_medium, 8);
    EXPECT_EQ(c.priority_low, 1);
    EXPECT_EQ(c.max_state_rate_hz, 0);
    EXPECT_EQ(c.trail_spacing, 0.2);
    EXPECT_EQ(c.trail_length, 10u);
    EXPECT_EQ(c.trail_period, 1);
    EXPECT_EQ(c.max_move_duration, 3);
    EXPECT_TRUE(c.run_accepted);
    EXPECT_EQ(c.max_text, 20u);
    EXPECT_EQ(c.max_primitives, 5u);
    EXPECT_EQ(c.max_coordinate, 50);
    EXPECT_EQ(c.max_velocity, 1);
    EXPECT_EQ(c.ghost.max_time, 30);
    EXPECT_EQ(c.ghost.sample_period, 0.5);
    EXPECT_EQ(c.ghost.occupied_above, 0.9);
    EXPECT_TRUE(c.access_token.empty());
}

TEST(DisplayConfig, NoFileGivesTheDefaults)
{
    app::ConfigFile none;
    const DisplayConfig c = DisplayConfig::load(none);
    const DisplayConfig d;
    EXPECT_EQ(c.server.port, d.server.port);
    EXPECT_EQ(c.server.address, "127.0.0.1");
    EXPECT_EQ(c.event_history, 200u);
    EXPECT_EQ(c.priority_medium, 5);
}

TEST(DisplayConfig, ABadValueNamesFileLineAndKey)
{
    const testing::TempDir dir("display-config");
    const std::string path = dir.write("display_bad.yaml", "port: 8080\ntrail:\n  spacing: 0\n");
    EXPECT_EQ(load_error(path), path + ":3: key 'trail.spacing': value 0 is out of range [0.001, 10]");
    const std::string port = dir.write("display_port.yaml", "port: 70000\n");
    EXPECT_EQ(load_error(port), port + ":1: key 'port': value 70000 is out of range [0, 65535]");
    const std::string unknown = dir.write("display_unknown.yaml", "port: 8080\nprot: 1\n");
    EXPECT_EQ(load_error(unknown).rfind(unknown + ":2: unknown key 'prot'", 0), 0u) << load_error(unknown);
}

TEST(DisplayConfig, PrioritiesMustBeHighOverMediumOverLow)
{
    const testing::TempDir dir("display-config");
    const std::string path = dir.write("display_prio.yaml", "priority:\n  high: 5\n  medium: 5\n");
    EXPECT_EQ(load_error(path), path + ":3: key 'priority.medium': priorities must be high > medium > low, got 5 5 3");
}

TEST(DisplayConfig, TheAccessTokenIsTheFilesFirstLineOrTheEnvironments)
{
    const testing::TempDir dir("display-config");
    const std::string token = dir.write("display.token", "  0123456789abcdef0123\t\nsecond line\n");
    app::ConfigFile f(dir.write("display_token.yaml", "access_token_file: " + token + "\n"));
    EXPECT_EQ(DisplayConfig::load(f).access_token, "0123456789abcdef0123");
    app::ConfigFile g(dir.write("display_token2.yaml", "access_token_file: " + token + "\n"));
    EXPECT_EQ(DisplayConfig::load(g, "from-the-environment").access_token, "from-the-environment");
    app::ConfigFile h(dir.write("display_token3.yaml", "port: 1\n"));
    EXPECT_EQ(DisplayConfig::load(h, "").access_token, "") << "an empty variable is no token";
}

TEST(DisplayConfig, AShortOrMissingTokenFileIsRefusedWithTheKey)
{
    const testing::TempDir dir("display-config");
    const std::string short_token = dir.write("display_short.token", "abc\n");
    const std::string path = dir.write("display_short.yaml", "port: 1\naccess_token_file: " + short_token + "\n");
    EXPECT_EQ(load_error(path), path + ":2: key 'access_token_file': the access token in '" + short_token +
                                    "' has 3 characters; at least 16 are needed");
    const std::string missing = dir.write("display_missing.yaml", "access_token_file: /nonexistent/token\n");
    EXPECT_EQ(load_error(missing),
              missing + ":1: key 'access_token_file': cannot read the access token file '/nonexistent/token'");
}

}  // namespace
}  // namespace pbi::display_service
