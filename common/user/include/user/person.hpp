// A simulated person performing a scenario in real time: both gloves at 60 Hz and a
// microphone at 16 kHz (room noise between utterances), with no DDS here: samples go to
// sinks and what the person sees comes from an observer. pbi-user wires them to the bus.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hand/sample.hpp"
#include "hand/script.hpp"
#include "hand/simulator.hpp"
#include "user/scenario.hpp"
#include "user/voice.hpp"

namespace pbi::user {

struct PersonOptions {
    std::string user_id = "sim-user";
    std::uint64_t seed = 7;
    hand::SimulatedWorld world;
    double noise_rms = 30;  // room noise on the microphone, 16-bit units
    int sample_rate = 16000;
};

class Person {
public:
    using GloveSink = std::function<void(const hand::HandSample&)>;
    using AudioSink = std::function<void(const std::vector<std::int16_t>&)>;
    // What the person sees of a robot: "" is the person's own robot, else a robot_id.
    using Observer = std::function<Observation(const std::string& robot)>;
    using Now = std::function<std::int64_t()>;  // ns since the Unix epoch
    // Sleeps until the given time; false when the person must stop (a signal).
    using WaitUntil = std::function<bool(std::int64_t)>;

    Person(PersonOptions options, Voice& voice, GloveSink glove, AudioSink audio, Observer observe, Now now,
           WaitUntil wait_until);
    // Performs the steps in order. Returns "" at the end, "stopped" on a signal, or why the
    // scenario failed ("step 7 'wait until bumper': not within 60 s").
    std::string run(const std::vector<ScenarioStep>& steps);
    // Where `place box` / `remove box` steps go (the simulated room); unset: refused.
    std::function<void(const ScenarioStep&)> on_obstacle;
    // Called before each step with its number (1-based) and text.
    std::function<void(std::size_t, const std::string&)> on_step;

private:
    // Streams `frames` of both hands (and `speech` from `speech_at` s) at real time.
    bool stream(const hand::ScriptRun& run, const std::vector<std::int16_t>& speech, double speech_at);
    hand::ScriptRun rest(double seconds);

    PersonOptions options_;
    hand::UserProfile profile_;
    Voice& voice_;
    GloveSink glove_;
    AudioSink audio_;
    Observer observe_;
    Now now_;
    WaitUntil wait_until_;
    std::mt19937_64 rng_;
    std::uint64_t perform_seed_;
    std::int64_t t0_ = 0;      // when the first frame went out
    long frames_ = 0;          // glove frames sent (per hand)
    long audio_samples_ = 0;   // microphone samples sent
    std::uint32_t seq_[2] = {0, 0};
};

}  // namespace pbi::user
