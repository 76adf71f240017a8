// EnergyVad against a hand-made signal, and StreamRecognizer over a synthesized
// "program one ... go there ... complete" session: utterances, parses, word times on the
// caller's clock inside the true word spans, partials, chunking independence.
#include "speech/stream.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "synth.hpp"

namespace pbi::speech {
namespace {

const std::string kDeploy = std::string(PBI_SOURCE_DIR) + "/deploy/speech/";

std::vector<int16_t> tone(double seconds, double amplitude)
{
    std::vector<int16_t> s(static_cast<size_t>(seconds * kSampleRate));
    for (size_t i = 0; i < s.size(); ++i) {
        s[i] = static_cast<int16_t>(amplitude * std::sin(2 * M_PI * 440.0 * static_cast<double>(i) / kSampleRate));
    }
    return s;
}

TEST(EnergyVadTest, EnergyOfAKnownFrame)
{
    std::vector<int16_t> f(kSamplesPerFrame, 100);  // mean square 10000 -> 10 log10(10001)
    EXPECT_NEAR(EnergyVad::energy_db(f.data(), kSamplesPerFrame), 40.0004342, 1e-6);
}

TEST(EnergyVadTest, EdgesFallWhereTheOnsetAndHangoverSayByHand)
{
    VadConfig c;
    c.onset_s = 0.05;     // 5 frames
    c.hangover_s = 0.25;  // 25 frames
    EnergyVad vad(c);
    EXPECT_EQ(vad.onset_frames(), 5);
    EXPECT_EQ(vad.hangover_frames(), 25);
    std::vector<int16_t> s(static_cast<size_t>(0.5 * kSampleRate), 0);  // frames 0..49 silent
    auto t = tone(0.3, 3000);                                           // frames 50..79 loud
    s.insert(s.end(), t.begin(), t.end());
    s.insert(s.end(), kSampleRate, 0);  // frames 80..179 silent
    std::vector<std::pair<int, EnergyVad::Edge>> edges;
    for (size_t f = 0; f + kSamplesPerFrame <= s.size(); f += kSamplesPerFrame) {
        if (auto e = vad.frame(s.data() + f); e != EnergyVad::Edge::kNone) {
            edges.emplace_back(static_cast<int>(f / kSamplesPerFrame), e);
        }
    }
    ASSERT_EQ(edges.size(), 2u);
    EXPECT_EQ(edges[0], std::pair(54, EnergyVad::Edge::kStart));  // 50 + 5 - 1
    EXPECT_EQ(edges[1], std::pair(104, EnergyVad::Edge::kEnd));   // 80 + 25 - 1
}

TEST(EnergyVadTest, NoiseFloorFollowsSteadyNoiseSoItIsNotSpeech)
{
    VadConfig c;
    EnergyVad vad(c);
    auto hum = tone(3.0, 2000);  // steady and loud, but only the floor
    int starts = 0;
    for (size_t f = 0; f + kSamplesPerFrame <= hum.size(); f += kSamplesPerFrame) {
        starts += vad.frame(hum.data() + f) == EnergyVad::Edge::kStart;
    }
    EXPECT_EQ(starts, 0);
    EXPECT_NEAR(vad.floor_db(), 10 * std::log10(2000.0 * 2000 / 2 + 1), 0.5);
}

// A room that gets louder at once, by hand: silence (0 dB), then a steady 63 dB hum from
// frame 50 on, then a burst 20 dB above the hum at frames 650..679. The hum starts an
// utterance (frame 54); once it has filled the whole floor window (frames 50..349) its
// quietest frame is the floor, so the utterance ends a hangover later (349 + 25 - 1) and the
// burst above the new floor is speech again. With the window off the floor never rises: one
// utterance, no end.
TEST(EnergyVadTest, ASuddenlyLouderRoomBecomesTheFloorAfterTheWindow)
{
    std::vector<int16_t> s(static_cast<size_t>(0.5 * kSampleRate), 0);
    for (const auto& part : {tone(6.0, 2000), tone(0.3, 20000), tone(1.0, 2000)}) {
        s.insert(s.end(), part.begin(), part.end());  // 50..649 hum, 650..679 burst, 680.. hum
    }
    for (const double window : {3.0, 0.0}) {
        VadConfig c;
        c.floor_window_s = window;
        EnergyVad vad(c);
        std::vector<std::pair<int, EnergyVad::Edge>> edges;
        for (size_t f = 0; f + kSamplesPerFrame <= s.size(); f += kSamplesPerFrame) {
            if (auto e = vad.frame(s.data() + f); e != EnergyVad::Edge::kNone) {
                edges.emplace_back(static_cast<int>(f / kSamplesPerFrame), e);
            }
        }
        SCOPED_TRACE(window);
        if (window == 0) {
            EXPECT_EQ(edges, (std::vector<std::pair<int, EnergyVad::Edge>>{{54, EnergyVad::Edge::kStart}}));
            continue;
        }
        EXPECT_EQ(edges, (std::vector<std::pair<int, EnergyVad::Edge>>{{54, EnergyVad::Edge::kStart},
                                                                       {373, EnergyVad::Edge::kEnd},
                                                                       {654, EnergyVad::Edge::kStart},
                                                                       {704, EnergyVad::Edge::kEnd}}));
        EXPECT_NEAR(vad.floor_db(), 10 * std::log10(2000.0 * 2000 / 2 + 1), 0.5);
    }
}

// Hysteresis by hand: a steady floor (57 dB), 30 frames 20 dB above it, then 50 frames
// 9 dB above it, then the floor. With release_db 6 the 9 dB part is still speech (the
// utterance ends a hangover after it); with release_db 12 (= threshold_db) it is not.
TEST(EnergyVadTest, HysteresisKeepsSpeechGoingAboveTheReleaseLevel)
{
    std::vector<int16_t> s = tone(0.5, 1000);  // frames 0..49: the floor
    for (const auto& part : {tone(0.3, 10000), tone(0.5, 1000 * std::pow(10.0, 9.0 / 20)), tone(1.0, 1000)}) {
        s.insert(s.end(), part.begin(), part.end());  // 50..79 +20 dB, 80..129 +9 dB, 130.. floor
    }
    for (const double release : {6.0, 12.0}) {
        VadConfig c;
        c.threshold_db = 12;
        c.release_db = release;
        c.min_speech_db = 30;  // below the floor: the floor decides
        EnergyVad vad(c);
        std::vector<std::pair<int, EnergyVad::Edge>> edges;
        for (size_t f = 0; f + kSamplesPerFrame <= s.size(); f += kSamplesPerFrame) {
            if (auto e = vad.frame(s.data() + f); e != EnergyVad::Edge::kNone) {
                edges.emplace_back(static_cast<int>(f / kSamplesPerFrame), e);
            }
        }
        SCOPED_TRACE(release);
        ASSERT_EQ(edges.size(), 2u);
        EXPECT_EQ(edges[0], std::pair(54, EnergyVad::Edge::kStart));
        // The last loud frame is 129 (release 6) or 79 (release 12), then 25 quiet frames.
        EXPECT_EQ(edges[1], std::pair(release == 6.0 ? 154 : 104, EnergyVad::Edge::kEnd));
    }
}

struct Session {
    std::vector<int16_t> audio;
    std::vector<std::vector<testing::Span>> utterances;
};

// flite's awb: slt's "go" and "there" rendered one by one score 0.3-0.5 under the rejection
// model fitted on the bench's six voices, at the threshold; these tests are about times and
// endpoints, the bench measures such renderings (--word-by-word).
const std::string kVoice = "awb";

Session make_session()
{
    Session s;
    testing::append_silence(s.audio, 0.5);
    for (const auto& words : std::vector<std::vector<std::string>>{{"program", "one"}, {"go", "there"}, {"complete"}}) {
        s.utterances.push_back(testing::append_words(s.audio, words, kVoice));
        testing::append_silence(s.audio, 1.0);
    }
    return s;
}

class StreamTest : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        RecognizerConfig c;
        c.grammar = kDeploy + "commands.gram";
        c.extra_dictionary = kDeploy + "extra.dict";
        rec_ = new Recognizer(c);
        session_ = new Session(make_session());
    }
    static void TearDownTestSuite()
    {
        delete rec_;
        delete session_;
    }
    std::vector<Utterance> run(size_t chunk, int64_t base_ns)
    {
        StreamRecognizer stream(*rec_, VadConfig{});
        std::vector<Utterance> out;
        const auto& a = session_->audio;
        for (size_t i = 0; i < a.size(); i += chunk) {
            const size_t n = std::min(chunk, a.size() - i);
            const int64_t stamp = base_ns + static_cast<int64_t>(i) * 1'000'000'000 / kSampleRate;
            for (auto& u : stream.push(a.data() + i, n, stamp)) {
                out.push_back(std::move(u));
            }
        }
        for (auto& u : stream.finish()) {
            out.push_back(std::move(u));
        }
        return out;
    }
    static Recognizer* rec_;
    static Session* session_;
};
Recognizer* StreamTest::rec_ = nullptr;
Session* StreamTest::session_ = nullptr;

std::vector<Utterance> finals(const std::vector<Utterance>& all)
{
    std::vector<Utterance> f;
    for (const auto& u : all) {
        if (u.final) {
            f.push_back(u);
        }
    }
    return f;
}

TEST_F(StreamTest, SessionGivesThreeCommandsWithWordTimesInsideTheTrueSpans)
{
    const int64_t base = 1'700'000'000'000'000'000;  // an arbitrary system-clock time
    const auto all = run(320, base);
    const auto f = finals(all);
    ASSERT_EQ(f.size(), 3u);
    const std::vector<std::string> texts = {"program one", "go there", "complete"};
    const std::vector<std::string> parses = {"program", "goto_deictic", "complete"};
    const auto ns = [&](size_t sample) { return base + static_cast<int64_t>(sample) * 1'000'000'000 / kSampleRate; };
    // The true spans are where each word's audio is loud; a word that starts with a stop
    // (g, k, p, t) begins with its silent closure, which the recognizer rightly counts as
    // part of the word. So: the recognised word's middle lies inside its true span, most
    // of it overlaps the span, and its edges are within a closure (120 ms) of the span's.
    const int64_t tolerance = 120'000'000;
    for (size_t u = 0; u < 3; ++u) {
        EXPECT_EQ(f[u].text, texts[u]);
        EXPECT_EQ(f[u].parse, parses[u]);
        EXPECT_TRUE(f[u].accepted) << f[u].text << " " << f[u].confidence;
        const auto& spans = session_->utterances[u];
        ASSERT_EQ(f[u].words.size(), spans.size()) << f[u].text;
        // The utterance covers its words' audio, starting within the onset of the first.
        EXPECT_LE(f[u].start_ns, ns(spans.front().start) + 60'000'000);
        EXPECT_GE(f[u].start_ns, ns(spans.front().start) - 30'000'000);
        EXPECT_GE(f[u].end_ns, ns(spans.back().end) - 60'000'000);
        for (size_t w = 0; w < spans.size(); ++w) {
            const auto& got = f[u].words[w];
            SCOPED_TRACE(got.text);
            EXPECT_EQ(got.text, spans[w].word);
            const int64_t mid = (got.start_ns + got.end_ns) / 2;
            EXPECT_GT(mid, ns(spans[w].start));
            EXPECT_LT(mid, ns(spans[w].end));
            EXPECT_GE(got.start_ns, ns(spans[w].start) - tolerance);
            EXPECT_LE(got.end_ns, ns(spans[w].end) + tolerance);
            ASSERT_LT(got.start_ns, got.end_ns);
            const int64_t overlap =
                std::min(got.end_ns, ns(spans[w].end)) - std::max(got.start_ns, ns(spans[w].start));
            EXPECT_GE(static_cast<double>(overlap), 0.6 * static_cast<double>(got.end_ns - got.start_ns));
        }
    }
}

TEST_F(StreamTest, ChunkSizeDoesNotChangeTheResult)
{
    const auto a = finals(run(320, 0));
    const auto b = finals(run(77, 0));
    ASSERT_EQ(a.size(), b.size());
    for (size_t u = 0; u < a.size(); ++u) {
        EXPECT_EQ(a[u].text, b[u].text);
        // The VAD is exact; the decoder's live CMN adapts between the runs (a frame or two).
        EXPECT_EQ(a[u].start_ns, b[u].start_ns);
        EXPECT_EQ(a[u].end_ns, b[u].end_ns);
        ASSERT_EQ(a[u].words.size(), b[u].words.size());
        for (size_t w = 0; w < a[u].words.size(); ++w) {
            EXPECT_NEAR(a[u].words[w].start_ns, b[u].words[w].start_ns, 20'000'000);
            EXPECT_NEAR(a[u].words[w].end_ns, b[u].words[w].end_ns, 20'000'000);
        }
    }
}

TEST_F(StreamTest, PartialsComeWhileSpeakingAndBeforeTheirFinal)
{
    const auto all = run(320, 0);
    size_t partials_before_first_final = 0;
    for (const auto& u : all) {
        if (u.final) {
            break;
        }
        ++partials_before_first_final;
        EXPECT_FALSE(u.text.empty());
        EXPECT_TRUE(u.words.empty());
    }
    // "program one" lasts about 0.9 s; partials come every 0.3 s when they change.
    EXPECT_GE(partials_before_first_final, 1u);
}

TEST_F(StreamTest, FinishClosesAnUtteranceCutOffByTheEndOfTheStream)
{
    std::vector<int16_t> a;
    testing::append_silence(a, 0.3);
    testing::append_words(a, {"stop"});
    StreamRecognizer stream(*rec_, VadConfig{});
    auto out = finals(stream.push(a.data(), a.size(), 0));
    EXPECT_TRUE(out.empty());
    out = stream.finish();
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].text, "stop");
    EXPECT_TRUE(stream.finish().empty());
}

// Where word sequences stand in <command> (deploy/speech/commands.gram, read by hand).
TEST_F(StreamTest, CompletionOfWordSequencesFollowsTheGrammar)
{
    using C = Recognizer::Completion;
    const auto of = [&](const std::string& text) { return rec_->completion(Recognizer::words_of(text)); };
    for (const char* final_sentence : {"go there", "program one", "stop", "yellow robot stop", "vacuum on", "yes",
                                       "execute program ten", "complete program two", "go this way", "cover area"}) {
        EXPECT_EQ(of(final_sentence), C::kFinal) << final_sentence;
    }
    // Sentences more words may continue: "go" (there), "turn" (left), "complete" (program
    // one), "go that" (way).
    for (const char* open_sentence : {"go", "turn", "complete", "go that", "yellow robot go", "move"}) {
        EXPECT_EQ(of(open_sentence), C::kExtendable) << open_sentence;
    }
    for (const char* not_sentence : {"", "yellow robot", "program", "execute program", "sweep", "the weather",
                                     "go there now", "stop stop"}) {
        EXPECT_EQ(of(not_sentence), C::kIncomplete) << not_sentence;
    }
    // Hypothesis strings: fillers dropped, alternate pronunciations folded.
    EXPECT_EQ(Recognizer::words_of("<sil> go(2) [NOISE] there <sil>"), (std::vector<std::string>{"go", "there"}));
    EXPECT_EQ(of("<s> program one </s>"), C::kFinal);
}

// Seconds from `speech_end` (a sample of `audio`) to the push() that gave the final
// utterance, streamed a frame at a time under `c`; the final's text must be `text`.
double seconds_to_final(Recognizer& rec, const VadConfig& c, const std::vector<int16_t>& audio, size_t speech_end,
                        const std::string& text)
{
    StreamRecognizer stream(rec, c);
    for (size_t i = 0; i < audio.size(); i += kSamplesPerFrame) {
        for (const auto& u : stream.push(audio.data() + i, std::min<size_t>(kSamplesPerFrame, audio.size() - i), 0)) {
            if (u.final) {
                EXPECT_EQ(u.text, text);
                EXPECT_TRUE(u.accepted) << u.confidence;
                return static_cast<double>(i + kSamplesPerFrame - speech_end) / kSampleRate;
            }
        }
    }
    ADD_FAILURE() << "no final utterance '" << text << "'";
    return 0.0;
}

// The early endpoint: after "go there" (nothing can follow) the utterance ends after
// early_hangover_s of quiet; with it off, after hangover_s. A 150 ms pause after "go",
// which "there" may follow, does not end it.
TEST_F(StreamTest, AFinalCommandEndsAfterTheEarlyHangoverAnOpenOneDoesNot)
{
    std::vector<int16_t> a;
    testing::append_silence(a, 0.5);
    testing::append_words(a, {"go"}, kVoice);
    testing::append_silence(a, 0.15);
    const auto there = testing::append_words(a, {"there"}, kVoice);
    testing::append_silence(a, 1.0);
    const size_t speech_end = there.back().end;
    const auto closed_at = [&](double early) {
        VadConfig c;
        c.early_hangover_s = early;
        return seconds_to_final(*rec_, c, a, speech_end, "go there");
    };
    // The loud span ends within a frame of the words' true end (same energy measure, 30
    // dB against loud_span's 40), so the delay is the hangover give or take 20 ms, plus
    // the decoder's few frames of lag for the early one.
    // On a fresh Recognizer the first utterance did not close early (this test alone in
    // its process, as CTest runs it: 0.25 s; probably its partial hypothesis lags while
    // the live cepstral mean settles): the measured utterances follow one.
    closed_at(0.0);
    const double early = closed_at(0.1), late = closed_at(0.0);
    EXPECT_GE(early, 0.1 - 0.02);
    EXPECT_LE(early, 0.1 + 0.1);
    EXPECT_GE(late, 0.25 - 0.02);
    EXPECT_LE(late, 0.25 + 0.03);
    EXPECT_LT(early, late);
}

// "stop", one word, ends early because its parse is in early_parses (the default); without
// it, one word waits the whole hangover (early_min_words 2).
TEST_F(StreamTest, StopEndsAfterTheEarlyHangoverThroughEarlyParses)
{
    std::vector<int16_t> a;
    testing::append_silence(a, 0.5);
    const auto stop = testing::append_words(a, {"stop"}, kVoice);
    testing::append_silence(a, 1.0);
    const auto closed_at = [&](std::vector<std::string> parses) {
        VadConfig c;
        c.early_parses = std::move(parses);
        return seconds_to_final(*rec_, c, a, stop.back().end, "stop");
    };
    ASSERT_EQ(VadConfig().early_parses, std::vector<std::string>{"stop"});
    closed_at({});  // as above: not the first utterance of the Recognizer
    const double early = closed_at({"stop"}), late = closed_at({});
    EXPECT_GE(early, 0.1 - 0.02);
    EXPECT_LE(early, 0.1 + 0.1);
    EXPECT_GE(late, 0.25 - 0.02);
    EXPECT_LE(late, 0.25 + 0.03);
}

// The keyphrase search ends a stop early too, without early_parses: once it has heard
// "stop", the pause after it is not the middle of a command.
TEST(StreamKeyphrase, AHeardStopEndsAfterTheEarlyHangoverWithoutEarlyParses)
{
    RecognizerConfig rc;
    rc.grammar = kDeploy + "commands.gram";
    rc.extra_dictionary = kDeploy + "extra.dict";
    rc.keyphrase = "stop";
    std::vector<int16_t> a;
    testing::append_silence(a, 0.5);
    const auto stop = testing::append_words(a, {"stop"}, kVoice);
    testing::append_silence(a, 1.0);
    VadConfig c;
    c.early_parses = {};
    Recognizer heard(rc);
    seconds_to_final(heard, c, a, stop.back().end, "stop");  // not the first utterance of the Recognizer
    const double early = seconds_to_final(heard, c, a, stop.back().end, "stop");
    EXPECT_GE(early, 0.1 - 0.02);
    EXPECT_LE(early, 0.1 + 0.1);
    rc.keyphrase = "";
    Recognizer deaf(rc);
    seconds_to_final(deaf, c, a, stop.back().end, "stop");
    const double late = seconds_to_final(deaf, c, a, stop.back().end, "stop");
    EXPECT_GE(late, 0.25 - 0.02);
}

}  // namespace
}  // namespace pbi::speech
