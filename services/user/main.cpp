// pbi-user: a simulated person who performs a scenario (deploy/scenarios/*.yaml) with
// both gloves and a voice, watching the robot to know when to act.
//
// Writes pbi/glove (GloveSample, 60 Hz per hand) and pbi/audio (AudioChunk, 16 kHz mono,
// room noise between utterances; pbi-speech with `input: topic` decodes it).
// Writes pbi/sim/obstacle for `place box` / `remove box` (what the person puts in the room).
// Reads pbi/robot/state, pbi/task/status and pbi/intention/suggestion for `wait until`
// (of the config's robot_id, or of the robot a `wait on ROBOT until` names).
// Before the first sample: the scenario is parsed and every utterance rendered (flite).
// Prints DONE at the scenario's end and exits 0 (with --stay it rests on until a signal);
// 1 if a wait timed out,
// 2 on a bad configuration or scenario (one line naming file, line, step).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "hand/msg.hpp"
#include "user/person.hpp"

using namespace pbi;

namespace {

struct UserConfig {
    std::string user_id = "sim-user";
    int user_seed = 7;
    std::string robot_id = "cye";        // the robot the person watches
    std::string voice = "slt";            // flite voice
    std::string microphone = "sim-user-mic";  // AudioChunk.source_id
    double noise_rms = 30;
    std::vector<double> transmitter = {-0.5, -1.5, 0.9, 0.0};
    std::vector<double> transmitter_error = {0.01, -0.005, 0.0};
    std::string scenario;                 // a file with `steps:`, relative to this config
    std::vector<std::string> steps;       // read from the scenario file
    double listen_timeout = 30;           // s to wait for pbi-gesture and pbi-speech to listen
    std::string log_level = "info";
};

// `scenario_override` (from --scenario) is relative to the working directory.
UserConfig load(const std::string& path, const std::string& scenario_override)
{
    UserConfig c;
    app::ConfigFile f(path);
    f.read("user_id", c.user_id);
    f.read("user_seed", c.user_seed, {.min = 0});
    f.read("robot_id", c.robot_id);
    f.read("voice", c.voice);
    f.read("microphone", c.microphone);
    f.read("noise_rms", c.noise_rms, {.min = 0, .max = 10000});
    f.read("transmitter", c.transmitter);
    f.read("transmitter_error", c.transmitter_error);
    if (scenario_override.empty()) {
        f.require("scenario", c.scenario);
    } else {
        f.read("scenario", c.scenario);
    }
    f.read("listen_timeout", c.listen_timeout, {.min = 0, .max = 3600});
    f.read("log_level", c.log_level);
    f.reject_unknown();
    if (c.transmitter.size() != 4) throw app::ConfigError(f.where("transmitter") + "expected [x, y, z, yaw]");
    if (c.transmitter_error.size() != 3) throw app::ConfigError(f.where("transmitter_error") + "expected [x, y, z]");
    std::filesystem::path scenario = scenario_override.empty() ? c.scenario : scenario_override;
    if (scenario.is_relative() && scenario_override.empty()) scenario = std::filesystem::path(path).parent_path() / scenario;
    c.scenario = scenario.string();
    app::ConfigFile s(c.scenario);
    s.require("steps", c.steps);
    s.reject_unknown();
    auto parsed = user::parse_scenario(c.steps);
    if (!parsed) throw app::ConfigError(s.where("steps") + parsed.error().message());
    return c;
}

std::int64_t wall_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal shutdown;
    CLI::App cli("pbi-user: a simulated person performing a scenario with gloves and voice", "pbi-user");
    std::string config_path, scenario, log_level;
    bool stay = false;
    cli.add_option("-c,--config", config_path, "Config file, e.g. deploy/user.yaml")->required();
    cli.add_option("--scenario", scenario, "Scenario file instead of the config's");
    cli.add_flag("--stay", stay, "At the scenario's end keep resting (and sending room noise) until a signal");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
    CLI11_PARSE(cli, argc, argv);

    UserConfig config;
    std::vector<user::ScenarioStep> steps;
    try {
        config = load(config_path, scenario);
        steps = std::move(*user::parse_scenario(config.steps));
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-user", config.log_level);
    } catch (const std::exception& e) {
        std::cerr << "pbi-user: " << e.what() << "\n";
        return 2;
    }

    user::PersonOptions options;
    options.user_id = config.user_id;
    options.seed = static_cast<std::uint64_t>(config.user_seed);
    options.noise_rms = config.noise_rms;
    options.world.configured.position = Eigen::Vector3d(config.transmitter[0], config.transmitter[1], config.transmitter[2]);
    options.world.configured.yaw = config.transmitter[3];
    options.world.transmitter_error =
        Eigen::Vector3d(config.transmitter_error[0], config.transmitter_error[1], config.transmitter_error[2]);
    const std::string scratch = (std::filesystem::temp_directory_path() / ("pbi-user-" + std::to_string(::getpid()))).string();
    user::Voice voice(config.voice, scratch);
    for (const auto& s : steps) {  // render every utterance before the first sample
        if (shutdown.wait_for(std::chrono::nanoseconds(0)) != 0) {  // a signal while rendering: stop
            std::error_code ec;
            std::filesystem::remove_all(scratch, ec);
            return 0;
        }
        if (s.speech.empty()) continue;
        if (auto said = voice.say(s.speech); !said) {
            std::cerr << "pbi-user: " << said.error().message() << "\n";
            return 2;
        }
    }

    int code = 0;
    {
        bus::Participant participant(bus::BusConfig::from_env("pbi-user"));
        auto glove = participant.publisher(bus::topics::kGlove);
        auto audio = participant.publisher(bus::topics::kAudio);
        std::mutex m;
        std::map<std::string, user::Observation> seen;  // by robot_id, guarded by m
        auto states = participant.subscriber(bus::topics::kRobotState, [&](const msg::RobotState& s, const bus::SampleInfo& i) {
            if (!i.valid_data) return;
            std::lock_guard lock(m);
            user::Observation& o = seen[s.robot_id()];
            o.robot_known = true;
            o.x = s.pose().x();
            o.y = s.pose().y();
            if (s.bumper() && !o.bumper) ++o.bumps;
            o.bumper = s.bumper();
            o.vacuum_on = s.vacuum_on();
        });
        auto status = participant.subscriber(bus::topics::kTaskStatus, [&](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
            if (!i.valid_data) return;
            std::lock_guard lock(m);
            user::Observation& o = seen[s.robot_id()];
            o.arbiter_known = true;
            o.task_running = !s.running().empty();
            o.running_program = s.running().empty() ? std::string() : s.running()[0].program_name();
        });
        auto suggestions = participant.subscriber(bus::topics::kSuggestion, [&](const msg::Suggestion& s, const bus::SampleInfo& i) {
            if (!i.valid_data) return;
            std::lock_guard lock(m);
            ++seen[s.robot_id()].suggestions;
        });
        std::uint32_t audio_seq = 0;
        std::int64_t audio_time = 0;
        user::Person person(
            options, voice,
            [&](const hand::HandSample& s) {
                if (auto st = glove.write(hand::to_msg(s)); !st) spdlog::warn("pbi/glove: {}", st.message);
            },
            [&](const std::vector<std::int16_t>& samples) {
                msg::AudioChunk c;
                c.source_id(config.microphone);
                if (audio_time == 0) audio_time = wall_ns();
                c.stamp(audio_time);
                audio_time += static_cast<std::int64_t>(samples.size()) * 1'000'000'000 / 16000;
                c.seq(audio_seq++);
                c.sample_rate_hz(16000);
                c.channels(1);
                c.samples(samples);
                if (auto st = audio.write(c); !st) spdlog::warn("pbi/audio: {}", st.message);
            },
            [&](const std::string& robot) {
                std::lock_guard lock(m);
                return seen[robot.empty() ? config.robot_id : robot];
            },
            wall_ns,
            [&](std::int64_t t) {
                const std::int64_t d = t - wall_ns();
                return shutdown.wait_for(std::chrono::nanoseconds(std::max<std::int64_t>(d, 0))) == 0;
            });
        // Nobody hears a person before the recognisers listen: wait for a reader of each stream.
        const auto listen = std::chrono::duration_cast<bus::Timeout>(std::chrono::duration<double>(config.listen_timeout));
        if (config.listen_timeout > 0 && (!glove.wait_for_matched(1, listen) || !audio.wait_for_matched(1, listen))) {
            std::cerr << "pbi-user: nobody listens on pbi/glove and pbi/audio within " << config.listen_timeout
                      << " s (are pbi-gesture and pbi-speech running?)\n";
            return 1;
        }
        auto obstacles = participant.publisher(bus::topics::kSimObstacle);
        person.on_obstacle = [&](const user::ScenarioStep& s) {
            msg::SimObstacle o;
            o.obstacle_id(s.obstacle_id);
            o.stamp(wall_ns());
            o.present(s.present);
            o.x_min(s.box[0]);
            o.y_min(s.box[1]);
            o.x_max(s.box[2]);
            o.y_max(s.box[3]);
            if (auto st = obstacles.write(o); !st) spdlog::warn("pbi/sim/obstacle: {}", st.message);
        };
        person.on_step = [](std::size_t n, const std::string& text) {
            spdlog::info("step {}: {}", n, text);
            std::printf("STEP %zu %s\n", n, text.c_str());
            std::fflush(stdout);
        };
        std::string why = person.run(steps);
        if (why.empty()) {  // the scenario is over (with --stay the person stays on)
            std::printf("DONE\n");
            std::fflush(stdout);
        }
        if (why.empty() && stay) {
            std::vector<user::ScenarioStep> rest(1);
            rest[0].kind = user::ScenarioStep::Kind::kWait;
            rest[0].condition.kind = user::Condition::Kind::kRunning;
            rest[0].condition.program = "\x01never";
            rest[0].condition.timeout = 1e9;
            rest[0].text = "rest";
            why = person.run(rest);
        }
        if (why == "stopped") why.clear();
        if (!why.empty()) {
            std::cerr << "pbi-user: " << why << "\n";
            code = 1;
        }
    }
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
    return code;
}
