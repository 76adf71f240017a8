#include "user/person.hpp"

#include <algorithm>
#include <cmath>

namespace pbi::user {

namespace {

constexpr std::int64_t kFrameNs = 1'000'000'000 / 60;  // glove frames, per hand

// Rests the hands for `seconds` (a "pause" step).
hand::ScriptStep pause_step(double seconds)
{
    hand::ScriptStep s;
    s.kind = hand::ScriptStep::Kind::kPause;
    s.seconds = seconds;
    s.left = s.right = true;
    s.text = "pause";
    return s;
}

}  // namespace

Person::Person(PersonOptions options, Voice& voice, GloveSink glove, AudioSink audio, Observer observe, Now now,
               WaitUntil wait_until)
    : options_(std::move(options)), profile_(hand::UserProfile::random(options_.user_id, options_.seed)),
      voice_(voice), glove_(std::move(glove)), audio_(std::move(audio)), observe_(std::move(observe)),
      now_(std::move(now)), wait_until_(std::move(wait_until)), rng_(options_.seed), perform_seed_(options_.seed)
{
}

hand::ScriptRun Person::rest(double seconds)
{
    return hand::perform_script(profile_, {pause_step(seconds)}, options_.world, ++perform_seed_);
}

bool Person::stream(const hand::ScriptRun& run, const std::vector<std::int16_t>& speech, double speech_at)
{
    if (t0_ == 0) t0_ = now_();
    std::normal_distribution<double> unit(0.0, 1.0);
    const long speech_start = audio_samples_ + static_cast<long>(speech_at * options_.sample_rate);
    for (int f = 0; f < run.frames(); ++f) {
        const std::int64_t due = t0_ + frames_ * kFrameNs;
        if (!wait_until_(due)) return false;
        const std::int64_t stamp = std::max(due, now_());
        for (int h = 0; h < 2; ++h) {
            hand::HandSample s;
            s.side = h == 0 ? hand::Side::kLeft : hand::Side::kRight;
            s.user_id = options_.user_id;
            s.seq = seq_[h]++;
            s.stamp_ns = stamp;
            s.angles = run.readings[static_cast<std::size_t>(h)][static_cast<std::size_t>(f)].angles;
            s.wrist = run.readings[static_cast<std::size_t>(h)][static_cast<std::size_t>(f)].wrist;
            glove_(s);
        }
        ++frames_;
        // The microphone's samples up to this frame's end, speech over room noise.
        const long until = (frames_ * options_.sample_rate) / 60;
        std::vector<std::int16_t> chunk;
        chunk.reserve(static_cast<std::size_t>(until - audio_samples_));
        for (; audio_samples_ < until; ++audio_samples_) {
            double v = options_.noise_rms > 0 ? options_.noise_rms * unit(rng_) : 0.0;
            const long k = audio_samples_ - speech_start;
            if (k >= 0 && k < static_cast<long>(speech.size())) v += speech[static_cast<std::size_t>(k)];
            chunk.push_back(static_cast<std::int16_t>(std::clamp(v, -32768.0, 32767.0)));
        }
        audio_(chunk);
    }
    return true;
}

std::string Person::run(const std::vector<ScenarioStep>& steps)
{
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const ScenarioStep& step = steps[i];
        if (on_step) on_step(i + 1, step.text);
        const std::string where = "step " + std::to_string(i + 1) + " '" + step.text + "'";
        std::vector<std::int16_t> speech;
        if (!step.speech.empty()) {
            auto said = voice_.say(step.speech);
            if (!said) return where + ": " + said.error().message();
            speech = std::move(*said);
        }
        switch (step.kind) {
        case ScenarioStep::Kind::kHands: {
            hand::ScriptRun run = hand::perform_script(profile_, {step.hands}, options_.world, ++perform_seed_);
            // The speech may outlast the gesture: the hands rest until it is over.
            const double spoken = step.speech_after + static_cast<double>(speech.size()) / options_.sample_rate;
            if (!speech.empty() && spoken > run.frames() / 60.0) {
                hand::ScriptRun tail = rest(spoken - run.frames() / 60.0 + 0.2);
                for (int h = 0; h < 2; ++h) {
                    auto& r = run.readings[static_cast<std::size_t>(h)];
                    const auto& t = tail.readings[static_cast<std::size_t>(h)];
                    r.insert(r.end(), t.begin(), t.end());
                }
            }
            if (!stream(run, speech, step.speech_after)) return "stopped";
            break;
        }
        case ScenarioStep::Kind::kSay: {
            const double seconds = step.speech_after + static_cast<double>(speech.size()) / options_.sample_rate + 0.6;
            if (!stream(rest(seconds), speech, step.speech_after)) return "stopped";
            break;
        }
        case ScenarioStep::Kind::kObstacle:
            if (!on_obstacle) return where + ": this person cannot reach a simulated room";
            on_obstacle(step);
            break;
        case ScenarioStep::Kind::kWait: {
            const Observation start = observe_(step.condition.robot);
            const std::int64_t deadline = now_() + static_cast<std::int64_t>(step.condition.timeout * 1e9);
            while (!holds(step.condition, observe_(step.condition.robot), start)) {
                if (now_() > deadline) {
                    return where + ": not within " + std::to_string(static_cast<int>(step.condition.timeout)) + " s";
                }
                if (!stream(rest(0.25), {}, 0)) return "stopped";
            }
            break;
        }
        }
    }
    return "";
}

}  // namespace pbi::user
