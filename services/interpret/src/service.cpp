#include "interpret_service/service.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <utility>

#include <spdlog/spdlog.h>

#include "app/log.hpp"
#include "app/service_loop.hpp"

namespace pbi::interpret_service {

namespace {

constexpr int64_t kMaxWait = 100'000'000;  // ns between ticks at most: the seam ticks at least at 10 Hz

int64_t now_ns() { return intention::MonitorSeam::system_wall_ns(); }

// "interpret-<pid>-<ms>-": request, interpretation and suggestion ids of this process
// differ from every other's, a restarted one's included.
std::string process_prefix()
{
    return "interpret-" + std::to_string(::getpid()) + "-" + std::to_string(now_ns() / 1'000'000 % 100000000) + "-";
}

interpretation::Semantics load_semantics(const std::string& file)
{
    try {
        return interpretation::Semantics::load(file);
    } catch (const interpretation::SemanticsError& e) {
        throw app::ConfigError(e.what());
    }
}

store::ProgramLibrary load_library(const std::string& file)
{
    try {
        return store::ProgramLibrary(file);
    } catch (const store::StoreError& e) {
        throw app::ConfigError(e.what());
    }
}

}  // namespace

InterpretService::InterpretService(const InterpretConfig& config, bus::Participant& participant)
    : InterpretService(config, load_semantics(config.semantics), participant)
{
}

InterpretService::InterpretService(const InterpretConfig& config, interpretation::Semantics semantics,
                                   bus::Participant& participant)
    : config_(config), library_(load_library(config.library)), outputs_(participant),
      core_(config, std::move(semantics), library_, outputs_, process_prefix()), gestures_(config.gestures),
      stops_(StopInputs::of(core_.interpreter().semantics())), gesture_lane_(gestures_, inbox_, stops_)
{
    core_.start();
    subscriptions_ =
        std::make_unique<Subscriptions>(participant, refusals_, inbox_, gesture_lane_, stops_, core_.wants_robot_samples());
    spdlog::info("active semantics={} rules={} library={} programs={} robots={} addressed={}", config_.semantics,
                 core_.interpreter().semantics().rules().size(), library_.file().string(), library_.programs().size(),
                 config_.interpreter.robots.size(), core_.interpreter().addressed());
}

void InterpretService::drain()
{
    for (const auto& item : inbox_.drain()) {
        if (std::holds_alternative<msg::GestureEvent>(item)) {
            gesture_lane_.taken();
        }
        try {
            core_.handle(item, now_ns());
        } catch (const std::exception& e) {  // a malformed sample never ends the service
            spdlog::error("sample failed reason={}", app::quoted(e.what()));
        }
    }
}

void InterpretService::log_gesture_drops(const char* what) const
{
    spdlog::warn("{} gestures_received={} gestures_dropped={} over_rate={} lane_full={} users={} reason=\"more than {} "
                 "gesture events a second from one user (bursts of {}) or {} waiting: the excess is dropped\"",
                 what, gestures_.received(), gestures_.dropped(), gestures_.dropped_rate(), gestures_.dropped_full(),
                 gestures_.users(), gestures_.config().rate, gestures_.config().burst, gestures_.config().lane);
}

int InterpretService::run(app::ShutdownSignal& stop)
{
    app::ServiceLoop loop(stop);
    loop.watch(inbox_.fd(), [this] { drain(); });
    int code = 0;
    try {
        const int sig = loop.run([this] {
            core_.tick(now_ns());
            if (gestures_.log_due(GestureGate::Clock::now())) {
                log_gesture_drops("overload");
            }
            return std::chrono::nanoseconds(std::clamp<int64_t>(core_.next_deadline() - now_ns(), 0, kMaxWait));
        });
        spdlog::info("stopped signal={}", sig);
        if (gestures_.dropped() > 0) {
            log_gesture_drops("stopped overload");
        }
        if (refusals_.total() > 0) {
            spdlog::warn("stopped refused={} (samples with a non-finite value)", refusals_.total());
        }
    } catch (const std::exception& e) {
        spdlog::error("failed reason={}", app::quoted(e.what()));
        code = 1;
    }
    outputs_.flush(std::chrono::milliseconds(1000));
    return code;
}

}  // namespace pbi::interpret_service
