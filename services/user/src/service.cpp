#include "user_service/service.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "bus/topics.hpp"
#include "hand/msg.hpp"
#include "user/person.hpp"
#include "user_service/bus_adapter.hpp"

namespace pbi::user_service {

namespace {

std::int64_t wall_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// The folder of the rendered utterances, removed on every way out.
class Scratch {
public:
    Scratch()
        : path_((std::filesystem::temp_directory_path() / ("pbi-user-" + std::to_string(::getpid()))).string())
    {
    }
    ~Scratch()
    {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    const std::string& path() const { return path_; }

private:
    const std::string path_;
};

user::PersonOptions person_options(const UserConfig& config)
{
    user::PersonOptions options;
    options.user_id = config.user_id;
    options.seed = static_cast<std::uint64_t>(config.user_seed);
    options.noise_rms = config.noise_rms;
    const auto& t = config.transmitter;
    options.world.configured.position = Eigen::Vector3d(t[0], t[1], t[2]);
    options.world.configured.yaw = t[3];
    const auto& e = config.transmitter_error;
    options.world.transmitter_error = Eigen::Vector3d(e[0], e[1], e[2]);
    return options;
}

}  // namespace

UserService::UserService(const UserConfig& config, bus::Participant& participant, bool stay)
    : config_(config), participant_(participant), stay_(stay)
{
}

int UserService::run(app::ShutdownSignal& stop)
{
    const Scratch scratch;
    user::Voice voice(config_.voice, scratch.path());
    for (const auto& s : config_.steps) {  // render every utterance before the first sample
        if (stop.wait_for(std::chrono::nanoseconds(0)) != 0) {  // a signal while rendering: stop
            return kDone;
        }
        if (s.speech.empty()) continue;
        if (auto said = voice.say(s.speech); !said) {
            throw app::ConfigError(said.error().message());
        }
    }

    auto glove = participant_.publisher(bus::topics::kGlove);
    auto audio = participant_.publisher(bus::topics::kAudio);
    Sightings seen;
    // What the person sees, noted on the middleware's threads (Sightings is thread-safe).
    const auto note = [&seen](const auto& sample, const bus::SampleInfo& i) {
        if (i.valid_data) seen.note(sample);
    };
    auto states = participant_.subscriber(bus::topics::kRobotState, note);
    auto status = participant_.subscriber(bus::topics::kTaskStatus, note);
    auto suggestions = participant_.subscriber(bus::topics::kSuggestion, note);
    MicrophoneChunks microphone(config_.microphone);
    user::Person person(
        person_options(config_), voice,
        [&](const hand::HandSample& s) {
            if (auto st = glove.write(hand::to_msg(s)); !st) spdlog::warn("pbi/glove: {}", st.error().message());
        },
        [&](const std::vector<std::int16_t>& samples) {
            const msg::AudioChunk chunk = microphone.next(samples, wall_ns());
            if (auto st = audio.write(chunk); !st) spdlog::warn("pbi/audio: {}", st.error().message());
        },
        [&](const std::string& robot) { return seen.of(robot.empty() ? config_.robot_id : robot); }, wall_ns,
        [&](std::int64_t t) {
            const std::int64_t d = t - wall_ns();
            return stop.wait_for(std::chrono::nanoseconds(std::max<std::int64_t>(d, 0))) == 0;
        });
    // Nobody hears a person before the recognizers listen: wait for a reader of each stream.
    const auto listen = std::chrono::duration_cast<bus::Timeout>(std::chrono::duration<double>(config_.listen_timeout));
    if (config_.listen_timeout > 0 && (!glove.wait_for_matched(1, listen) || !audio.wait_for_matched(1, listen))) {
        std::cerr << "pbi-user: nobody listens on pbi/glove and pbi/audio within " << config_.listen_timeout
                  << " s (are pbi-gesture and pbi-speech running?)\n";
        return kTimedOut;
    }
    auto obstacles = participant_.publisher(bus::topics::kSimObstacle);
    person.on_obstacle = [&](const user::ScenarioStep& s) {
        if (auto st = obstacles.write(to_obstacle(s, wall_ns())); !st) spdlog::warn("pbi/sim/obstacle: {}", st.error().message());
    };
    person.on_step = [](std::size_t n, const std::string& text) {
        spdlog::info("step {}: {}", n, text);
        std::printf("STEP %zu %s\n", n, text.c_str());
        std::fflush(stdout);
    };
    std::string why = person.run(config_.steps);
    if (why.empty()) {  // the scenario is over (with --stay the person stays on)
        std::printf("DONE\n");
        std::fflush(stdout);
        if (stay_) why = person.run(rest_until_signal());
    }
    if (why == "stopped") why.clear();
    if (!why.empty()) {
        std::cerr << "pbi-user: " << why << "\n";
        return kTimedOut;
    }
    return kDone;
}

}  // namespace pbi::user_service
