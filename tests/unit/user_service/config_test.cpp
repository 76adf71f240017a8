// UserConfig::load: the keys pbi-user reads, which scenario file it opens (the config's
// relative to the config file, --scenario's relative to the working directory), and its
// refusals as one line naming the file and line.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/config.hpp"
#include "temp_dir.hpp"
#include "thrown.hpp"
#include "user_service/config.hpp"

namespace pbi::user_service {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class UserConfigTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        fs::create_directories(root_ / "deploy");
        fs::create_directories(root_ / "work");
        fs::current_path(root_ / "work");
    }
    void TearDown() override { fs::current_path(cwd_); }
    static void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
    std::string refusal(const std::string& config, const std::string& scenario_override = "")
    {
        write(root_ / "deploy/user.yaml", config);
        return pbi::testing::thrown<app::ConfigError>(
            [&] { UserConfig::load((root_ / "deploy/user.yaml").string(), scenario_override); });
    }

    const pbi::testing::TempDir tmp_{"user-config"};
    const fs::path& root_ = tmp_.path();
    const fs::path cwd_ = fs::current_path();
};

TEST_F(UserConfigTest, ReadsEveryKeyAndParsesTheScenariosSteps)
{
    write(root_ / "deploy/s.yaml", "steps:\n  - say \"program one\"\n  - wait until idle timeout 5\n");
    write(root_ / "deploy/user.yaml",
          "user_id: ann\nuser_seed: 3\nrobot_id: green\nvoice: rms\nmicrophone: ann-mic\nnoise_rms: 12\n"
          "transmitter: [1, 2, 3, 0.5]\ntransmitter_error: [0, 0, 0.1]\nscenario: s.yaml\nlisten_timeout: 0\n"
          "log_level: debug\n");
    const UserConfig c = UserConfig::load((root_ / "deploy/user.yaml").string());
    EXPECT_EQ(c.user_id, "ann");
    EXPECT_EQ(c.user_seed, 3);
    EXPECT_EQ(c.robot_id, "green");
    EXPECT_EQ(c.voice, "rms");
    EXPECT_EQ(c.microphone, "ann-mic");
    EXPECT_DOUBLE_EQ(c.noise_rms, 12);
    EXPECT_EQ(c.transmitter, (std::vector<double>{1, 2, 3, 0.5}));
    EXPECT_EQ(c.transmitter_error, (std::vector<double>{0, 0, 0.1}));
    EXPECT_DOUBLE_EQ(c.listen_timeout, 0);
    EXPECT_EQ(c.log_level, "debug");
    ASSERT_EQ(c.steps.size(), 2u);
    EXPECT_EQ(c.steps[0].kind, user::ScenarioStep::Kind::kSay);
    EXPECT_EQ(c.steps[0].speech, "program one");
    EXPECT_EQ(c.steps[1].kind, user::ScenarioStep::Kind::kWait);
    EXPECT_DOUBLE_EQ(c.steps[1].condition.timeout, 5);
}

TEST_F(UserConfigTest, TheConfigsScenarioIsRelativeToTheConfigAndTheOverrideToTheWorkingDirectory)
{
    // The same name in both folders, with different steps: which one was read shows.
    write(root_ / "deploy/s.yaml", "steps:\n  - say \"from the config's folder\"\n");
    write(root_ / "work/s.yaml", "steps:\n  - say \"from the working directory\"\n");
    write(root_ / "deploy/user.yaml", "scenario: s.yaml\n");
    const std::string config = (root_ / "deploy/user.yaml").string();

    const UserConfig by_config = UserConfig::load(config);
    EXPECT_EQ(by_config.scenario, (root_ / "deploy/s.yaml").string());
    ASSERT_EQ(by_config.steps.size(), 1u);
    EXPECT_EQ(by_config.steps[0].speech, "from the config's folder");

    const UserConfig by_flag = UserConfig::load(config, "s.yaml");
    EXPECT_EQ(by_flag.scenario, "s.yaml");
    ASSERT_EQ(by_flag.steps.size(), 1u);
    EXPECT_EQ(by_flag.steps[0].speech, "from the working directory");

    // With --scenario the key may be left out; without, it is required.
    write(root_ / "deploy/user.yaml", "user_id: ann\n");
    EXPECT_EQ(UserConfig::load(config, "s.yaml").steps[0].speech, "from the working directory");
    EXPECT_EQ(refusal("user_id: ann\n"), config + ": key 'scenario' is required");
}

TEST_F(UserConfigTest, ABadKeyIsNamedWithItsFileAndLine)
{
    write(root_ / "deploy/s.yaml", "steps:\n  - say \"hello\"\n");
    const std::string config = (root_ / "deploy/user.yaml").string();
    EXPECT_EQ(refusal("scenario: s.yaml\nnoise_rms: -1\n"),
              config + ":2: key 'noise_rms': value -1 is out of range [0, 10000]");
    EXPECT_EQ(refusal("scenario: s.yaml\ntransmitter: [1, 2, 3]\n"),
              config + ":2: key 'transmitter': expected [x, y, z, yaw]");
    EXPECT_EQ(refusal("scenario: s.yaml\n\ntransmitter_error: [1, 2]\n"),
              config + ":3: key 'transmitter_error': expected [x, y, z]");
    EXPECT_THAT(refusal("scenario: s.yaml\nvoyce: slt\n"), HasSubstr(config + ":2: unknown key 'voyce'"));
    EXPECT_THAT(refusal("scenario: missing.yaml\n"), HasSubstr((root_ / "deploy/missing.yaml").string()));
}

TEST_F(UserConfigTest, AStepThatDoesNotParseIsNamedWithTheScenarioFileLineAndStep)
{
    write(root_ / "deploy/s.yaml", "# a scenario\nsteps:\n  - say \"hello\"\n  - wait until tomorrow\n");
    const std::string why = refusal("scenario: s.yaml\n");
    EXPECT_THAT(why, HasSubstr((root_ / "deploy/s.yaml").string() + ":3: key 'steps': "));
    EXPECT_THAT(why, HasSubstr("step 2"));
    EXPECT_THAT(why, HasSubstr("tomorrow"));
    write(root_ / "deploy/s.yaml", "steps:\n  - say \"hello\"\nstepz: []\n");
    EXPECT_THAT(refusal("scenario: s.yaml\n"),
                HasSubstr((root_ / "deploy/s.yaml").string() + ":3: unknown key 'stepz'"));
}

}  // namespace
}  // namespace pbi::user_service
