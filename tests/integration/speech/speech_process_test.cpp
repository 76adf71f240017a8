// A synthesized "program one ... go there ... complete" session is played into pbi-speech
// (its own process, at real time) and the right SpeechEvents arrive over DDS, with word
// times inside the audio's true word spans; the same from pbi/audio chunks, a PulseAudio
// and an ALSA microphone; refusals of bad configurations and absurd chunks.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "bus/matches.hpp"
#include "capability.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"
#include "synth.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace st = speech::testing;

// Each writer-reader pair of `topic` the bus has seen and how far it matched, for a failure
// message (which side never matched, or whether the reader was discovered at all).
std::string pairs_of(const bus::MatchWatch& watch, const std::string& topic)
{
    std::string out;
    for (const auto& p : watch.pairs()) {
        if (p.writer.topic != topic) continue;
        out += p.writer.participant + " -> " + p.reader.participant + ": " + bus::to_string(p.matched) + "\n";
    }
    return out.empty() ? "no writer-reader pair of " + topic + "\n" : out;
}

// `audio` (mono, `rate` Hz) on pbi/audio from `source` as a microphone sends it: a chunk
// each 100 ms (best effort, newest wins: a faster burst would be lost), the first stamped t0.
void play(bus::Publisher<msg::AudioChunk>& mic, const std::vector<int16_t>& audio, uint32_t rate, const std::string& source,
          int64_t t0)
{
    const size_t n = rate / 10;
    const auto pace = std::chrono::steady_clock::now();
    for (size_t i = 0, seq = 0; i < audio.size(); i += n, ++seq) {
        std::this_thread::sleep_until(pace + std::chrono::milliseconds(100) * seq);
        msg::AudioChunk c;
        c.source_id(source);
        c.stamp(t0 + static_cast<int64_t>(i) * 1'000'000'000 / rate);
        c.seq(seq);
        c.sample_rate_hz(rate);
        c.channels(1);
        c.samples(std::vector<int16_t>(audio.begin() + static_cast<std::ptrdiff_t>(i),
                                       audio.begin() + static_cast<std::ptrdiff_t>(std::min(audio.size(), i + n))));
        ASSERT_TRUE(mic.write(c));
    }
}

// Two commands as a live microphone hears them, each after silence: "program one", then
// "turn left" (slt's voice); `audio` gets them, the result is their words' true spans.
std::vector<std::vector<st::Span>> program_one_turn_left(std::vector<int16_t>& audio)
{
    std::vector<std::vector<st::Span>> truth;
    st::append_silence(audio, 0.5);
    for (const auto& words : std::vector<std::vector<std::string>>{{"program", "one"}, {"turn", "left"}}) {
        truth.push_back(st::append_words(audio, words, "slt"));
        st::append_silence(audio, 1.0);
    }
    return truth;
}

// The events of program_one_turn_left, in order: each accepted, parsed as a "program" and a
// "turn" command, with the words of its span; `more` checks each event further.
void expect_program_one_turn_left(bus::Subscriber<msg::SpeechEvent>& events, const std::vector<std::vector<st::Span>>& truth,
                                  const std::function<void(const msg::SpeechEvent&, const std::vector<st::Span>&)>& more)
{
    const std::vector<std::string> parses = {"program", "turn"};
    for (size_t u = 0; u < truth.size(); ++u) {
        auto e = events.wait_for_sample(20s);
        ASSERT_TRUE(e) << "no SpeechEvent " << u;
        EXPECT_TRUE(e->accepted()) << e->confidence();
        EXPECT_EQ(e->parse(), parses[u]);
        ASSERT_EQ(e->words().size(), truth[u].size());
        for (size_t w = 0; w < truth[u].size(); ++w) {
            EXPECT_EQ(e->words()[w].text(), truth[u][w].word);
        }
        more(*e, truth[u]);
    }
}

class SpeechProcess : public ::testing::Test {
protected:
    // pbi-speech playing `raw` at real time once one reader of pbi/speech is there.
    Process& start(const std::string& raw)
    {
        return rig_.start("pbi-speech", {"--config", config_, "--input", raw, "--format", "raw", "--realtime",
                                         "--wait-subscribers", "1"});
    }
    static int64_t start_ns_of(Process& p)
    {
        auto line = p.wait_for_line("STREAM ", 30s);
        if (!line) {
            return -1;
        }
        return std::stoll(line->substr(line->find("start_ns=") + 9));
    }

    // pbi-speech with its log (stderr) on the stdout the test reads.
    Process start_logged(const std::vector<std::string>& args, const std::vector<std::string>& env)
    {
        std::vector<std::string> all{"--config", config_};
        all.insert(all.end(), args.begin(), args.end());
        return Process(logged_command("pbi-speech", all), env);
    }

    // A PulseAudio server of the test's own: a 16 kHz mono null sink "pbi_null" (its
    // monitor is the microphone), a private socket; `env` gets the variables that reach it.
    // Null if it did not start within 10 s.
    std::unique_ptr<Process> start_pulse(const fs::path& rt, std::vector<std::string>& env)
    {
        fs::create_directories(rt);
        const std::string socket = (rt / "native").string();
        if (env.empty() || env.back() != "PULSE_SERVER=unix:" + socket) {
            for (const std::string& kv : {"HOME=" + rt.string(), "XDG_RUNTIME_DIR=" + rt.string(), "PULSE_SERVER=unix:" + socket}) {
                env.push_back(kv);
            }
        }
        fs::remove(socket);
        auto server = std::make_unique<Process>(
            std::vector<std::string>{"/usr/bin/pulseaudio", "--daemonize=no", "--exit-idle-time=-1", "-n",
                                     "--use-pid-file=no", "--disable-shm=yes", "-L",
                                     "module-null-sink sink_name=pbi_null rate=16000 channels=1", "-L",
                                     "module-native-protocol-unix auth-anonymous=1 socket=" + socket},
            env);
        // The socket is there once the server listens (it says so nowhere else we can read).
        for (int i = 0; i < 100 && !fs::exists(socket); ++i) {
            std::this_thread::sleep_for(100ms);
        }
        if (!fs::exists(socket)) {
            return nullptr;
        }
        return server;
    }

    // pbi-speech on pbi/audio hears `audio` (mono, `rate` Hz) from "remote-mic", sent as a
    // microphone sends it after `first` (if any), and recognises "vacuum on" with each word
    // inside its span of `truth` (16 kHz sample indices) on the microphone's clock.
    void hears_vacuum_on_from_the_topic(const std::vector<int16_t>& audio, uint32_t rate, const std::vector<st::Span>& truth,
                                        const std::optional<msg::AudioChunk>& first = std::nullopt)
    {
        auto events = rig_.bus().subscriber(bus::topics::kSpeech);
        auto& mic = rig_.publisher(bus::topics::kAudio);
        const bus::MatchWatch watch(rig_.bus());
        Process& speech = rig_.start("pbi-speech", {"--config", config_, "--input", "topic"});
        ASSERT_TRUE(mic.wait_for_matched(1, 30s)) << "pbi-speech never subscribed to pbi/audio; the bus saw:\n"
                                                  << pairs_of(watch, bus::topics::kAudio.name);
        ASSERT_TRUE(events.wait_for_matched(1, 30s));
        if (first) {
            ASSERT_TRUE(mic.write(*first));
        }
        const int64_t t0 = 1'800'000'000'000'000'000;  // the microphone's capture clock
        play(mic, audio, rate, "remote-mic", t0);
        auto e = events.wait_for_sample(30s);
        ASSERT_TRUE(e);
        EXPECT_EQ(e->parse(), "vacuum");
        EXPECT_TRUE(e->accepted());
        ASSERT_EQ(e->words().size(), 2u);
        for (size_t w = 0; w < 2; ++w) {
            const int64_t mid = (e->words()[w].start_time() + e->words()[w].end_time()) / 2;
            EXPECT_GT(mid, t0 + static_cast<int64_t>(truth[w].start) * 62'500) << truth[w].word;
            EXPECT_LT(mid, t0 + static_cast<int64_t>(truth[w].end) * 62'500) << truth[w].word;
        }
        speech.signal(SIGTERM);
        EXPECT_EQ(speech.wait(10s), 0);
    }

    ServiceRig rig_{"speech-process"};
    const fs::path& dir_ = rig_.dir();
    const std::string config_ = rig_.write("speech.yaml", "grammar: " + ServiceRig::deploy("speech/commands.gram") +
                                                              "\nextra_dictionary: " + ServiceRig::deploy("speech/extra.dict") +
                                                              "\nsource_id: test-mic\nlog_level: warn\n");
};

TEST_F(SpeechProcess, SessionArrivesAsThreeCommandsWithWordTimesInsideTheTrueSpans)
{
    // In flite's awb voice: slt's "go" and "there" rendered one by one score 0.3-0.5 under
    // the rejection model fitted on the bench's six voices (0.4-0.6 under the one before);
    // the bench measures such renderings (--word-by-word), this test the events and times.
    std::vector<int16_t> audio;
    std::vector<std::vector<st::Span>> truth;
    st::append_silence(audio, 0.6);
    for (const auto& words : std::vector<std::vector<std::string>>{{"program", "one"}, {"go", "there"}, {"complete"}}) {
        truth.push_back(st::append_words(audio, words, "awb"));
        st::append_silence(audio, 1.2);
    }
    const std::string raw = (dir_ / "session.raw").string();
    st::write_raw(raw, audio);

    auto events = rig_.bus().subscriber(bus::topics::kSpeech);
    const int64_t before = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
    Process& speech = start(raw);
    const int64_t t0 = start_ns_of(speech);
    ASSERT_GT(t0, before) << "the stream is anchored on the system clock when it starts";
    const auto at = [&](size_t sample) { return t0 + static_cast<int64_t>(sample) * 1'000'000'000 / 16000; };

    const std::vector<std::string> parses = {"program", "goto_deictic", "complete"};
    for (size_t u = 0; u < truth.size(); ++u) {
        auto e = events.wait_for_sample(20s);
        ASSERT_TRUE(e) << "no SpeechEvent " << u;
        SCOPED_TRACE(e->event_id());
        EXPECT_EQ(e->source_id(), "test-mic");
        EXPECT_EQ(e->event_id(), "test-mic-" + std::to_string(u));
        EXPECT_TRUE(e->accepted()) << e->confidence();
        EXPECT_GT(e->confidence(), 0.5);
        EXPECT_EQ(e->parse(), parses[u]);
        ASSERT_EQ(e->words().size(), truth[u].size());
        EXPECT_LT(e->start_time(), e->end_time());
        for (size_t w = 0; w < truth[u].size(); ++w) {
            const auto& got = e->words()[w];
            const auto& span = truth[u][w];
            SCOPED_TRACE(span.word);
            EXPECT_EQ(got.text(), span.word);
            // Inside the true span: the middle strictly, the edges within a stop closure
            // (a word such as "go" or "complete" starts with silence the energy misses).
            const int64_t mid = (got.start_time() + got.end_time()) / 2;
            EXPECT_GT(mid, at(span.start));
            EXPECT_LT(mid, at(span.end));
            EXPECT_GE(got.start_time(), at(span.start) - 120'000'000);
            EXPECT_LE(got.end_time(), at(span.end) + 120'000'000);
            EXPECT_GE(got.start_time(), e->start_time() - 200'000'000);
        }
    }
    EXPECT_FALSE(events.wait_for_sample(500ms)) << "only three utterances were spoken";
    EXPECT_EQ(speech.wait(10s), 0);
}

TEST_F(SpeechProcess, SpeechOutsideTheGrammarArrivesRejected)
{
    std::vector<int16_t> audio;
    st::append_silence(audio, 0.4);
    const auto s = st::synthesize("the weather is nice today", "slt");
    audio.insert(audio.end(), s.begin(), s.end());
    st::append_silence(audio, 0.8);
    const std::string raw = (dir_ / "weather.raw").string();
    st::write_raw(raw, audio);
    auto events = rig_.bus().subscriber(bus::topics::kSpeech);
    Process& speech = start(raw);
    auto e = events.wait_for_sample(20s);
    ASSERT_TRUE(e);
    EXPECT_FALSE(e->accepted()) << "heard as a command with confidence " << e->confidence();
    EXPECT_LT(e->confidence(), 0.5);
    EXPECT_EQ(speech.wait(10s), 0);
}

TEST_F(SpeechProcess, AudioChunksOnTheTopicAreRecognizedWithTheirStamps)
{
    std::vector<int16_t> audio;
    st::append_silence(audio, 0.5);
    const auto truth = st::append_words(audio, {"vacuum", "on"}, "slt");
    st::append_silence(audio, 1.0);
    // A rate outside 8..192 kHz first: refused (logged), not decoded.
    msg::AudioChunk bad;
    bad.source_id("remote-mic");
    bad.sample_rate_hz(4000);
    bad.channels(1);
    bad.samples(std::vector<int16_t>(400, 0));
    hears_vacuum_on_from_the_topic(audio, 16000, truth, bad);
}

TEST_F(SpeechProcess, AudioChunksAt48kHzAreResampledAndKeepTheirStamps)
{
    std::vector<int16_t> audio;
    st::append_silence(audio, 0.5);
    const auto truth = st::append_words(audio, {"vacuum", "on"}, "slt");
    st::append_silence(audio, 1.0);
    // The microphone delivers 48 kHz (sox makes it); the spans stay those of the 16 kHz audio.
    const std::string raw16 = (dir_ / "m16.raw").string(), raw48 = (dir_ / "m48.raw").string();
    st::write_raw(raw16, audio);
    const std::string cmd = "sox -t raw -r 16000 -e signed-integer -b 16 -c 1 " + raw16 + " -r 48000 -t raw " + raw48;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    hears_vacuum_on_from_the_topic(st::read_raw(raw48), 48000, truth);
}

// A live microphone: a PulseAudio server of the test's own (a null sink, its monitor as
// the microphone, a private socket), commands played into it with paplay, pbi-speech
// recording from the monitor with --input pulse:DEVICE.
TEST_F(SpeechProcess, PulseAudioMicrophoneHearsCommandsPlayedIntoIt)
{
    PBI_REQUIRE_CAPABILITY(fs::exists("/usr/bin/pulseaudio") && fs::exists("/usr/bin/paplay"))
        << "pulseaudio or paplay is not installed (deploy/debian-packages.txt: pulseaudio, pulseaudio-utils)";
    std::vector<std::string> env = rig_.env();
    const auto server = start_pulse(dir_ / "pulse", env);
    ASSERT_TRUE(server) << "the test's PulseAudio server did not start (no " << (dir_ / "pulse/native").string()
                        << " after 10 s)";
    // Two commands in one file, 16 kHz mono raw, with their true spans. The live tests play
    // "turn left", not "go there": slt's two words rendered one by one score 0.3-0.6,
    // depending on where the 20 ms blocks fall (from a file too), so a live test of them
    // failed at random; "turn left" scores above 0.95 at every offset tried.
    std::vector<int16_t> audio;
    const auto truth = program_one_turn_left(audio);
    const std::string raw = (dir_ / "played.raw").string();
    st::write_raw(raw, audio);

    auto events = rig_.bus().subscriber(bus::topics::kSpeech);
    Process speech(service_command("pbi-speech", {"--config", config_, "--input", "pulse:pbi_null.monitor"}), env);
    ASSERT_TRUE(speech.wait_for_line("STREAM ", 30s)) << "pbi-speech did not start recording";
    ASSERT_TRUE(events.wait_for_matched(1, 30s));
    const auto now = [] {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    };
    const int64_t before = now();
    Process play({"/usr/bin/paplay", "--device=pbi_null", "--raw", "--format=s16le", "--rate=16000", "--channels=1",
                  raw},
                 env);
    ASSERT_EQ(play.wait(30s), 0) << "paplay failed";
    const int64_t after = now();
    ASSERT_NO_FATAL_FAILURE(expect_program_one_turn_left(events, truth, [&](const msg::SpeechEvent& e, const auto& spans) {
        for (size_t w = 0; w < spans.size(); ++w) {
            EXPECT_GT(e.words()[w].confidence(), 0.5) << spans[w].word;
            // On the system clock, while paplay was playing (its start and end bracket the
            // audio; the recording latency is included in the stamps).
            EXPECT_GT(e.words()[w].start_time(), before);
            EXPECT_LT(e.words()[w].end_time(), after + 200'000'000);
        }
    }));
    speech.signal(SIGTERM);
    EXPECT_EQ(speech.wait(10s), 0);
    server->signal(SIGTERM);
    server->wait(10s);
}

TEST_F(SpeechProcess, DeployConfigDecodesA48kHzWavFile)
{
    // deploy/speech.yaml as shipped, a 48 kHz WAV made by sox from a 16 kHz command.
    std::vector<int16_t> audio;
    st::append_silence(audio, 0.4);
    st::append_words(audio, {"yellow", "robot", "go", "there"}, "slt");
    st::append_silence(audio, 0.6);
    const std::string raw = (dir_ / "c16.raw").string(), wav = (dir_ / "c48.wav").string();
    st::write_raw(raw, audio);
    const std::string cmd = "sox -t raw -r 16000 -e signed-integer -b 16 -c 1 " + raw + " -r 48000 " + wav;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    Process& speech =
        rig_.start("pbi-speech", {"--config", ServiceRig::deploy("speech.yaml"), "--input", wav, "--log-level", "warn"});
    auto line = speech.wait_for_line("EVENT ", 60s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find(" accepted goto_deictic yellow robot go there"), std::string::npos) << *line;
    EXPECT_EQ(speech.wait(20s), 0);
}

TEST_F(SpeechProcess, BadConfigurationExitsWithOneLineNamingTheProblem)
{
    const std::string bad = rig_.write("bad.yaml", "grammar: /nonexistent.gram\nconfidence:\n  threshold: 2\n");
    Process p(service_command("pbi-speech", {"--config", bad}), rig_.env());
    EXPECT_EQ(p.wait(20s), 2);
    const std::string typo = rig_.write("typo.yaml", "grammar: /nonexistent.gram\nthreshhold: 0.5\n");
    Process q(service_command("pbi-speech", {"--config", typo}), rig_.env());
    EXPECT_EQ(q.wait(20s), 2);
}


// The entry gate of pbi/audio: absurd chunks are refused with one counted warning naming
// the field and value each, nothing of them is decoded, and the service goes on to
// recognise the next good audio.
TEST_F(SpeechProcess, AbsurdAudioChunksAreRefusedNamingTheFieldAndTheServiceGoesOn)
{
    std::vector<int16_t> audio;
    st::append_silence(audio, 0.5);
    st::append_words(audio, {"vacuum", "on"}, "slt");
    st::append_silence(audio, 1.0);
    auto events = rig_.bus().subscriber(bus::topics::kSpeech);
    auto& mic = rig_.publisher(bus::topics::kAudio);
    Process speech = start_logged({"--input", "topic", "--log-level", "info"}, rig_.env());
    ASSERT_TRUE(mic.wait_for_matched(1, 30s)) << "pbi-speech never subscribed to pbi/audio";
    ASSERT_TRUE(events.wait_for_matched(1, 30s));
    const auto chunk = [](const std::string& src, uint32_t rate, uint16_t channels, size_t n, int64_t stamp) {
        msg::AudioChunk c;
        c.source_id(src);
        c.stamp(stamp);
        c.sample_rate_hz(rate);
        c.channels(channels);
        c.samples(std::vector<int16_t>(n, 100));
        return c;
    };
    // Silence from the good microphone until pbi-speech has it (best effort: samples sent
    // before both sides matched are lost).
    const int64_t t0 = 1'800'000'000'000'000'000;
    bool heard = false;
    for (int i = 0; i < 100 && !heard; ++i) {
        ASSERT_TRUE(mic.write(chunk("good-mic", 16000, 1, 1600, t0 - 10'000'000'000 + i * 100'000'000)));
        heard = speech.wait_for_line("audio source=good-mic", 200ms).has_value();
    }
    ASSERT_TRUE(heard) << "pbi-speech never logged the good microphone's first chunk";
    // Each kind of absurd chunk, from a source of its own (each would else be the one
    // microphone decoded), and the warning expected for it: the first refusal of each
    // field is logged, the others counted.
    struct Case {
        msg::AudioChunk chunk;
        std::string field, why;  // why: "" when only counted
    };
    const std::vector<Case> absurd = {
        {chunk("rate0", 0, 1, 320, 1), "sample_rate_hz", "sample_rate_hz 0 (outside 8000..192000 Hz)"},
        {chunk("rate1e9", 1'000'000'000, 1, 320, 1), "sample_rate_hz", ""},
        {chunk("ch0", 16000, 0, 320, 1), "channels", "channels 0 (outside 1..32)"},
        {chunk("empty", 16000, 1, 0, 1), "samples", "samples empty"},
        {chunk("huge", 8000, 1, 8000 * 11, 1), "samples", ""},
        {chunk("odd", 16000, 2, 321, 1), "samples", ""},
        {chunk("past", 16000, 1, 320, -5), "stamp", "stamp -5 (negative)"},
    };
    for (const auto& c : absurd) {
        ASSERT_TRUE(mic.write(c.chunk));
        if (c.why.empty()) {
            continue;
        }
        const auto line = speech.wait_for_line("refused kind=pbi::msg::AudioChunk." + c.field + " count=1 ", 20s);
        ASSERT_TRUE(line) << "no refusal for " << c.chunk.source_id();
        EXPECT_NE(line->find("why=\"" + c.why), std::string::npos) << *line;
    }
    // Then the good microphone is decoded as usual.
    play(mic, audio, 16000, "good-mic", t0);
    auto e = events.wait_for_sample(30s);
    ASSERT_TRUE(e) << "the service stopped decoding after the refusals";
    EXPECT_EQ(e->source_id(), "test-mic");
    EXPECT_EQ(e->parse(), "vacuum");
    EXPECT_TRUE(e->accepted());
    EXPECT_FALSE(events.wait_for_sample(500ms)) << "an absurd chunk was decoded";
    speech.signal(SIGTERM);
    EXPECT_TRUE(speech.wait_for_line("refused=" + std::to_string(absurd.size()), 10s)) << "the count at exit";
    EXPECT_EQ(speech.wait(10s), 0);
}

// An ALSA microphone: a PCM of type "file" in the test's own ~/.asoundrc, which records
// from a raw file (infile) through the null PCM, at the null PCM's pace. Real ALSA code,
// no sound card needed.
TEST_F(SpeechProcess, AlsaMicrophoneHearsCommandsThroughTheFilePlugin)
{
    std::vector<int16_t> audio;
    const auto truth = program_one_turn_left(audio);
    st::append_silence(audio, 2.0);
    // The "microphone" is a FIFO the file plugin reads: ALSA's null device delivers as fast
    // as it is read, so a plain file was used up before this test's reader had matched
    // pbi-speech's writer (the events were lost when CTest ran tests side by side). The
    // plugin's open waits for the writing end, which the test opens once matched.
    const std::string raw = (dir_ / "mic.fifo").string();
    ASSERT_EQ(::mkfifo(raw.c_str(), 0600), 0) << raw;
    std::ofstream(dir_ / ".asoundrc") << "pcm.pbi_file {\n  type file\n  slave.pcm \"null\"\n  file \"/dev/null\"\n"
                                      << "  infile \"" << raw << "\"\n  format \"raw\"\n}\n";
    std::vector<std::string> env = rig_.env();
    env.push_back("HOME=" + dir_.string());
    auto events = rig_.bus().subscriber(bus::topics::kSpeech);
    Process speech(service_command("pbi-speech", {"--config", config_, "--input", "alsa:pbi_file"}), env);
    ASSERT_TRUE(events.wait_for_matched(1, 60s)) << "pbi-speech's SpeechEvent writer never matched";
    const int mic = ::open(raw.c_str(), O_WRONLY | O_CLOEXEC);
    ASSERT_GE(mic, 0) << raw;
    ASSERT_TRUE(speech.wait_for_line("STREAM test-mic", 30s)) << "pbi-speech did not open the ALSA PCM";
    const auto* bytes = reinterpret_cast<const char*>(audio.data());
    for (size_t done = 0, n = audio.size() * sizeof(int16_t); done < n;) {
        const ssize_t w = ::write(mic, bytes + done, n - done);
        ASSERT_GT(w, 0) << "writing the FIFO";
        done += static_cast<size_t>(w);
    }
    ASSERT_NO_FATAL_FAILURE(expect_program_one_turn_left(
        events, truth, [](const msg::SpeechEvent& e, const auto&) { EXPECT_LT(e.start_time(), e.end_time()); }));
    speech.signal(SIGTERM);
    ::close(mic);  // the read in progress returns
    EXPECT_EQ(speech.wait(10s), 0);
}

TEST_F(SpeechProcess, AMissingAlsaDeviceExitsWithOneLineNamingIt)
{
    std::vector<std::string> env = rig_.env();
    env.push_back("HOME=" + dir_.string());  // no ~/.asoundrc here
    Process speech({"/bin/sh", "-c", "\"$0\" \"$@\" 2>&1 | grep -v '^ALSA lib'", bin_dir() + "/pbi-speech", "--config",
                    config_, "--input", "alsa:pbi_no_such_pcm"},
                   env);
    const auto line = speech.wait_for_line("pbi-speech:", 30s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find("ALSA device 'pbi_no_such_pcm'"), std::string::npos) << *line;
    EXPECT_EQ(speech.wait(10s), 0) << "grep's status: the line was there";
}

// The PulseAudio server goes away (killed) and comes back: pbi-speech logs the loss,
// opens the microphone again once the server is back, and goes on producing events; it
// neither crashes nor exits.
TEST_F(SpeechProcess, PulseAudioMicrophoneReconnectsWhenTheServerComesBack)
{
    PBI_REQUIRE_CAPABILITY(fs::exists("/usr/bin/pulseaudio") && fs::exists("/usr/bin/paplay"))
        << "pulseaudio or paplay is not installed (deploy/debian-packages.txt: pulseaudio, pulseaudio-utils)";
    std::vector<std::string> env = rig_.env();
    auto server = start_pulse(dir_ / "pulse", env);
    ASSERT_TRUE(server) << "the test's PulseAudio server did not start";
    std::vector<int16_t> audio;
    st::append_silence(audio, 0.5);
    st::append_words(audio, {"turn", "left"}, "slt");
    st::append_silence(audio, 1.0);
    const std::string raw = (dir_ / "played.raw").string();
    st::write_raw(raw, audio);
    const auto play = [&] {
        Process p({"/usr/bin/paplay", "--device=pbi_null", "--raw", "--format=s16le", "--rate=16000", "--channels=1", raw},
                  env);
        return p.wait(30s);
    };

    auto events = rig_.bus().subscriber(bus::topics::kSpeech);
    Process speech = start_logged({"--input", "pulse:pbi_null.monitor", "--log-level", "info"}, env);
    ASSERT_TRUE(speech.wait_for_line("STREAM ", 30s)) << "pbi-speech did not start recording";
    ASSERT_TRUE(events.wait_for_matched(1, 30s));
    ASSERT_EQ(play(), 0) << "paplay failed";
    auto first = events.wait_for_sample(20s);
    ASSERT_TRUE(first) << "no SpeechEvent before the server went away";
    EXPECT_EQ(first->parse(), "turn");

    server->signal(SIGKILL);
    server->wait(10s);
    const auto lost = speech.wait_for_line("microphone lost", 20s);
    ASSERT_TRUE(lost) << "pbi-speech did not notice the server going away";
    EXPECT_NE(lost->find("pulse"), std::string::npos) << *lost;
    // An attempt to open the microphone fails while the server is away (logged once).
    ASSERT_TRUE(speech.wait_for_line("microphone still away", 20s)) << "pbi-speech did not try again";
    server = start_pulse(dir_ / "pulse", env);
    ASSERT_TRUE(server) << "the test's PulseAudio server did not start again";
    ASSERT_TRUE(speech.wait_for_line("RECONNECTED ", 20s)) << "pbi-speech did not reconnect";
    ASSERT_EQ(play(), 0) << "paplay failed after the restart";
    auto second = events.wait_for_sample(20s);
    ASSERT_TRUE(second) << "no SpeechEvent after the server came back";
    EXPECT_TRUE(second->accepted());
    EXPECT_EQ(second->parse(), "turn");
    speech.signal(SIGTERM);
    EXPECT_EQ(speech.wait(10s), 0) << "pbi-speech exits cleanly after the reconnection";
    server->signal(SIGTERM);
    server->wait(10s);
}

}  // namespace
}  // namespace pbi::testing
