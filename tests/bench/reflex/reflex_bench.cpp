// pbi-bench-reflex [--quick] [--trials N] [--gesture-trials N] [--program-trials N] [--voices V,...]
//                  [--conditions C,...] [--flood RATE] [--speech-config F]
// The reflex path as a person meets it: from the end of a spoken "stop", or of the stop
// gesture, to a still robot, through the services of the main job in their own processes
// (deploy/*.yaml as shipped): pbi-speech hears pbi/audio, pbi-gesture reads pbi/glove, then
// pbi-interpret, pbi-arbiter and the simulated Cye (pbi-robot, which brakes at its
// deceleration limit).
//
// A trial: the robot is set turning (a Turn task, priority 5, written by the bench); then the
// stop is performed. Spoken: "stop" rendered by flite and espeak-ng voices, each scaled to one
// speech power, clean or in pink noise 20 dB below it, sent in 20 ms AudioChunks at the pace
// of a microphone, each when its last sample would have been captured; between words the
// microphone hears the room (its noise, or silence). The end of the word is the last 10 ms
// frame above 30 dB of the clean rendering (in noise the VAD loses the word's quiet tail
// sooner, so the speech stage looks shorter there). By gesture: the simulated person of
// deploy/glove.yaml closes both fists (GP2, the vocabulary's stop, thesis Table 4) on
// pbi/glove at 60 Hz; its end is the later hand's last GPW frame of the simulation's truth.
// In a running program: the bench teaches a program of three 1.5 s turns (recorded as the
// arbiter runs them), then runs it for each trial and says "stop" (the first voice, the first
// condition) once the arbiter runs its first, second or last primitive (conditions
// program_start, program_middle, program_end). With --flood, the spoken and gesture stops
// are made beside pbi bench overload's flood (their conditions end in _flood).
// The bench reads every hop on the bus and stamps each arrival with its own steady clock:
//   recognize    end of the word or gesture -> SpeechEvent (accepted) or GestureEvent GP2
//   interpret    that event                  -> TaskRequest "Stop" from pbi-interpret
//   arbiter      TaskRequest                 -> PrimitiveCommand "Stop"
//   robot        PrimitiveCommand            -> PrimitiveStatus Stop SUCCEEDED (wheels commanded zero)
//   brake        commanded zero              -> first RobotState at rest
//   after_event  the event                   -> commanded zero (every stage after the recognizer)
//   total        end of the word or gesture -> commanded zero (what the person waits for)
// Every arrival is one bus hop from its writer to the bench, so a stage's figure is its
// hops' difference (the bench's reading hop cancels when the two hops cost the same).
// A stop counts as acted on when the wheels are commanded zero within 3 s of its end; a
// missed one is stopped by the bench and not timed.
//
// The floors, measured in the same run: PocketSphinx's own decode of the same audio (the word
// and 0.3 s after it, deploy/speech.yaml's grammar and phone loop): in one Recognizer::decode
// (batch: no streaming, no endpointing), and the end() of a decode fed in 20 ms pieces (final:
// what is left to do once the utterance is closed); and the plain vendor ping-pong of a 64 B
// sample (pbi-latency-plain-<vendor>, the vendors' own APIs, no PBI code; its round trip is
// two hops).
//
//   BENCH reflex_<stage>_<cond>_{p50,p90,p99,max} N ms   per condition (clean, pink20, ...,
//                                                        gesture, program_start, program_middle,
//                                                        program_end), stops acted on only
//   BENCH reflex_stops_acted_<voice>_<cond> N %          per voice (sim_user_gesture)
//   BENCH reflex_stops_acted_<cond> N %                  all voices
//   BENCH reflex_floor_decode_{batch,final}_<cond>_p50 N ms
//   BENCH reflex_floor_plain_<vendor>_64B_round_trip_p50 N ms
// Targets (issue 30): spoken total p50 <= 150 ms and p99 <= 300 ms, after_event p99 <= 2 ms idle,
// every voice's stops acted on >= 99 %. Exits 1 when the chain never stops the robot, or a
// floor could not be measured.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus/bus.hpp"
#include "flood.hpp"
#include "glove/source.hpp"
#include "hand/msg.hpp"
#include "hand/script.hpp"
#include "messages.hpp"
#include "noise.hpp"
#include "process.hpp"
#include "pair_run.hpp"
#include "scratch.hpp"
#include "speech/recognizer.hpp"
#include "stop_trial.hpp"
#include "synth.hpp"

using namespace pbi;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr const char* kRobot = "cye";  // deploy/robot.yaml's robot_id, deploy/interpret.yaml's first robot
constexpr const char* kProgram = "reflex";  // the program the stops in a running program interrupt
constexpr double kProgramTurn = 1.5;        // s, each of its three turns
constexpr size_t kRate = 16000, kChunk = 320;  // 16 kHz, 20 ms chunks
const std::string kDeploy = std::string(PBI_SOURCE_DIR) + "/deploy/";

// A voice as a figure's name: "espeak:en-us+f3" -> "espeak_en_us_f3".
std::string label(std::string s)
{
    for (char& c : s) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return s;
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// One spoken "stop" in one voice and condition, ready to send.
struct Utterance {
    std::string voice, cond;
    std::vector<int16_t> audio;  // lead, the word, tail
    size_t word_end = 0;         // sample one past the word's last loud frame
};

// What the bench saw of one trial, each an arrival on its own clock.
struct Arrivals {
    std::optional<Clock::time_point> event, request, command, zero, rest;  // event: SpeechEvent or GestureEvent
    std::string heard;  // the first SpeechEvent's words (accepted or not), or the gestures seen
};

// The bench's reading end of every hop, for the trial in progress. Thread-safe.
class Chain {
public:
    explicit Chain(bus::Participant& p)
        : speech_(p.subscriber(bus::topics::kSpeech, [this](const msg::SpeechEvent& e, const bus::SampleInfo&) {
              const auto t = Clock::now();
              std::lock_guard lock(m_);
              if (a_.heard.empty()) {
                  for (const auto& w : e.words()) a_.heard += (a_.heard.empty() ? "" : " ") + w.text();
                  if (!e.accepted()) a_.heard += " (rejected at " + std::to_string(e.confidence()).substr(0, 4) + ")";
              }
              if (e.accepted() && !a_.event) a_.event = t;
          })),
          gestures_(p.subscriber(bus::topics::kGesture, [this](const msg::GestureEvent& g, const bus::SampleInfo&) {
              const auto t = Clock::now();
              if (g.user_id() == bench::kFlooder) return;  // --flood's pointing
              std::lock_guard lock(m_);
              a_.heard += (a_.heard.empty() ? "" : " ") + g.symbol();
              if (g.symbol() == "GP2" && !a_.event) a_.event = t;
          })),
          requests_(p.subscriber(bus::topics::kTaskRequest, [this](const msg::TaskRequest& r, const bus::SampleInfo&) {
              const auto t = Clock::now();
              std::lock_guard lock(m_);
              if (r.robot_id() == kRobot && r.task() == "Stop" && r.source() != "bench" && !a_.request) a_.request = t;
          })),
          commands_(p.subscriber(bus::topics::kPrimitiveCommand, [this](const msg::PrimitiveCommand& c, const bus::SampleInfo&) {
              const auto t = Clock::now();
              std::lock_guard lock(m_);
              if (c.robot_id() == kRobot && c.call().primitive() == "Stop" && !a_.command) a_.command = t;
          })),
          statuses_(p.subscriber(bus::topics::kPrimitiveStatus, [this](const msg::PrimitiveStatus& s, const bus::SampleInfo&) {
              const auto t = Clock::now();
              if (s.robot_id() != kRobot || s.primitive() != "Stop" || s.state() != msg::PRIMITIVE_SUCCEEDED) return;
              std::lock_guard lock(m_);
              if (!a_.zero) a_.zero = t;
              cv_.notify_all();
          })),
          states_(p.subscriber(bus::topics::kRobotState, [this](const msg::RobotState& s, const bus::SampleInfo&) {
              const auto t = Clock::now();
              if (s.robot_id() != kRobot) return;
              std::lock_guard lock(m_);
              turning_ = std::abs(s.velocity().omega()) > 0.2;
              at_rest_ = s.velocity().vx() == 0 && s.velocity().omega() == 0;
              if (at_rest_ && a_.zero && !a_.rest) a_.rest = t;
              cv_.notify_all();
          })),
          tasks_(p.subscriber(bus::topics::kTaskStatus, [this](const msg::ArbitrationStatus& s, const bus::SampleInfo&) {
              if (s.robot_id() != kRobot) return;
              std::lock_guard lock(m_);
              running_ = s.running().empty() ? std::string() : s.running()[0].request_id();
              next_primitive_ = s.running().empty() ? 0 : s.running()[0].next_primitive();
              last_reason_ = s.last_reason();
              cv_.notify_all();
          }))
    {
    }

    // Every writer the bench reads has matched it: pbi-speech, pbi-gesture, pbi-interpret,
    // pbi-arbiter and pbi-robot are on the bus.
    bool wait_for_matched(std::chrono::milliseconds timeout) const
    {
        return speech_.wait_for_matched(1, timeout) && gestures_.wait_for_matched(1, timeout) &&
               requests_.wait_for_matched(1, timeout) &&
               commands_.wait_for_matched(1, timeout) && statuses_.wait_for_matched(1, timeout) &&
               states_.wait_for_matched(1, timeout) && tasks_.wait_for_matched(1, timeout);
    }
    // The arbiter runs request `id` at its primitive `index`, and the robot turns.
    bool wait_running(const std::string& id, std::uint32_t index, std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return running_ == id && next_primitive_ == index && turning_; });
    }
    // The arbiter runs nothing and the robot is at rest.
    bool wait_idle(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return running_.empty() && at_rest_; });
    }
    // The arbiter's last reason contains `text`.
    bool wait_reason(const std::string& text, std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return last_reason_.find(text) != std::string::npos; });
    }
    // A new trial: forget what the last one saw.
    void begin()
    {
        std::lock_guard lock(m_);
        a_ = Arrivals{};
    }
    bool wait_turning(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return turning_; });
    }
    bool wait_zero(Clock::time_point deadline)
    {
        std::unique_lock lock(m_);
        return cv_.wait_until(lock, deadline, [&] { return a_.zero.has_value(); });
    }
    bool wait_rest(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return at_rest_ && (!a_.zero || a_.rest); });
    }
    std::string reason()
    {
        std::lock_guard lock(m_);
        return last_reason_;
    }
    Arrivals arrivals()
    {
        std::lock_guard lock(m_);
        return a_;
    }

private:
    std::mutex m_;
    std::condition_variable cv_;
    Arrivals a_;  // guarded by m_
    bool turning_ = false, at_rest_ = false;  // guarded by m_
    std::string running_, last_reason_;       // guarded by m_: the arbiter's running request
    std::uint32_t next_primitive_ = 0;        // guarded by m_: ... and its primitive
    bus::Subscriber<msg::SpeechEvent> speech_;  // last: their callbacks use the members above
    bus::Subscriber<msg::GestureEvent> gestures_;
    bus::Subscriber<msg::TaskRequest> requests_;
    bus::Subscriber<msg::PrimitiveCommand> commands_;
    bus::Subscriber<msg::PrimitiveStatus> statuses_;
    bus::Subscriber<msg::RobotState> states_;
    bus::Subscriber<msg::ArbitrationStatus> tasks_;
};

// A microphone on pbi/audio: 20 ms chunks at its pace, each sent when its last sample would
// have been captured; between utterances, the room (silence or its noise). Thread-safe.
class Microphone {
public:
    explicit Microphone(bus::Publisher<msg::AudioChunk>& out) : out_(out), thread_([this] { run(); }) {}
    ~Microphone()
    {
        {
            std::lock_guard lock(m_);
            done_ = true;
        }
        thread_.join();
    }
    // The room from now on: `room` over and over.
    void room(std::vector<int16_t> room)
    {
        std::lock_guard lock(m_);
        room_ = std::move(room);
        room_at_ = 0;
    }
    // Sends `u` after what is queued; returns when its word ended, on the bench's clock,
    // once that sample is sent.
    Clock::time_point say(const Utterance& u)
    {
        std::unique_lock lock(m_);
        const uint64_t end = sent_ + queued_.size() + u.word_end;
        queued_.insert(queued_.end(), u.audio.begin(), u.audio.end());
        sent_cv_.wait(lock, [&] { return sent_ >= end || failed_; });
        return last_sent_at_ - std::chrono::microseconds((sent_ - end) * 1'000'000 / kRate);
    }
    // Waits until everything queued was sent, then `seconds` more of the room.
    void wait(double seconds)
    {
        std::unique_lock lock(m_);
        const uint64_t end = sent_ + queued_.size() + static_cast<uint64_t>(seconds * kRate);
        sent_cv_.wait(lock, [&] { return sent_ >= end || failed_; });
    }

private:
    void run()
    {
        const auto t0 = Clock::now();
        const int64_t wall0 =
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        for (uint32_t seq = 0;; ++seq) {
            const uint64_t first = uint64_t{seq} * kChunk;
            std::this_thread::sleep_until(t0 + std::chrono::microseconds((first + kChunk) * 1'000'000 / kRate));
            msg::AudioChunk c;
            std::vector<int16_t> samples(kChunk, 0);
            {
                std::lock_guard lock(m_);
                if (done_) return;
                for (auto& v : samples) {
                    if (!queued_.empty()) {
                        v = queued_.front();
                        queued_.pop_front();
                    } else if (!room_.empty()) {
                        v = room_[room_at_++ % room_.size()];
                    }
                }
            }
            c.source_id("bench-mic");
            c.stamp(wall0 + static_cast<int64_t>(first * 1'000'000'000 / kRate));
            c.seq(seq);
            c.sample_rate_hz(kRate);
            c.channels(1);
            c.samples(std::move(samples));
            const bool ok = static_cast<bool>(out_.write(c));
            const auto t = Clock::now();
            {
                std::lock_guard lock(m_);
                sent_ = first + kChunk;
                last_sent_at_ = t;
                if (!ok) {
                    std::fprintf(stderr, "pbi-bench-reflex: writing pbi/audio failed\n");
                    failed_ = true;
                }
            }
            sent_cv_.notify_all();
        }
    }

    bus::Publisher<msg::AudioChunk>& out_;
    std::mutex m_;
    std::condition_variable sent_cv_;
    std::deque<int16_t> queued_;     // guarded by m_
    std::vector<int16_t> room_;      // guarded by m_
    size_t room_at_ = 0;             // guarded by m_
    uint64_t sent_ = 0;              // guarded by m_: samples sent
    Clock::time_point last_sent_at_;  // guarded by m_
    bool done_ = false, failed_ = false;  // guarded by m_
    std::thread thread_;  // last: it uses the members above
};

// The simulated person of deploy/glove.yaml (user sim-user, seed 7) on pbi/glove at 60 Hz,
// both hands: rest, two closed fists (GP2, the vocabulary's stop), rest.
class Gloves {
public:
    explicit Gloves(bus::Publisher<msg::GloveSample>& out) : out_(out) {}
    // Performs the script with `seed`, every sample sent when its frame is due (stamped so);
    // returns when the gesture ended, the later hand's last GPW frame, on the bench's clock.
    std::optional<Clock::time_point> stop_gesture(std::uint64_t seed)
    {
        auto steps = hand::parse_script({"pause 0.5", "both GPW hold 0.8", "pause 1.5"});
        glove::ScriptSource source(hand::UserProfile::random("sim-user", 7), *steps, hand::SimulatedWorld{}, seed, false);
        int last = -1;
        for (const auto& hand : source.run().truth) {
            for (const auto& w : hand) {
                if (w.symbol == "GPW") last = std::max(last, w.end);
            }
        }
        if (last < 0) return std::nullopt;
        const auto t0 = Clock::now();
        const int64_t wall0 =
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        for (;;) {
            auto next = source.next();
            if (!next || !next->has_value()) break;
            hand::HandSample sample = (*next)->sample;
            const int64_t offset = (*next)->offset_ns;
            std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(offset));
            sample.stamp_ns = wall0 + offset;
            testing::must(out_.write(hand::to_msg(sample)), "pbi/glove");
        }
        return t0 + std::chrono::nanoseconds(static_cast<int64_t>(last) * 1'000'000'000 / 60);
    }

private:
    bus::Publisher<msg::GloveSample>& out_;
};

msg::TaskRequest bench_request(const std::string& id, const std::string& task, int priority,
                               std::vector<msg::PrimitiveCall> prims)
{
    return testing::task_request(id, task).robot(kRobot).priority(priority).primitives(prims).source("bench");
}

void print_stage(const std::string& name, const std::vector<double>& v)
{
    if (v.empty()) return;
    std::printf("BENCH %s_p50 %.2f ms\nBENCH %s_p90 %.2f ms\nBENCH %s_p99 %.2f ms\nBENCH %s_max %.2f ms\n", name.c_str(),
                bench::percentile(v, 0.5), name.c_str(), bench::percentile(v, 0.9), name.c_str(),
                bench::percentile(v, 0.99), name.c_str(), *std::max_element(v.begin(), v.end()));
}

// The plain vendor ping-pong's 64 B round trip, p50 in ms (nullopt: not built or no answer).
std::optional<double> plain_round_trip(const std::string& vendor)
{
    const std::string program = "pbi-latency-plain-" + vendor;
    if (access((testing::bin_dir() + "/" + program).c_str(), X_OK) != 0) return std::nullopt;
    const bench::Figures f = bench::measure_pair(testing::bin_dir(), program, program, 64, 2);
    return f.count > 0 ? std::optional<double>(f.p50 / 1000.0) : std::nullopt;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"pbi-bench-reflex: spoken 'stop' to a still robot, stage by stage, through the main job's services"};
    bool quick = false;
    int trials = 5;
    int gesture_trials = 10;
    int program_trials = 3;
    double flood_rate = 0;
    std::vector<std::string> voices = {"slt", "rms", "awb", "kal16", "espeak:en-us", "espeak:en", "espeak:en-us+f3"};
    std::vector<std::string> conds = {"clean", "pink20"};
    std::string speech_config = kDeploy + "speech.yaml";
    app.add_flag("--quick", quick, "flite slt and kal16, 3 trials each, clean and pink 20 dB (about a minute)");
    app.add_option("--trials", trials, "stops per voice and condition")->capture_default_str();
    app.add_option("--gesture-trials", gesture_trials, "stops by gesture (two fists)")->capture_default_str();
    app.add_option("--program-trials", program_trials,
                   "spoken stops (the first voice, the first condition) at each of the start, middle and end of a "
                   "running program")
        ->capture_default_str();
    app.add_option("--voices", voices, "comma list of flite voices and espeak:<voice>")->delimiter(',')->capture_default_str();
    app.add_option("--conditions", conds, "comma list of clean, pink20, pink10, white20, white10")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option("--flood", flood_rate,
                   "task requests and gestures a second each, flooded beside the spoken and gesture stops as by pbi bench "
                   "overload (5000 there); their figures' conditions end in _flood (0: none)")
        ->capture_default_str();
    app.add_option("--speech-config", speech_config, "pbi-speech's config (to try other endpointing)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    if (quick) {
        voices = {"slt", "kal16"};
        trials = 3;
        gesture_trials = 3;
        program_trials = 1;
    }

    // The corpus: one rendering per voice, scaled to one speech power (a person at one
    // distance from the microphone, so that the room's noise is one level), its noise drawn
    // afresh per trial; the conditions one after the other, each a room of its own, and in
    // each a voice's stops one after the other, as one person speaks to the microphone for a
    // while (the recognizer's live cepstral mean follows the voice).
    std::vector<std::vector<int16_t>> words;
    for (const auto& voice : voices) {
        const auto s = speech::testing::synthesize("stop", voice);
        const auto [a, b] = speech::testing::loud_span(s, 30.0);
        if (a == b) {
            std::fprintf(stderr, "pbi-bench-reflex: voice %s rendered 'stop' as silence\n", voice.c_str());
            return 1;
        }
        words.emplace_back(s.begin() + static_cast<std::ptrdiff_t>(a), s.begin() + static_cast<std::ptrdiff_t>(b));
    }
    constexpr double kSpeechPower = 3000.0 * 3000.0;  // loud frames at 69.5 dB
    for (auto& w : words) {
        const double gain = std::sqrt(kSpeechPower / speech::testing::power_of_loud(w));
        for (auto& v : w) v = static_cast<int16_t>(std::clamp(std::lround(v * gain), -32768L, 32767L));
    }
    std::mt19937 rng(30);
    std::vector<Utterance> corpus;
    std::map<std::string, std::vector<int16_t>> rooms;  // condition -> 4 s of its background
    for (const auto& cond : conds) {
        rooms[cond] = speech::testing::in_condition({}, 4 * kRate, 0, cond, rng, kSpeechPower);
        for (size_t v = 0; v < voices.size(); ++v) {
            for (int k = 0; k < trials; ++k) {
                corpus.push_back({voices[v], cond, speech::testing::in_condition(words[v], 6400, 19200, cond, rng, kSpeechPower),
                                  6400 + words[v].size()});
            }
        }
    }

    // The floors of the recognizer, on the word and 0.3 s after it: PocketSphinx decoding it
    // at once (batch), and finishing it after it was fed in 20 ms pieces (end(): what a
    // streaming decoder must still do once the utterance is closed).
    std::map<std::string, std::vector<double>> batch_ms, final_ms;
    {
        speech::RecognizerConfig rc;
        rc.grammar = kDeploy + "speech/commands.gram";
        rc.extra_dictionary = kDeploy + "speech/extra.dict";
        speech::Recognizer rec(rc);
        for (const auto& u : corpus) {
            const std::vector<int16_t> part(u.audio.begin() + 6400,
                                            u.audio.begin() + static_cast<std::ptrdiff_t>(std::min(u.audio.size(), u.word_end + 4800)));
            auto t = Clock::now();
            rec.decode(part);
            batch_ms[u.cond].push_back(ms(t, Clock::now()));
            rec.begin();
            for (size_t i = 0; i < part.size(); i += kChunk) rec.feed(part.data() + i, std::min(kChunk, part.size() - i));
            t = Clock::now();
            rec.end();
            final_ms[u.cond].push_back(ms(t, Clock::now()));
        }
    }

    const testing::Scratch scratch("bench-reflex");
    const std::string bin = testing::bin_dir();
    auto service = [&](const std::string& name, std::vector<std::string> args) {
        args.insert(args.begin(), bin + "/" + name);
        return std::make_unique<testing::Process>(args, scratch.env());
    };
    auto speech = service("pbi-speech", {"--config", speech_config, "--input", "topic", "--log-level", "warn"});
    auto interpret = service("pbi-interpret", {"--config", kDeploy + "interpret.yaml", "--library",
                                               (scratch.dir() / "programs.pb").string(), "--log-level", "warn"});
    auto arbiter = service("pbi-arbiter", {"--config", kDeploy + "arbiter.yaml", "--log-level", "warn"});
    auto robot = service("pbi-robot", {"--config", kDeploy + "robot.yaml", "--log-level", "warn"});
    // pbi-gesture reads its models relative to the repository's root.
    auto gesture = std::make_unique<testing::Process>(
        std::vector<std::string>{"/bin/sh", "-c",
                                 "cd \"$0\" && exec \"$1\" --config deploy/gesture.yaml --log-level warn", PBI_SOURCE_DIR,
                                 bin + "/pbi-gesture"},
        scratch.env());

    int code = 0;
    std::map<std::string, std::vector<double>> stage;  // "<stage>_<cond>" -> ms
    std::map<std::string, std::pair<int, int>> acted;  // "<voice>_<cond>" and "<cond>" -> acted on, trials
    {
        bus::Participant p(bus::BusConfig::from_env("pbi-bench-reflex"));
        auto mic = p.publisher(bus::topics::kAudio);
        auto glove = p.publisher(bus::topics::kGlove);
        auto requests = p.publisher(bus::topics::kTaskRequest);
        auto status = p.subscriber(bus::topics::kTaskStatus);
        Chain chain(p);
        int id = 0;
        auto turn = [&] {
            chain.begin();
            testing::must(requests.write(bench_request("turn-" + std::to_string(++id), "Turn", 5,
                                                       {bench::turn_call(id % 2 ? 1.0 : -1.0)})),
                          "pbi/task/request");
            return chain.wait_turning(5s);
        };
        auto halt = [&] {
            testing::must(requests.write(bench_request("stop-" + std::to_string(++id), "Stop", 10, {})), "pbi/task/request");
            return chain.wait_rest(5s);
        };
        // Teaches kProgram: three turns of kProgramTurn s, left, right, left.
        auto teach_program = [&] {
            auto send = [&](const msg::TaskRequest& q) { testing::must(requests.write(q), "pbi/task/request"); };
            if (!chain.wait_idle(10s)) return false;
            send(testing::task_request("teach-" + std::to_string(++id), "")
                     .robot(kRobot)
                     .action(msg::TASK_START_PROGRAMMING)
                     .program(kProgram)
                     .source("bench"));
            if (!chain.wait_reason("recording program '" + std::string(kProgram) + "'", 10s)) return false;
            for (double w : {1.0, -1.0, 1.0}) {
                const std::string request = "teach-" + std::to_string(++id);
                send(bench_request(request, "Turn", 5,
                                   {msg::primitive_call("Turn", {msg::scalar_parameter("angular_velocity", w),
                                                                 msg::scalar_parameter("duration", kProgramTurn)})}));
                if (!chain.wait_running(request, 0, 10s) || !chain.wait_idle(10s)) return false;
            }
            send(testing::task_request("teach-" + std::to_string(++id), "")
                     .robot(kRobot)
                     .action(msg::TASK_FINISH_PROGRAMMING)
                     .source("bench"));
            return chain.wait_reason("program '" + std::string(kProgram) + "' stored with 3 primitives", 10s);
        };
        if (!(mic.wait_for_matched(1, 60s) && glove.wait_for_matched(1, 60s) && requests.wait_for_matched(1, 60s) &&
              chain.wait_for_matched(60s) && status.wait_for_matched(1, 60s))) {
            std::fprintf(stderr, "pbi-bench-reflex: the services did not appear on the bus\n");
            return 1;
        }
        Microphone microphone(mic);
        Gloves gloves(glove);
        std::string room = corpus.front().cond;
        microphone.room(rooms[room]);
        microphone.wait(1.0);

        auto flood_requests = p.publisher(bus::topics::kTaskRequest);
        auto flood_gestures = p.publisher(bus::topics::kGesture);
        std::unique_ptr<bench::Flood> flood;  // beside the spoken and gesture stops, with --flood
        // One trial: the robot turning, then the stop performed; false when the robot did not
        // turn or the bench could not stop it.
        auto trial = [&](const std::string& who, const std::string& stop_cond,
                         const std::function<Clock::time_point()>& perform, bool timed, const std::function<bool()>& motion) {
            if (!motion()) {
                std::fprintf(stderr, "pbi-bench-reflex: the robot did not move (request %d)\n", id);
                return false;
            }
            const auto end = perform();
            const bool zero = chain.wait_zero(end + 3s);
            const bool rest = zero ? chain.wait_rest(5s) : halt();
            const Arrivals a = chain.arrivals();
            if (!timed) return rest;
            const std::string cond = flood ? stop_cond + "_flood" : stop_cond;
            for (const std::string& key : {label(who) + "_" + cond, cond}) {
                acted[key].first += zero;
                acted[key].second += 1;
            }
            if (!zero) {
                std::fprintf(stderr, "pbi-bench-reflex: missed stop, %s %s, heard '%s'\n", who.c_str(), cond.c_str(),
                             a.heard.c_str());
            } else {
                auto add = [&](const char* name, const std::optional<Clock::time_point>& from,
                               const std::optional<Clock::time_point>& to) {
                    if (from && to) stage[std::string(name) + "_" + cond].push_back(ms(*from, *to));
                };
                add("recognize", end, a.event);
                add("interpret", a.event, a.request);
                add("arbiter", a.request, a.command);
                add("robot", a.command, a.zero);
                add("brake", a.zero, a.rest);
                add("after_event", a.event, a.zero);
                add("total", end, a.zero);
            }
            if (!rest) std::fprintf(stderr, "pbi-bench-reflex: the robot did not come to rest after a stop\n");
            return rest;
        };

        // Proof that the whole chain is connected (pbi-interpret's writer to the arbiter
        // among them, which the bench cannot see): a spoken stop that stops the robot. Not
        // timed; each utterance of the first room in turn until one is acted on.
        bool connected = false;
        for (size_t k = 0; !connected && k < corpus.size() && corpus[k].cond == room; ++k) {
            if (!trial(corpus[k].voice, room, [&] { return microphone.say(corpus[k]); }, false, turn)) break;
            connected = chain.arrivals().zero.has_value();
        }
        if (!connected) {
            std::fprintf(stderr, "pbi-bench-reflex: no spoken stop stopped the robot\n");
            return 1;
        }
        if (flood_rate > 0) flood = std::make_unique<bench::Flood>(flood_requests, flood_gestures, kRobot, flood_rate, flood_rate);
        for (const auto& u : corpus) {
            if (u.cond != room) {
                // A new room: its noise for longer than the VAD's floor window before a word.
                room = u.cond;
                microphone.room(rooms[room]);
                microphone.wait(5.0);
            }
            if (!trial(u.voice, u.cond, [&] { return microphone.say(u); }, true, turn)) {
                code = 1;
                break;
            }
        }
        // The stop by gesture, the microphone in the last room.
        for (int k = 0; code == 0 && k < gesture_trials; ++k) {
            const bool ok = trial("sim_user", "gesture", [&] {
                const auto end = gloves.stop_gesture(static_cast<std::uint64_t>(100 + k));
                return end ? *end : Clock::now();
            }, true, turn);
            if (!ok) code = 1;
        }
        flood.reset();  // the program is taught on an idle robot, which the flood's Vacuums would keep busy
        // Spoken stops in a running program: taught once (three turns, each recorded as it
        // succeeds), then run for each trial and stopped at its first, second or last
        // primitive. The utterances of the first voice in the first condition, in that room.
        if (code == 0 && program_trials > 0) {
            microphone.room(rooms[conds.front()]);
            microphone.wait(5.0);
            if (!teach_program()) {
                std::fprintf(stderr, "pbi-bench-reflex: the program was not stored: %s\n", chain.reason().c_str());
                code = 1;
            }
        }
        const char* positions[] = {"program_start", "program_middle", "program_end"};
        for (int k = 0; code == 0 && k < 3 * program_trials; ++k) {
            const std::uint32_t index = static_cast<std::uint32_t>(k % 3);
            const Utterance& u = corpus[static_cast<size_t>(k / 3) % static_cast<size_t>(std::max(1, trials))];
            auto run_program = [&] {
                chain.begin();
                const std::string request = "program-" + std::to_string(++id);
                testing::must(requests.write(testing::task_request(request, "")
                                                 .robot(kRobot)
                                                 .action(msg::TASK_EXECUTE_PROGRAM)
                                                 .program(kProgram)
                                                 .priority(5)
                                                 .source("bench")),
                              "pbi/task/request");
                return chain.wait_running(request, index, 10s);
            };
            if (!trial(u.voice, positions[index], [&] { return microphone.say(u); }, true, run_program)) code = 1;
        }
    }
    for (auto* s : {&speech, &interpret, &arbiter, &robot, &gesture}) {
        (*s)->signal(SIGTERM);
        (*s)->wait(10s);
    }

    std::vector<std::string> printed = conds;
    if (gesture_trials > 0) printed.push_back("gesture");
    if (flood_rate > 0) {
        for (auto& c : printed) c += "_flood";
    }
    if (program_trials > 0) printed.insert(printed.end(), {"program_start", "program_middle", "program_end"});
    for (const auto& cond : printed) {
        for (const char* name : {"recognize", "interpret", "arbiter", "robot", "brake", "after_event", "total"}) {
            print_stage(std::string("reflex_") + name + "_" + cond, stage[std::string(name) + "_" + cond]);
        }
    }
    for (const auto& cond : conds) {
        std::printf("BENCH reflex_floor_decode_batch_%s_p50 %.2f ms\nBENCH reflex_floor_decode_final_%s_p50 %.2f ms\n",
                    cond.c_str(), bench::percentile(batch_ms[cond], 0.5), cond.c_str(), bench::percentile(final_ms[cond], 0.5));
    }
    for (const auto& [key, n] : acted) {
        std::printf("BENCH reflex_stops_acted_%s %.1f %%\n", key.c_str(), 100.0 * n.first / std::max(1, n.second));
    }
    bool floor = false;
    for (const std::string vendor : {"fastdds", "cyclonedds"}) {
        if (const auto rt = plain_round_trip(vendor)) {
            std::printf("BENCH reflex_floor_plain_%s_64B_round_trip_p50 %.3f ms\n", vendor.c_str(), *rt);
            floor = true;
        }
    }
    if (!floor) {
        std::fprintf(stderr, "pbi-bench-reflex: no plain vendor ping-pong answered (pbi-latency-plain-<vendor>)\n");
        code = 1;
    }
    return code;
}
