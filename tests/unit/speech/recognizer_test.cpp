// Recognizer: the grammar of deploy/speech, words with frame times, the phone-loop
// confidence, rejection, parse, and the configuration errors (named words, files, lines).
#include "speech/recognizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include <pocketsphinx.h>

#include "speech/audio.hpp"
#include "synth.hpp"

namespace pbi::speech {
namespace {

const std::string kDeploy = std::string(PBI_SOURCE_DIR) + "/deploy/speech/";
const std::string kGoForward = "/usr/share/pocketsphinx/test/data/goforward.raw";

RecognizerConfig deploy_config()
{
    RecognizerConfig c;
    c.grammar = kDeploy + "commands.gram";
    c.extra_dictionary = kDeploy + "extra.dict";
    return c;
}

// A recognizer of each test's own: its live cepstral means adapt to everything it decodes
// (recognizer.hpp), so one shared by the tests would make each result depend on the tests
// that ran before it.
class RecognizerTest : public ::testing::Test {
protected:
    void SetUp() override { rec_ = std::make_unique<Recognizer>(deploy_config()); }
    std::unique_ptr<Recognizer> rec_;
};

std::string write_temp(const std::string& name, const std::string& text)
{
    const auto path = (testing::scratch_dir() / name).string();
    std::ofstream(path) << text;
    return path;
}

std::string error_of(const RecognizerConfig& c)
{
    try {
        Recognizer r(c);
    } catch (const SpeechError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST_F(RecognizerTest, GoForwardRecordingGivesGoForwardWithTimesInsideTheSpeech)
{
    const auto audio = read_audio_file(kGoForward, AudioFormat::kRaw);
    const auto d = rec_->decode(audio);
    // "go forward ten meters": the grammar has no "ten meters", so the best command
    // path is "go forward" (then silence/filler over the rest).
    EXPECT_EQ(d.text, "go forward");
    EXPECT_EQ(d.parse, "move_direction");
    EXPECT_TRUE(d.accepted) << "confidence " << d.confidence << " d " << d.score_per_frame;
    ASSERT_EQ(d.words.size(), 2u);
    // Independent check: the speech starts where the signal first gets loud.
    const auto [loud_start, loud_end] = testing::loud_span(audio, 50.0);
    EXPECT_GE(d.words[0].start_sample, static_cast<int64_t>(loud_start) - 1600);
    EXPECT_LE(d.words[0].start_sample, static_cast<int64_t>(loud_start) + 1600);
    EXPECT_EQ(d.words[0].end_sample, d.words[1].start_sample);
    EXPECT_LT(d.words[0].start_sample, d.words[0].end_sample);
    EXPECT_LT(d.words[1].end_sample, static_cast<int64_t>(loud_end));  // "ten meters" follows
    // The front end makes a frame per 160 samples, less a few at the edges (25.6 ms window).
    EXPECT_NEAR(d.frames, static_cast<int>(audio.size() / kSamplesPerFrame), 4);
}

TEST_F(RecognizerTest, LaterDecodesHaveTimesFromTheirOwnStart)
{
    // PocketSphinx numbers frames across utterances with an offset that is not their
    // frame count (3 frames a time for this file); the times must not drift. Live CMN
    // still adapts between decodes, so they may differ by a frame or two, not by 3 per decode.
    const auto audio = read_audio_file(kGoForward, AudioFormat::kRaw);
    rec_->decode(audio);
    const auto b = rec_->decode(audio);
    const auto c = rec_->decode(audio);
    const auto d = rec_->decode(audio);
    ASSERT_EQ(b.words.size(), d.words.size());
    for (size_t i = 0; i < b.words.size(); ++i) {
        // The drift would be 6 frames from b to d.
        EXPECT_NEAR(b.words[i].start_sample, d.words[i].start_sample, 320);
        EXPECT_NEAR(b.words[i].end_sample, d.words[i].end_sample, 320);
        EXPECT_NEAR(c.words[i].end_sample, d.words[i].end_sample, 320);
    }
}

TEST_F(RecognizerTest, SynthesizedCommandsAreRecognizedAndAccepted)
{
    struct Case {
        std::string text, voice, parse;
    };
    const std::vector<Case> cases = {
        {"yellow robot go there", "slt", "goto_deictic"},
        {"program one", "rms", "program"},
        {"execute program two", "awb", "execute_program"},
        {"vacuum off", "kal16", "vacuum"},
    };
    for (const auto& c : cases) {
        const auto d = rec_->decode(testing::synthesize(c.text, c.voice));
        EXPECT_EQ(d.text, c.text) << c.voice;
        EXPECT_EQ(d.parse, c.parse) << c.text;
        EXPECT_TRUE(d.accepted) << c.text << " confidence " << d.confidence << " d " << d.score_per_frame;
        EXPECT_GT(d.confidence, 0.9) << c.text;
    }
}

TEST_F(RecognizerTest, SpeechOutsideTheGrammarIsRejected)
{
    for (const std::string text : {"the weather is nice today", "i would like a cup of coffee"}) {
        const auto d = rec_->decode(testing::synthesize(text, "slt"));
        // The grammar search always returns some command...
        EXPECT_FALSE(d.words.empty()) << text;
        // ...but the phone loop explains the audio (and some word) better, so it is not accepted.
        EXPECT_FALSE(d.accepted) << text << " heard as '" << d.text << "' confidence " << d.confidence;
        EXPECT_LT(d.confidence, rec_->config().confidence_threshold) << text;
        EXPECT_LT(d.features.min_word, -3.0) << text << ": some word forced onto speech it does not fit";
    }
}

TEST_F(RecognizerTest, AWordReplacedByOtherSpeechOrNoiseGetsTheLowestWordConfidence)
{
    // "execute program seven" built word by word; then the same with "seven" replaced by
    // "window" and by white noise of the word's length and level. The grammar needs a
    // number there, so with "window" it forces one onto the replaced span ("one"); that
    // word must score below every word decoded inside the clean spans, which stay
    // confident. Noise may instead leave the grammar no complete path (no words): then
    // no word claims the span, which is right too; a word that does must score lowest.
    std::vector<int16_t> clean;
    testing::append_silence(clean, 0.3);
    const auto spans = testing::append_words(clean, {"execute", "program", "seven"}, "slt");
    testing::append_silence(clean, 0.3);
    const auto& hole = spans[2];
    std::vector<int16_t> other = testing::synthesize("window", "slt");
    const auto [oa, ob] = testing::loud_span(other);
    std::vector<int16_t> by_word = clean, by_noise = clean;
    double power = 0;
    for (size_t i = hole.start; i < hole.end; ++i) {
        power += static_cast<double>(clean[i]) * clean[i];
        by_word[i] = oa + (i - hole.start) < ob ? other[oa + (i - hole.start)] : 0;
    }
    const double rms = std::sqrt(power / static_cast<double>(hole.end - hole.start));
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0, rms);
    for (size_t i = hole.start; i < hole.end; ++i) {
        by_noise[i] = static_cast<int16_t>(std::clamp(std::lround(g(rng)), -32768L, 32767L));
    }
    const auto d = rec_->decode(clean);
    ASSERT_EQ(d.text, "execute program seven");
    for (const auto& w : d.words) {
        EXPECT_GT(w.confidence, 0.5) << w.text << " score " << w.score_per_frame;
    }
    for (const auto* audio : {&by_word, &by_noise}) {
        const auto r = rec_->decode(*audio);
        double in_hole = 1.0, elsewhere = 1.0;
        std::string report;
        for (const auto& w : r.words) {
            const auto mid = static_cast<size_t>((w.start_sample + w.end_sample) / 2);
            const bool hit = mid >= hole.start && mid < hole.end;
            (hit ? in_hole : elsewhere) = std::min(hit ? in_hole : elsewhere, w.confidence);
            report += w.text + (hit ? "*" : "") + ":" + std::to_string(w.confidence) + " ";
        }
        if (audio == &by_word || in_hole < 1.0) {
            EXPECT_LT(in_hole, elsewhere - 0.03) << (audio == &by_word ? "window: " : "noise: ") << report;
        }
        EXPECT_FALSE(r.accepted && in_hole > 0.99) << report;
    }
}

TEST_F(RecognizerTest, A44kHzFileDecodesLikeIts16kHzOriginal)
{
    // sox (not our resampler) makes the 44.1 kHz WAV from a 16 kHz command; reading it
    // resamples back to 16 kHz.
    std::vector<int16_t> command;
    testing::append_silence(command, 0.3);
    const auto spans = testing::append_words(command, {"yellow", "robot", "go", "there"}, "slt");
    testing::append_silence(command, 0.3);
    // A room's noise floor instead of digital silence, which the resampler's dither would
    // turn into something else.
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 30);
    for (auto& v : command) {
        v = static_cast<int16_t>(std::clamp(std::lround(v + noise(rng)), -32768L, 32767L));
    }
    const auto raw = (testing::scratch_dir() / "command16.raw").string();
    const auto wav = (testing::scratch_dir() / "command44.wav").string();
    testing::write_raw(raw, command);
    const std::string cmd = "sox -t raw -r 16000 -e signed-integer -b 16 -c 1 " + raw + " -r 44100 " + wav;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const auto original = rec_->decode(command);
    EXPECT_EQ(original.text, "yellow robot go there");
    const auto audio = read_audio_file(wav);
    std::filesystem::remove(wav);
    std::filesystem::remove(raw);
    const auto resampled = rec_->decode(audio);
    EXPECT_EQ(resampled.text, original.text);
    EXPECT_EQ(resampled.accepted, original.accepted);
    ASSERT_EQ(resampled.words.size(), original.words.size());
    for (size_t i = 0; i < original.words.size(); ++i) {
        // Inside its true word span; a boundary next to the 75 ms gap between words may
        // take the gap or leave it (in either decode), so edges agree to a gap and 2 frames.
        const auto mid = static_cast<size_t>((resampled.words[i].start_sample + resampled.words[i].end_sample) / 2);
        EXPECT_GT(mid, spans[i].start) << spans[i].word;
        EXPECT_LT(mid, spans[i].end) << spans[i].word;
        EXPECT_NEAR(resampled.words[i].start_sample, original.words[i].start_sample, 1200 + 2 * kSamplesPerFrame);
        EXPECT_NEAR(resampled.words[i].end_sample, original.words[i].end_sample, 1200 + 2 * kSamplesPerFrame);
    }
    // Compared as log odds: each of the three 75 ms gaps may be taken as filler or as part
    // of a word (filler_excess 0.16 against 0.04 once), which under the fitted weight moves
    // the log odds by up to about 0.6, and d moves with it.
    const auto logit = [](double p) { return std::log(p / (1 - p)); };
    EXPECT_NEAR(logit(resampled.confidence), logit(original.confidence), 1.0)
        << resampled.confidence << " against " << original.confidence;
}

TEST_F(RecognizerTest, SilenceGivesNoAcceptedWords)
{
    const auto d = rec_->decode(std::vector<int16_t>(16000, 0));
    EXPECT_FALSE(d.accepted) << d.text;
}

TEST_F(RecognizerTest, ParseNamesTheFirstPublicRuleThatAcceptsTheWords)
{
    const std::vector<std::pair<std::string, std::vector<std::string>>> table = {
        {"stop", {"stop"}},
        {"stop", {"green", "robot", "stop"}},
        {"goto_deictic", {"go", "there"}},
        {"goto_deictic", {"yellow", "robot", "go", "there"}},
        {"goto_deictic", {"cye", "move", "to", "that"}},
        {"move_deictic", {"go", "this", "way"}},
        {"move_direction", {"move", "backward"}},
        {"move", {"go"}},
        {"go_home", {"robot", "go", "home"}},
        {"vacuum", {"vacuum", "on"}},
        {"turn", {"turn"}},
        {"turn", {"turn", "left"}},
        {"cover_area", {"cover", "area"}},
        {"cover_area", {"sweep", "this", "area"}},
        {"program", {"program", "one"}},
        {"complete", {"complete"}},
        {"complete", {"complete", "program", "ten"}},
        {"execute_program", {"execute", "program", "three"}},
        {"accept", {"yes"}},
        {"decline", {"decline"}},
        {"", {"program"}},
        {"", {"go", "there", "stop"}},
        {"", {"turn", "forward"}},
        {"", {"weather"}},
        {"", {}},
    };
    for (const auto& [rule, words] : table) {
        std::string joined;
        for (const auto& w : words) {
            joined += w + " ";
        }
        EXPECT_EQ(rec_->parse(words), rule) << joined;
    }
}

TEST_F(RecognizerTest, RulesInFileOrderAndVocabularyCoverTable4)
{
    const std::vector<std::string> expected = {"command", "stop", "goto_deictic", "move_deictic", "move_direction",
                                               "move", "go_home", "vacuum", "turn", "cover_area", "program",
                                               "complete", "execute_program", "accept", "decline"};
    EXPECT_EQ(rec_->rules(), expected);
    const auto& v = rec_->vocabulary();
    for (const std::string w : {"go", "move", "goto", "stop", "turn", "forward", "backward", "right", "left", "sweep",
                                "vacuum", "on", "off", "this", "that", "there", "yellow", "green", "black", "one",
                                "two", "three", "ten", "robot", "cye", "program", "execute", "complete", "yes",
                                "no", "accept", "decline"}) {
        EXPECT_TRUE(std::find(v.begin(), v.end(), w) != v.end()) << w;
    }
}

TEST_F(RecognizerTest, ConfidenceIsTheConfiguredLogistic)
{
    const auto& c = rec_->config();
    EXPECT_DOUBLE_EQ(rec_->confidence_of(c.confidence_offset), 0.5);
    // 1 / (1 + e^-1) = 0.7310585786
    EXPECT_NEAR(rec_->confidence_of(c.confidence_offset + c.confidence_scale), 0.7310585786, 1e-9);
    EXPECT_NEAR(rec_->confidence_of(c.confidence_offset - c.confidence_scale), 1 - 0.7310585786, 1e-9);
}

// topn reaches both decoders: scoring 4 Gaussians per mixture instead of 8 changes the
// grammar path's score and the phone loop's (d compares them, so both must use the same).
TEST(RecognizerConfigTest, TopnChangesTheScoresOfBothDecoders)
{
    const auto audio = read_audio_file(kGoForward, AudioFormat::kRaw);
    RecognizerConfig c = deploy_config();
    c.topn = 8;
    const auto eight = Recognizer(c).decode(audio);
    c.topn = 4;
    const auto four = Recognizer(c).decode(audio);
    EXPECT_EQ(eight.text, "go forward");
    EXPECT_EQ(four.text, "go forward");
    EXPECT_NE(eight.grammar_score, four.grammar_score);
    EXPECT_NE(eight.phone_score, four.phone_score);
}

TEST(RecognizerConfidenceTest, FullModelIsTheLogisticOfTheWeightedFeatures)
{
    // By hand: z = (0.5 - 0) / 1 + 1 * -1 + 2 * 0.25 + 3 * 0.1 + 4 * (1.5 - 1) = 2.3;
    // 1 / (1 + e^-2.3) = 0.908877. Word: (-2 - -3) / 0.5 = 2 -> 0.880797.
    RecognizerConfig c = deploy_config();
    c.confidence_offset = 0;
    c.confidence_scale = 1;
    c.weight_min_word = 1;
    c.weight_word_mean = 2;
    c.weight_filler = 3;
    c.weight_phones = 4;
    c.word_offset = -3;
    c.word_scale = 0.5;
    Recognizer r(c);
    Features f;
    f.score_per_frame = 0.5;
    f.min_word = -1;
    f.word_mean = 0.25;
    f.filler_excess = 0.1;
    f.phone_ratio = 1.5;
    EXPECT_NEAR(r.confidence_of(f), 0.908877, 1e-6);
    EXPECT_NEAR(r.word_confidence_of(-2), 0.880797, 1e-6);
}

TEST(RecognizerConfigTest, WordsMissingFromTheDictionaryAreNamed)
{
    RecognizerConfig c;
    c.grammar = write_temp("missing.gram", "#JSGF V1.0;\ngrammar t;\npublic <command> = go zorblax | frobnicate there;\n");
    const std::string e = error_of(c);
    EXPECT_NE(e.find("missing.gram: words missing from the dictionary"), std::string::npos) << e;
    EXPECT_NE(e.find("'zorblax'"), std::string::npos) << e;
    EXPECT_NE(e.find("'frobnicate'"), std::string::npos) << e;
    EXPECT_EQ(e.find("'go'"), std::string::npos) << e;
}

TEST(RecognizerConfigTest, CyeNeedsTheExtraDictionary)
{
    RecognizerConfig c = deploy_config();
    c.extra_dictionary.clear();
    const std::string e = error_of(c);
    EXPECT_NE(e.find("words missing from the dictionary: 'cye'"), std::string::npos) << e;
}

TEST(RecognizerConfigTest, BadFilesAreNamed)
{
    RecognizerConfig c = deploy_config();
    c.grammar = "/nonexistent/commands.gram";
    EXPECT_EQ(error_of(c), "/nonexistent/commands.gram: grammar file does not exist");

    c = deploy_config();
    c.grammar = write_temp("broken.gram", "#JSGF V1.0;\ngrammar t;\npublic <command> = go ( there ;\n");
    EXPECT_NE(error_of(c).find("broken.gram: not a valid JSGF grammar"), std::string::npos) << error_of(c);

    c = deploy_config();
    c.top_rule = "commands";
    EXPECT_NE(error_of(c).find("no public rule <commands> (top_rule)"), std::string::npos) << error_of(c);

    c = deploy_config();
    c.extra_dictionary = write_temp("bad.dict", "; comment\ncye S AY\nrobbo\n");
    EXPECT_NE(error_of(c).find("bad.dict:3: word 'robbo' has no phones"), std::string::npos) << error_of(c);

    c = deploy_config();
    c.model = "/nonexistent/en-us";
    EXPECT_NE(error_of(c).find("acoustic model '/nonexistent/en-us' does not exist"), std::string::npos);
}

// Whether PocketSphinx's own keyphrase search, at `threshold` (p(phrase) / p(phone loop)),
// detects `phrase` in `audio`: the judge of the Recognizer's keyphrase score.
bool pocketsphinx_spots(const std::string& phrase, double threshold, const std::vector<int16_t>& audio)
{
    char t[32];
    std::snprintf(t, sizeof t, "%g", threshold);
    const RecognizerConfig c;
    cmd_ln_t* cfg = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", c.model.c_str(), "-dict", c.dictionary.c_str(),
                                "-keyphrase", phrase.c_str(), "-kws_threshold", t, "-topn", "8", "-remove_silence",
                                "no", "-logfn", "/dev/null", nullptr);
    ps_decoder_t* ps = ps_init(cfg);
    cmd_ln_free_r(cfg);
    if (ps == nullptr) throw std::runtime_error("ps_init failed");
    // Twice, as the Recognizer decodes its first utterance (the second time with the
    // cepstral means the first taught).
    bool spotted = false;
    for (int pass = 0; pass < 2; ++pass) {
        ps_start_utt(ps);
        ps_process_raw(ps, audio.data(), audio.size(), FALSE, TRUE);
        ps_end_utt(ps);
        int32 score = 0;
        const char* hyp = ps_get_hyp(ps, &score);
        spotted = hyp != nullptr && std::string(hyp).find(phrase) != std::string::npos;
    }
    ps_free(ps);
    return spotted;
}

// The keyphrase score is log10 of the ratio PocketSphinx's -kws_threshold is compared with:
// its own search detects the phrase a decade below the score and not a decade above.
TEST(Keyphrase, ScoreIsTheRatioPocketSphinxThresholds)
{
    RecognizerConfig c = deploy_config();
    c.keyphrase = "stop";
    for (const char* text : {"stop", "the store closes early"}) {
        Recognizer r(c);
        const auto audio = testing::synthesize(text, "slt");
        const Decoded d = r.decode(audio);
        ASSERT_GT(d.features.keyphrase, Features::kNoKeyphrase) << text;
        EXPECT_TRUE(pocketsphinx_spots("stop", std::pow(10.0, d.features.keyphrase - 1), audio)) << text;
        EXPECT_FALSE(pocketsphinx_spots("stop", std::pow(10.0, d.features.keyphrase + 1), audio)) << text;
    }
}

// A stop the keyphrase search hears is a stop, accepted, whatever the grammar decoded or
// the rejection model said; below the threshold the grammar's result stands.
TEST(Keyphrase, HeardAtTheThresholdItIsTheCommandWhateverTheGrammarSaid)
{
    RecognizerConfig c = deploy_config();
    c.keyphrase = "stop";
    const auto audio = testing::synthesize("stop", "slt");
    c.keyphrase_threshold = 100;  // never heard
    c.confidence_threshold = 1;   // the grammar's stop rejected
    {
        Recognizer r(c);
        const Decoded d = r.decode(audio);
        EXPECT_FALSE(d.keyphrase_heard);
        EXPECT_FALSE(d.accepted) << d.text;
        c.keyphrase_threshold = d.features.keyphrase;  // heard exactly at its score
    }
    Recognizer r(c);
    const Decoded d = r.decode(audio);
    EXPECT_TRUE(d.keyphrase_heard);
    EXPECT_TRUE(d.accepted);
    EXPECT_EQ(d.text, "stop");
    EXPECT_EQ(d.parse, "stop");
    EXPECT_LT(d.confidence, 1.0);  // the grammar's own, which did not accept it
}

TEST(Keyphrase, APhraseTheGrammarCannotSayIsRefused)
{
    RecognizerConfig c = deploy_config();
    c.keyphrase = "stop now";
    EXPECT_EQ(error_of(c), "keyphrase 'stop now' is no sentence of <command> in " + c.grammar);
    c.keyphrase = "zorblax";
    EXPECT_NE(error_of(c).find("keyphrase 'zorblax': word 'zorblax' is not in the dictionary"), std::string::npos)
        << error_of(c);
}

// check_grammar's refusal of a grammar fuzz regression input, "(accepted)" if none.
std::string refusal_of_regression(const std::string& name, std::string& path)
{
    path = std::string(PBI_SOURCE_DIR) + "/tests/fuzz/regressions/grammar/" + name;
    try {
        check_grammar(path, "command", [](const std::string&) { return true; });
    } catch (const SpeechError& e) {
        return e.what();
    }
    return "(accepted)";
}

// Rules that double each other are refused before sphinxbase expands them, also when a
// stray '<' stands before a rule's definition (fuzz finding: the estimate took "<" and the
// next line's "<a4>" for one name, missed a4's body, and the build ran for seconds).
TEST(CheckGrammar, DoublingRulesAreRefusedThoughAStrayAngleBracketPrecedesOne)
{
    std::string path;
    const std::string why = refusal_of_regression("timeout-rule-name-across-lines", path);
    EXPECT_NE(why.find(path + ": rule <"), std::string::npos) << why;
    EXPECT_NE(why.find("arcs, more than 10000"), std::string::npos) << why;
}

// A rule defined twice is refused, naming both lines (fuzz finding: sphinxbase built the
// first definition of <a15>, a doubling chain of 2^17 paths; the estimate read the second).
TEST(CheckGrammar, ARuleDefinedTwiceIsRefusedNamingBothLines)
{
    std::string path;
    const std::string why = refusal_of_regression("timeout-rule-defined-twice", path);
    EXPECT_EQ(why, path + ":18: rule <a15> is defined a second time (first on line 17)");
}

}  // namespace
}  // namespace pbi::speech
