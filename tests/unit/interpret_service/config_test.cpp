// InterpretConfig::load: every key pbi-interpret reads, its range and its message, the
// paths relative to the config's folder, the defaults, the flags over the file.
#include "interpret_service/config.hpp"

#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"

namespace pbi::interpret_service {
namespace {

namespace fs = std::filesystem;

class InterpretConfigTest : public ::testing::Test {
protected:
    void SetUp() override { ::setenv("XDG_DATA_HOME", (dir_ / "xdg").c_str(), 1); }
    // Writes `yaml` to interpret.yaml and loads it.
    InterpretConfig load(const std::string& yaml, Flags flags = {})
    {
        std::ofstream(file()) << yaml;
        flags.config = file();
        return InterpretConfig::load(flags);
    }
    // The one line a bad file gives.
    std::string error(const std::string& yaml, Flags flags = {})
    {
        try {
            load(yaml, flags);
        } catch (const app::ConfigError& e) {
            return e.what();
        }
        return "no error";
    }
    std::string file() const { return (dir_ / "interpret.yaml").string(); }
    pbi::testing::TempDir temp_{"interpret-config"};
    const fs::path dir_ = temp_.path();
};

TEST_F(InterpretConfigTest, WithoutAFileEveryDefaultAndTheShippedSemantics)
{
    const InterpretConfig c = InterpretConfig::load(Flags{});
    EXPECT_EQ(c.log_level, "info");
    EXPECT_EQ(fs::path(c.semantics), fs::path(PBI_SOURCE_DIR) / "deploy" / "semantics.xml");
    EXPECT_EQ(c.library, (dir_ / "xdg" / "pbi" / "programs.pb").string());
    EXPECT_EQ(c.seam.models_file, (dir_ / "xdg" / "pbi" / "programs.models.pb").string());
    EXPECT_DOUBLE_EQ(c.interpreter.binding_window, 1.5);
    EXPECT_DOUBLE_EQ(c.interpreter.gesture_latency, 0.6);
    EXPECT_DOUBLE_EQ(c.interpreter.history, 20);
    ASSERT_EQ(c.interpreter.robots.size(), 1u);
    EXPECT_EQ(c.interpreter.robots[0].id, "cye");
    EXPECT_EQ(c.interpreter.robots[0].names, (std::vector<std::string>{"cye"}));
    EXPECT_EQ(c.interpreter.address_words, (std::vector<std::string>{"yellow", "green", "black"}));
    EXPECT_DOUBLE_EQ(c.gestures.rate, 50);
    EXPECT_DOUBLE_EQ(c.gestures.burst, 100);
    EXPECT_EQ(c.gestures.lane, 1024u);
    EXPECT_TRUE(c.intention);
    EXPECT_DOUBLE_EQ(c.seam.monitor.min_confidence, 0.5);
    EXPECT_EQ(c.seam.monitor.min_steps, 10);
    EXPECT_DOUBLE_EQ(c.seam.monitor.min_posterior, 0.8);
    EXPECT_FALSE(c.seam.monitor.model.goal_arcs);
    EXPECT_EQ(c.seam.monitor.min_state, 1u);
    EXPECT_EQ(c.seam.priority, 3);
    EXPECT_DOUBLE_EQ(c.seam.jump, 1.0);
}

TEST_F(InterpretConfigTest, EveryKeyIsReadAndPathsStartAtTheConfigsFolder)
{
    const InterpretConfig c = load("log_level: warn\nsemantics: db/semantics.xml\nlibrary: lib/programs.pb\n"
                                   "binding_window: 2\ngesture_latency: 0.8\ngesture_history: 30\n"
                                   "gesture_rate: 5\ngesture_burst: 7\ninbox_gestures: 9\n"
                                   "robots: [cye, pal]\nnames:\n  cye: [cye, yellow]\naddress_words: [red]\n"
                                   "intention:\n  enable: false\n  models: m/models.pb\n  min_confidence: 0.7\n  min_posterior: 0.9\n"
                                   "  goal_arcs: true\n  min_steps: 4\n  min_state: 2\n  priority: 6\n  reset_jump: 0.5\n");
    EXPECT_EQ(c.log_level, "warn");
    EXPECT_EQ(c.semantics, (dir_ / "db" / "semantics.xml").string());
    EXPECT_EQ(c.library, (dir_ / "lib" / "programs.pb").string());
    EXPECT_EQ(c.seam.models_file, (dir_ / "m" / "models.pb").string());
    EXPECT_DOUBLE_EQ(c.interpreter.binding_window, 2);
    EXPECT_DOUBLE_EQ(c.interpreter.gesture_latency, 0.8);
    EXPECT_DOUBLE_EQ(c.interpreter.history, 30);
    EXPECT_DOUBLE_EQ(c.gestures.rate, 5);
    EXPECT_DOUBLE_EQ(c.gestures.burst, 7);
    EXPECT_EQ(c.gestures.lane, 9u);
    ASSERT_EQ(c.interpreter.robots.size(), 2u);
    EXPECT_EQ(c.interpreter.robots[0].names, (std::vector<std::string>{"cye", "yellow"}));
    EXPECT_EQ(c.interpreter.robots[1].id, "pal");
    EXPECT_EQ(c.interpreter.robots[1].names, (std::vector<std::string>{"pal"}));  // its id by default
    EXPECT_EQ(c.interpreter.address_words, (std::vector<std::string>{"red"}));
    EXPECT_FALSE(c.intention);
    EXPECT_DOUBLE_EQ(c.seam.monitor.min_confidence, 0.7);
    EXPECT_EQ(c.seam.monitor.min_steps, 4);
    EXPECT_DOUBLE_EQ(c.seam.monitor.min_posterior, 0.9);
    EXPECT_TRUE(c.seam.monitor.model.goal_arcs);
    EXPECT_EQ(c.seam.monitor.min_state, 2u);
    EXPECT_EQ(c.seam.priority, 6);
    EXPECT_DOUBLE_EQ(c.seam.jump, 0.5);
}

TEST_F(InterpretConfigTest, TheFlagsWinOverTheFileAndTheModelsFollowTheLibrary)
{
    Flags flags;
    flags.library = (dir_ / "other" / "mine.pb").string();
    flags.log_level = "debug";
    const InterpretConfig c = load("log_level: warn\nlibrary: programs.pb\n", flags);
    EXPECT_EQ(c.log_level, "debug");
    EXPECT_EQ(c.library, flags.library);
    EXPECT_EQ(c.seam.models_file, (dir_ / "other" / "mine.models.pb").string());
    EXPECT_EQ(load("library: programs.pb\n").seam.models_file, (dir_ / "programs.models.pb").string());
}

TEST_F(InterpretConfigTest, EachBadValueIsOneLineNamingTheFileLineAndKey)
{
    const std::string f = file();
    EXPECT_EQ(error("binding_window: 40\n"), f + ":1: key 'binding_window': value 40 is out of range [0, 30]");
    EXPECT_EQ(error("gesture_latency: -1\n"), f + ":1: key 'gesture_latency': value -1 is out of range [0, 10]");
    EXPECT_EQ(error("gesture_history: 0.5\n"), f + ":1: key 'gesture_history': value 0.5 is out of range [1, 3600]");
    EXPECT_EQ(error("gesture_rate: 2e6\n"), f + ":1: key 'gesture_rate': value 2e+06 is out of range [0, 1e+06]");
    EXPECT_EQ(error("gesture_burst: 0\n"), f + ":1: key 'gesture_burst': value 0 is out of range [1, 1e+06]");
    EXPECT_EQ(error("inbox_gestures: 0\n"), f + ":1: key 'inbox_gestures': value 0 is out of range [1, 1e+07]");
    EXPECT_EQ(error("log_level: info\nrobots: []\n"), f + ":2: key 'robots': at least one robot");
    EXPECT_EQ(error("intention:\n  min_confidence: 1.5\n"),
              f + ":2: key 'intention.min_confidence': value 1.5 is out of range [0, 1]");
    EXPECT_EQ(error("intention:\n  min_posterior: -0.1\n"),
              f + ":2: key 'intention.min_posterior': value -0.1 is out of range [0, 1]");
    EXPECT_EQ(error("intention:\n  min_steps: 0\n"), f + ":2: key 'intention.min_steps': value 0 is out of range [1, 10000]");
    EXPECT_EQ(error("intention:\n  min_state: 1001\n"),
              f + ":2: key 'intention.min_state': value 1001 is out of range [0, 1000]");
    EXPECT_EQ(error("intention:\n  priority: 101\n"), f + ":2: key 'intention.priority': value 101 is out of range [0, 100]");
    EXPECT_EQ(error("intention:\n  reset_jump: 0\n"), f + ":2: key 'intention.reset_jump': value 0 is out of range [0.01, inf]");
    // A key nobody reads (a name for a robot that is not configured, a typo).
    EXPECT_EQ(error("robots: [cye]\nnames:\n  pal: [pal]\n").rfind(f + ":3: unknown key 'names.pal'", 0), 0u);
    EXPECT_EQ(error("binding_windw: 2\n").rfind(f + ":1: unknown key 'binding_windw'", 0), 0u);
}

}  // namespace
}  // namespace pbi::interpret_service
