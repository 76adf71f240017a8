#include <functional>

#include <gtest/gtest.h>

#include "app/config.hpp"
#include "temp_dir.hpp"
#include "thrown.hpp"

namespace pbi::app {
namespace {

// The message of the ConfigError that `f` throws.
std::string error_of(const std::function<void()>& f) { return pbi::testing::thrown<ConfigError>(f); }

TEST(ConfigFile, ReadsTypedValuesAndNestedKeysKeepingDefaults)
{
    const pbi::testing::TempDir dir("app-config");
    ConfigFile f(dir.write("a.yaml", "robot_id: yellow\nmax_speed: 0.5\nplanner:\n  resolution: 0.05\n"
                                      "corners: [1, 2.5]\nvacuum: true\n"));
    std::string id = "x";
    double speed = 0, resolution = 0, absent = 7;
    std::vector<double> corners;
    bool vacuum = false;
    f.read("robot_id", id);
    f.read("max_speed", speed, {.min = 0, .max = 2});
    f.read("planner.resolution", resolution);
    f.read("corners", corners);
    f.read("vacuum", vacuum);
    f.read("absent", absent);
    EXPECT_NO_THROW(f.reject_unknown());
    EXPECT_EQ(id, "yellow");
    EXPECT_EQ(speed, 0.5);
    EXPECT_EQ(resolution, 0.05);
    EXPECT_EQ(corners, (std::vector<double>{1, 2.5}));
    EXPECT_TRUE(vacuum);
    EXPECT_EQ(absent, 7);
}

TEST(ConfigFile, ErrorsNameFileLineKeyAndValue)
{
    const pbi::testing::TempDir dir("app-config");
    const std::string path = dir.write("b.yaml", "robot_id: yellow\nmax_speed: fast\nrate: 900\nspeeed: 1\n");
    ConfigFile f(path);
    double speed = 0;
    int rate = 0;
    EXPECT_EQ(error_of([&] { f.read("max_speed", speed); }),
              path + ":2: key 'max_speed': expected a number, got \"fast\"");
    EXPECT_EQ(error_of([&] { f.read("rate", rate, {.min = 1, .max = 100}); }),
              path + ":3: key 'rate': value 900 is out of range [1, 100]");
    std::string id;
    f.read("robot_id", id);
    EXPECT_EQ(error_of([&] { f.reject_unknown(); }),
              path + ":4: unknown key 'speeed' (known: max_speed, rate, robot_id)");
    EXPECT_EQ(error_of([&] { f.require("world", id); }), path + ": key 'world' is required");
}

// Found by the config fuzz harness: a key that is itself a list or a map made
// reject_unknown throw yaml-cpp's conversion error, which no service catches.
TEST(ConfigFile, AKeyThatIsNotANameIsRefusedWithItsLine)
{
    const pbi::testing::TempDir dir("app-config");
    const std::string path = dir.write("c.yaml", "rate: 5\ntrail:\n  spacing: 1\n  ? [a, b]\n  : 2\n");
    ConfigFile f(path);
    int rate = 0;
    f.read("rate", rate);
    EXPECT_EQ(error_of([&] { f.reject_unknown(); }), path + ":4: a key must be a name, got a list under 'trail'");
    const std::string top = dir.write("d.yaml", "? {x: 1}\n: 2\n");
    EXPECT_EQ(error_of([&] { ConfigFile(top).reject_unknown(); }), top + ":1: a key must be a name, got a map");
}

TEST(ConfigFile, UnreadableOrMalformedFilesAreRefused)
{
    const pbi::testing::TempDir dir("app-config");
    EXPECT_EQ(error_of([] { ConfigFile("/nonexistent/x.yaml"); }), "/nonexistent/x.yaml: cannot read the config file");
    const std::string bad = dir.write("c.yaml", "a: 1\nb: [1, 2\n");
    EXPECT_EQ(error_of([&] { ConfigFile{bad}; }).rfind(bad + ":", 0), 0u);
    const std::string list = dir.write("d.yaml", "- 1\n- 2\n");
    EXPECT_EQ(error_of([&] { ConfigFile{list}; }), list + ":1: expected a map of settings, got a list");
}

}  // namespace
}  // namespace pbi::app
