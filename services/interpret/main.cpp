// pbi-interpret: interpretation (thesis 5.2). Speech and gesture events become prioritized
// TaskRequests through the semantics database; what was understood, or why not, goes out
// on pbi/interpretation. It is also the program library's one writer: ProgramCommands in,
// the file on disk, pbi/program/library out. Logic in common/interpretation (no DDS).
#include <poll.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <type_traits>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "bus_adapter.hpp"
#include "gesture_gate.hpp"
#include "intention_seam.hpp"
#include "monitor_seam.hpp"
#include "interpretation/interpreter.hpp"
#include "interpretation/library_keeper.hpp"
#include "store/library.hpp"

using namespace pbi;
namespace fs = std::filesystem;

namespace {

// Finite but impossible values of a sample (the non-finite ones are refused before this).
template <class T>
std::optional<std::string> absurd(const T&)
{
    return std::nullopt;
}
// Speech: word times that end before they start or lie more than a minute outside their
// utterance, confidences outside [0, 1].
std::optional<std::string> absurd(const msg::SpeechEvent& e)
{
    constexpr int64_t kSlack = 60'000'000'000;
    if (e.end_time() < e.start_time()) {
        return "end_time " + std::to_string(e.end_time()) + " before start_time " + std::to_string(e.start_time());
    }
    if (e.confidence() < 0 || e.confidence() > 1) {
        return "confidence " + std::to_string(e.confidence()) + " outside [0, 1]";
    }
    for (std::size_t i = 0; i < e.words().size(); ++i) {
        const auto& w = e.words()[i];
        const std::string at = "words[" + std::to_string(i) + "]";
        if (w.end_time() < w.start_time()) {
            return at + ".end_time " + std::to_string(w.end_time()) + " before its start_time " + std::to_string(w.start_time());
        }
        if (w.start_time() < e.start_time() - kSlack || w.end_time() > e.end_time() + kSlack) {
            return at + " times [" + std::to_string(w.start_time()) + ", " + std::to_string(w.end_time()) +
                   "] far outside the utterance [" + std::to_string(e.start_time()) + ", " + std::to_string(e.end_time()) + "]";
        }
        if (w.confidence() < 0 || w.confidence() > 1) {
            return at + ".confidence " + std::to_string(w.confidence()) + " outside [0, 1]";
        }
    }
    return std::nullopt;
}

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// $XDG_DATA_HOME/pbi/programs.pb, else ~/.local/share/pbi/programs.pb.
fs::path default_library()
{
    if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) {
        return fs::path(x) / "pbi" / "programs.pb";
    }
    const char* home = std::getenv("HOME");
    return fs::path(home && *home ? home : ".") / ".local" / "share" / "pbi" / "programs.pb";
}

// Intention recognition plugs in here (intention_seam.hpp): common/intention's Monitor
// (monitor_seam.hpp), or nothing when `intention.enable` is false.
std::unique_ptr<interpret_service::IntentionSeam> make_intention(const interpret_service::IntentionConfig& config,
                                                                 interpret_service::IntentionOutputs& out)
{
    if (!config.enable) {
        return std::make_unique<interpret_service::IntentionSeam>();
    }
    return std::make_unique<interpret_service::MonitorSeam>(config, out);
}

struct Service {
    interpretation::Interpreter& interp;
    interpretation::LibraryKeeper& keeper;
    interpret_service::IntentionSeam& intention;
};

void handle(Service& s, interpret_service::Inbound& item, int64_t now)
{
    if (auto* e = std::get_if<msg::SpeechEvent>(&item)) {
        s.interp.on_speech(*e, now);
    } else if (auto* g = std::get_if<msg::GestureEvent>(&item)) {
        s.interp.on_gesture(*g, now);
    } else if (auto* q = std::get_if<msg::Suggestion>(&item)) {
        s.interp.on_suggestion(*q);
    } else if (auto* c = std::get_if<msg::ProgramCommand>(&item)) {
        spdlog::info("program_command id={} action={} program={} source={}", c->command_id(), static_cast<int>(c->action()),
                     c->target().name(), c->source());
        s.keeper.on_command(*c, now);
        s.intention.on_library(s.keeper.library().programs());
    } else if (auto* a = std::get_if<msg::ArbitrationStatus>(&item)) {
        s.interp.on_task_status(*a);
        s.intention.on_task_status(*a);
    } else if (auto* r = std::get_if<msg::RobotState>(&item)) {
        s.intention.on_robot_state(*r);
    } else if (auto* answer = std::get_if<msg::SuggestionResponse>(&item)) {
        s.intention.on_response(*answer);
    } else {
        s.intention.on_primitive_status(std::get<msg::PrimitiveStatus>(item));
    }
}

void log_gesture_drops(const interpret_service::GestureGate& gate, const char* what)
{
    spdlog::warn("{} gestures_received={} gestures_dropped={} over_rate={} lane_full={} users={} reason=\"more than {} "
                 "gesture events a second from one user (bursts of {}) or {} waiting: the excess is dropped\"",
                 what, gate.received(), gate.dropped(), gate.dropped_rate(), gate.dropped_full(), gate.users(),
                 gate.config().rate, gate.config().burst, gate.config().lane);
}

int run(app::ShutdownSignal& stop, Service& s, interpret_service::Inbox& inbox, interpret_service::GestureGate& gate,
        std::atomic<std::size_t>& gestures_waiting)
{
    pollfd fds[2] = {{stop.fd(), POLLIN, 0}, {inbox.fd(), POLLIN, 0}};
    constexpr int64_t kMaxWait = 100'000'000;  // the intention seam ticks at least at 10 Hz
    for (;;) {
        const int64_t now = now_ns();
        const int64_t wait = std::clamp<int64_t>(s.interp.next_deadline() - now, 0, kMaxWait);
        const timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
        if (::ppoll(fds, 2, &ts, nullptr) < 0 && errno != EINTR) {
            throw std::system_error(errno, std::generic_category(), "ppoll");
        }
        if (fds[0].revents & POLLIN) {
            return stop.wait_for(std::chrono::nanoseconds(0));
        }
        if (fds[1].revents & POLLIN) {
            for (auto& item : inbox.drain()) {
                if (std::holds_alternative<msg::GestureEvent>(item)) gestures_waiting.fetch_sub(1, std::memory_order_relaxed);
                try {
                    handle(s, item, now_ns());
                } catch (const std::exception& e) {  // a malformed sample never ends the service
                    spdlog::error("sample failed reason={}", app::quoted(e.what()));
                }
            }
        }
        s.interp.tick(now_ns());
        s.intention.tick(now_ns());
        if (gate.log_due(std::chrono::steady_clock::now())) {
            log_gesture_drops(gate, "overload");
        }
    }
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-interpret: speech and gesture in, prioritized TaskRequests out (semantics database); "
                 "the program library's writer"};
    std::string config_path, log_level, library_flag;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/interpret.yaml); defaults without one");
    cli.add_option("--library", library_flag, "program library file (overrides the config)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    interpretation::InterpreterConfig icfg;
    std::string level = "info", semantics_file = "semantics.xml", library_file;
    std::optional<interpretation::Semantics> semantics;
    std::unique_ptr<store::ProgramLibrary> library;
    interpret_service::IntentionConfig intention_cfg;
    interpret_service::GestureGateConfig gate_cfg;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        const fs::path dir = config_path.empty() ? fs::path(PBI_DEPLOY_DIR) : fs::absolute(config_path).parent_path();
        file.read("log_level", level);
        file.read("semantics", semantics_file);
        file.read("library", library_file);
        file.read("binding_window", icfg.binding_window, {.min = 0, .max = 30});
        file.read("gesture_latency", icfg.gesture_latency, {.min = 0, .max = 10});
        file.read("gesture_history", icfg.history, {.min = 1, .max = 3600});
        file.read("gesture_rate", gate_cfg.rate, {.min = 0, .max = 1e6});
        file.read("gesture_burst", gate_cfg.burst, {.min = 1, .max = 1e6});
        long lane = static_cast<long>(gate_cfg.lane);
        file.read("inbox_gestures", lane, {.min = 1, .max = 10'000'000});
        gate_cfg.lane = static_cast<std::size_t>(lane);
        std::vector<std::string> robots = {"cye"};
        file.read("robots", robots);
        if (robots.empty()) {
            throw app::ConfigError(file.where("robots") + "at least one robot");
        }
        icfg.robots.clear();
        for (const std::string& id : robots) {
            std::vector<std::string> names = {id};
            file.read("names." + id, names);
            icfg.robots.push_back({id, names});
        }
        file.read("address_words", icfg.address_words);
        const fs::path lib = library_flag.empty() ? (library_file.empty() ? default_library() : dir / library_file)
                                                  : fs::path(library_flag);
        intention_cfg = interpret_service::read_intention_config(file, dir.string(), lib.string());
        file.reject_unknown();
        if (!log_level.empty()) {
            level = log_level;
        }
        semantics = interpretation::Semantics::load((dir / semantics_file).string());
        library = std::make_unique<store::ProgramLibrary>(lib);
        app::init_logging("pbi-interpret", level);
    } catch (const std::exception& e) {
        std::cerr << "pbi-interpret: " << e.what() << '\n';
        return 2;
    }
    icfg.id_prefix = "interpret-" + std::to_string(::getpid()) + "-" + std::to_string(now_ns() / 1'000'000 % 100000000) + "-";
    for (const auto& r : icfg.robots) {
        intention_cfg.robots.push_back(r.id);
    }
    intention_cfg.id_prefix = icfg.id_prefix + "g";

    int code = 0;
    try {
        bus::Participant participant(bus::BusConfig::from_env("pbi-interpret"));
        interpret_service::BusOutputs outputs(participant);
        // One lane, in arrival order: fusion depends on it ("go" then a Waive is one
        // request, the Waive before the words another). At most gate_cfg.lane gesture
        // events wait in it; beyond, they are dropped and counted.
        interpret_service::Inbox inbox;
        std::atomic<std::size_t> gestures_waiting{0};
        interpret_service::GestureGate gate(gate_cfg);
        // The interpreter's own answers ("yes"/"no") reach the seam through the inbox, after
        // the interpreter's line for them (and maybe a second time over the bus).
        outputs.on_response = [&](const msg::SuggestionResponse& r) { inbox.push(r); };
        const std::size_t rules = semantics->rules().size();
        interpretation::Interpreter interp(std::move(*semantics), icfg, outputs);
        interpretation::LibraryKeeper keeper(*library, outputs, icfg.id_prefix + "c");
        interp.set_program_lookup([&](const std::string& name) { return library->find(name); });
        interpret_service::IntentionBus intention_out(participant, outputs);
        intention_out.on_suggestion = [&](const msg::Suggestion& g) { interp.on_suggestion(g); };
        auto intention = make_intention(intention_cfg, intention_out);
        Service service{interp, keeper, *intention};
        outputs.on_request = [&](const msg::TaskRequest& r) { intention->on_user_request(r); };
        uint64_t kept = 0;
        outputs.on_save = [&](const msg::Program& p) {
            msg::ProgramCommand c;
            c.command_id(icfg.id_prefix + "keep-" + std::to_string(++kept));
            c.stamp(now_ns());
            c.action(msg::PROGRAM_SAVE);
            c.target(p);
            c.source("interpret");
            keeper.on_command(c, now_ns());
            intention->on_library(library->programs());
        };
        keeper.publish_all();
        intention->on_library(library->programs());
        if (auto* m = dynamic_cast<interpret_service::MonitorSeam*>(intention.get())) {
            m->restore();
        }
        // A sample with a NaN or infinite field is refused here, counted and logged.
        app::Refusals refusals;
        // A GestureEvent then passes the gesture gate (its user's rate) and the bound on
        // waiting gestures.
        auto push = [&inbox, &refusals, &gate, &gestures_waiting, &gate_cfg](const auto& sample, const bus::SampleInfo& info) {
            using T = std::decay_t<decltype(sample)>;
            if (info.valid_data && !refusals.non_finite(msg::TypeName<T>::value, sample) &&
                !refusals.refuse(msg::TypeName<T>::value, absurd(sample))) {
                if constexpr (std::is_same_v<T, msg::GestureEvent>) {
                    if (!gate.admit(sample.user_id(), std::chrono::steady_clock::now())) return;
                    if (gestures_waiting.fetch_add(1, std::memory_order_relaxed) >= gate_cfg.lane) {
                        gestures_waiting.fetch_sub(1, std::memory_order_relaxed);
                        gate.lane_full();
                        return;
                    }
                    inbox.push(sample);
                } else {
                    inbox.push(sample);
                }
            }
        };
        auto speech = participant.subscriber(bus::topics::kSpeech,
                                             [&](const msg::SpeechEvent& s, const bus::SampleInfo& i) { push(s, i); });
        auto gesture = participant.subscriber(bus::topics::kGesture,
                                              [&](const msg::GestureEvent& s, const bus::SampleInfo& i) { push(s, i); });
        auto suggestions = participant.subscriber(bus::topics::kSuggestion,
                                                  [&](const msg::Suggestion& s, const bus::SampleInfo& i) { push(s, i); });
        auto commands = participant.subscriber(bus::topics::kProgramCommand,
                                               [&](const msg::ProgramCommand& s, const bus::SampleInfo& i) { push(s, i); });
        auto statuses = participant.subscriber(bus::topics::kTaskStatus,
                                               [&](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) { push(s, i); });
        auto responses = participant.subscriber(
            bus::topics::kSuggestionResponse, [&](const msg::SuggestionResponse& s, const bus::SampleInfo& i) { push(s, i); });
        std::optional<bus::Subscriber<msg::RobotState>> states;
        if (intention->wants_robot_state()) {
            states.emplace(participant.subscriber(bus::topics::kRobotState,
                                                  [&](const msg::RobotState& s, const bus::SampleInfo& i) { push(s, i); }));
        }
        std::optional<bus::Subscriber<msg::PrimitiveStatus>> primitive_statuses;
        if (intention->wants_primitive_status()) {
            primitive_statuses.emplace(participant.subscriber(
                bus::topics::kPrimitiveStatus, [&](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) { push(s, i); }));
        }
        spdlog::info("active semantics={} rules={} library={} programs={} robots={} addressed={}", semantics_file, rules,
                     library->file().string(), library->programs().size(), icfg.robots.size(), interp.addressed());
        try {
            const int sig = run(stop, service, inbox, gate, gestures_waiting);
            spdlog::info("stopped signal={}", sig);
            if (gate.dropped() > 0) {
                log_gesture_drops(gate, "stopped overload");
            }
            if (refusals.total() > 0) {
                spdlog::warn("stopped refused={} (samples with a non-finite value)", refusals.total());
            }
        } catch (const std::exception& e) {
            spdlog::error("failed reason={}", app::quoted(e.what()));
            code = 1;
        }
        outputs.flush(std::chrono::milliseconds(1000));
        intention_out.flush(std::chrono::milliseconds(500));
    } catch (const bus::ConfigError& e) {
        std::cerr << "pbi-interpret: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbi-interpret: " << e.what() << '\n';
        return 1;
    }
    return code;
}
