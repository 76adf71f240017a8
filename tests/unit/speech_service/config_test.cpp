// SpeechConfig::load: the keys pbi-speech reads, where the grammar is found, the flags that
// override keys, and every refusal as one line naming the file, the line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/config.hpp"
#include "speech_service/config.hpp"
#include "temp_dir.hpp"
#include "thrown.hpp"

namespace pbi::speech_service {
namespace {

using ::testing::HasSubstr;

class SpeechConfigTest : public ::testing::Test {
protected:
    // The message load() throws for `text`, or testing::kNothingThrown.
    std::string refusal(const std::string& text, const SpeechFlags& flags = {})
    {
        const std::string path = dir_.write("speech.yaml", text);
        return pbi::testing::thrown<app::ConfigError>([&] { SpeechConfig::load(path, flags); });
    }

    const pbi::testing::TempDir dir_{"speech-config"};
};

TEST_F(SpeechConfigTest, ReadsEveryKeyAndFindsTheGrammarBesideTheConfig)
{
    const std::string path = dir_.write("speech.yaml",
                                        "grammar: speech/commands.gram\n"
                                        "extra_dictionary: speech/extra.dict\n"
                                        "model: /m\n"
                                        "confidence:\n  threshold: 0.6\n  weight_filler: -2\n"
                                        "vad:\n  hangover_s: 0.4\n  early_min_words: 3\n  early_parses: [stop, yes]\n"
                                        "  floor_window_s: 5\n"
                                        "input: topic\nformat: raw\nresample: false\nraw_rate: 44100\nrealtime: true\n"
                                        "source_id: desk\nwait_subscribers: 2\nwait_timeout: 5\nreconnect_s: 1.5\n"
                                        "log_level: warn\n");
    const SpeechConfig c = SpeechConfig::load(path);
    EXPECT_EQ(c.rec.grammar, dir_.file("speech/commands.gram"));
    EXPECT_EQ(c.rec.extra_dictionary, dir_.file("speech/extra.dict"));
    EXPECT_EQ(c.rec.model, "/m");  // model paths are taken as they are
    EXPECT_DOUBLE_EQ(c.rec.confidence_threshold, 0.6);
    EXPECT_DOUBLE_EQ(c.rec.weight_filler, -2);
    EXPECT_DOUBLE_EQ(c.vad.hangover_s, 0.4);
    EXPECT_EQ(c.vad.early_min_words, 3);
    EXPECT_EQ(c.vad.early_parses, (std::vector<std::string>{"stop", "yes"}));
    EXPECT_DOUBLE_EQ(c.vad.floor_window_s, 5);
    EXPECT_EQ(c.input, "topic");
    EXPECT_EQ(c.format, "raw");
    EXPECT_FALSE(c.resample);
    EXPECT_EQ(c.raw_rate, 44100);
    EXPECT_TRUE(c.realtime);
    EXPECT_EQ(c.source_id, "desk");
    EXPECT_EQ(c.wait_subscribers, 2);
    EXPECT_DOUBLE_EQ(c.wait_timeout, 5);
    EXPECT_DOUBLE_EQ(c.reconnect_s, 1.5);
    EXPECT_EQ(c.log_level, "warn");
    // What the file leaves out keeps its default.
    EXPECT_DOUBLE_EQ(c.vad.onset_s, speech::VadConfig().onset_s);
}

TEST_F(SpeechConfigTest, FlagsOverrideTheirKeys)
{
    const std::string path = dir_.write("speech.yaml", "grammar: /g.gram\ninput: topic\nformat: wav\nraw_rate: 8000\n");
    SpeechFlags flags;
    flags.input = "-";
    flags.format = "raw";
    flags.raw_rate = 48000;
    flags.realtime = true;
    flags.wait_subscribers = 0;
    flags.log_level = "debug";
    const SpeechConfig c = SpeechConfig::load(path, flags);
    EXPECT_EQ(c.input, "-");
    EXPECT_EQ(c.format, "raw");
    EXPECT_EQ(c.raw_rate, 48000);
    EXPECT_TRUE(c.realtime);
    EXPECT_EQ(c.wait_subscribers, 0);
    EXPECT_EQ(c.log_level, "debug");
    EXPECT_EQ(c.rec.grammar, "/g.gram");  // absolute: as written
}

TEST_F(SpeechConfigTest, ABadKeyIsNamedWithItsFileAndLine)
{
    const std::string path = dir_.file("speech.yaml");
    EXPECT_EQ(refusal("grammar: /g.gram\nvad:\n  onset_s: 5\n"),
              path + ":3: key 'vad.onset_s': value 5 is out of range [0.01, 1]");
    EXPECT_EQ(refusal("grammar: /g.gram\nconfidence:\n  threshold: 2\n"),
              path + ":3: key 'confidence.threshold': value 2 is out of range [0, 1]");
    EXPECT_THAT(refusal("grammar: /g.gram\nthreshhold: 0.5\n"), HasSubstr(path + ":2: unknown key 'threshhold'"));
    EXPECT_THAT(refusal("grammar: /g.gram\nwait_subscribers: many\n"),
                HasSubstr(path + ":2: key 'wait_subscribers': "));
    EXPECT_EQ(refusal("input: topic\n"), path + ": key 'grammar' is required");
    EXPECT_EQ(refusal("grammar: /g.gram\ninput: mic\n"),
              path + ":2: key 'input': 'mic': a live microphone is 'pulse[:DEVICE]' (PulseAudio source name) or "
                     "'alsa[:DEVICE]' (ALSA PCM)");
    EXPECT_EQ(refusal("grammar: /g.gram\ninput: " + dir_.file("missing.wav") + "\n"),
              "input '" + dir_.file("missing.wav") +
                  "': no such file (or '-', 'topic', 'pulse[:DEVICE]', 'alsa[:DEVICE]')");
    EXPECT_THAT(refusal("grammar: /g.gram\nformat: mp3\n"), HasSubstr("mp3"));
}

TEST_F(SpeechConfigTest, ARateFlagOutsideTheResamplersRangeIsRefused)
{
    SpeechFlags flags;
    flags.raw_rate = 7999;
    EXPECT_EQ(refusal("grammar: /g.gram\n", flags), "--rate 7999: outside 8000..192000 Hz");
    flags.raw_rate = 192000;
    EXPECT_EQ(refusal("grammar: /g.gram\n", flags), pbi::testing::kNothingThrown);
}

TEST_F(SpeechConfigTest, NoConfigFileIsRefusedSayingWhatToGive)
{
    EXPECT_EQ(pbi::testing::thrown<app::ConfigError>([] { SpeechConfig::load(""); }),
              "pbi-speech needs --config FILE (deploy/speech.yaml names the grammar)");
    EXPECT_THROW(SpeechConfig::load(dir_.file("absent.yaml")), app::ConfigError);
}

TEST_F(SpeechConfigTest, AGrammarThatIsNotThereIsAConfigErrorNamingIt)
{
    // The model files are there (any existing path passes that check), the grammar is not.
    const std::string d = dir_.path().string();
    const std::string path = dir_.write(
        "speech.yaml", "grammar: nowhere.gram\nmodel: " + d + "\ndictionary: " + d + "\nphone_lm: " + d + "\n");
    const SpeechConfig c = SpeechConfig::load(path);
    EXPECT_EQ(pbi::testing::thrown<app::ConfigError>([&] { load_recognizer(c); }),
              dir_.file("nowhere.gram") + ": grammar file does not exist");
}

// A parse in vad.early_parses that the grammar has no rule for would never end anything
// early: refused, naming the key, the value and the grammar's rules.
TEST_F(SpeechConfigTest, AnEarlyParseTheGrammarLacksIsRefusedNamingIt)
{
    const std::string deploy = std::string(PBI_SOURCE_DIR) + "/deploy/speech/";
    const std::string path = dir_.write("speech.yaml", "grammar: " + deploy + "commands.gram\nextra_dictionary: " + deploy +
                                                           "extra.dict\nvad:\n  early_parses: [stop, stpo]\n");
    const std::string why = pbi::testing::thrown<app::ConfigError>([&] { load_recognizer(SpeechConfig::load(path)); });
    EXPECT_THAT(why, HasSubstr("vad.early_parses: 'stpo' is no public rule of " + deploy + "commands.gram ("));
    EXPECT_THAT(why, HasSubstr("stop, "));
}

}  // namespace
}  // namespace pbi::speech_service
