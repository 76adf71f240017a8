#include "robot_service/service.hpp"

#include <chrono>
#include <exception>
#include <string>

#include <spdlog/spdlog.h>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "app/entry_gate.hpp"
#include "app/service_loop.hpp"
#include "robot_service/control_clock.hpp"
#include "robot_service/entry_gate.hpp"
#include "robot_service/path.hpp"

namespace pbi::robot_service {

namespace {

int64_t steady_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int64_t system_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A sample of type T enters when it is finite and not absurd (entry_gate.hpp).
template <class T>
app::EntryGate<T, Inbox> gate(app::Refusals& refusals, Inbox& inbox)
{
    return app::EntryGate<T, Inbox>(msg::TypeName<T>::value, refusals, inbox).plausible([](const T& s) {
        return absurd(s);
    });
}

}  // namespace

RobotService::RobotService(const RobotServiceConfig& config, std::unique_ptr<robot::Executor> executor,
                           bus::Participant& participant)
    : config_(config), outputs_(participant),
      node_(config.node, std::move(executor), outputs_, steady_ns, system_ns()),
      commands_(participant.subscriber(
          bus::topics::kPrimitiveCommand,
          // A refused command for this robot is answered, naming the field, so that its
          // sender does not wait for it.
          gate<msg::PrimitiveCommand>(refusals_, inbox_)
              .on_refused([this](const msg::PrimitiveCommand& c, const std::string& why) {
                  if (c.robot_id() == config_.node.robot_id) {
                      outputs_.status(refusal_status(c, why, system_ns()));
                  }
              }))),
      heartbeats_(participant.subscriber(bus::topics::kTaskStatus, gate<msg::ArbitrationStatus>(refusals_, inbox_))),
      obstacles_(participant.subscriber(bus::topics::kSimObstacle, gate<msg::SimObstacle>(refusals_, inbox_)))
{
}

void RobotService::handle(Inbound& item)
{
    if (auto* c = std::get_if<msg::PrimitiveCommand>(&item)) {
        node_.on_command(*c);
    } else if (auto* o = std::get_if<msg::SimObstacle>(&item)) {
        if (const std::string what = node_.on_obstacle(*o); !what.empty()) spdlog::info("{}", what);
    } else {
        node_.on_heartbeat(std::get<msg::ArbitrationStatus>(item));
    }
}

int RobotService::serve(app::ShutdownSignal& stop)
{
    uint64_t path_revision = node_.executor().path_revision();
    node_.activate();
    spdlog::info("active robot_id={} kind={} time_scale={} deadman_s={}", config_.node.robot_id, node_.executor().kind(),
                 config_.node.time_scale, config_.node.deadman_timeout);
    const int64_t period = node_.tick_period_wall_ns();
    ControlClock clock(period, steady_ns());
    app::ServiceLoop loop(stop);
    loop.watch(inbox_.fd(), [this] {
        for (auto& item : inbox_.drain()) {
            handle(item);
        }
    });
    return loop.run([&] {
        const ControlClock::Due due = clock.due(steady_ns());
        if (due.behind > 0) {
            spdlog::warn("control loop behind by {:.3f} s; skipping ahead", static_cast<double>(due.behind) * 1e-9);
        }
        for (int64_t i = 0; i < due.ticks; ++i) {
            node_.tick();
        }
        if (auto path = changed_path(node_.executor(), config_.node.robot_id, path_revision, system_ns())) {
            outputs_.path(*path);
        }
        return std::chrono::nanoseconds(clock.next() - steady_ns());
    });
}

int RobotService::run(app::ShutdownSignal& stop)
{
    int code = 0;
    try {
        const int sig = serve(stop);
        node_.deactivate("shutdown: pbi-robot received signal " + std::to_string(sig));
        spdlog::info("stopped signal={}", sig);
        if (refusals_.total() > 0) {
            spdlog::warn("stopped refused={} (samples with a non-finite or absurd value)", refusals_.total());
        }
    } catch (const std::exception& e) {
        node_.deactivate(std::string("pbi-robot failed: ") + e.what());
        spdlog::error("failed reason=\"{}\"", e.what());
        code = 1;
    }
    outputs_.flush(std::chrono::milliseconds(1000));
    return code;
}

}  // namespace pbi::robot_service
