#include "gesture_service/service.hpp"

#include <cstdio>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>
#include <spdlog/spdlog.h>

#include "app/entry_gate.hpp"
#include "app/service_loop.hpp"
#include "gesture_service/entry_gate.hpp"

namespace pbi::gesture_service {

std::int64_t wall_clock_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

GestureLoop::GestureLoop(GestureCore& core, Publish publish, Clock now)
    : core_(core), publish_(std::move(publish)), now_(now), inbox_(std::move(now))
{
}

void GestureLoop::publish(const std::vector<msg::GestureEvent>& events)
{
    for (const msg::GestureEvent& e : events) {
        publish_(e);
    }
}

void GestureLoop::drain()
{
    for (const Arrival& a : inbox_.drain()) {
        arrived_ = true;
        publish(core_.on_sample(a.sample, a.at_ns));
    }
}

std::chrono::nanoseconds GestureLoop::tick()
{
    const std::int64_t now = now_();
    const std::int64_t period = std::chrono::nanoseconds(kIdlePeriod).count();
    if (idle_at_ < 0 || arrived_) {
        arrived_ = false;
        idle_at_ = now + period;
    } else if (now >= idle_at_) {
        publish(core_.on_idle(now));
        idle_at_ = now + period;
    }
    return std::chrono::nanoseconds(idle_at_ - now);
}

GestureService::GestureService(const GestureConfig& config, bus::Participant& participant, bool echo, Clock now)
    : echo_(echo), core_(GestureCore::create(config)), pub_(participant.publisher(bus::topics::kGesture)),
      loop_(*core_, [this](const msg::GestureEvent& e) { publish(e); }, std::move(now)),
      sub_(participant.subscriber(
          bus::topics::kGlove,
          app::EntryGate<msg::GloveSample, ArrivalInbox>(msg::TypeName<msg::GloveSample>::value, refusals_, loop_.inbox())
              .plausible([](const msg::GloveSample& s) { return absurd(s); })))
{
    spdlog::info("models {} loaded{}", config.models, config.transform.empty() ? "" : ", transform " + config.transform);
}

void GestureService::publish(const msg::GestureEvent& e)
{
    const char* hand = e.hand() == msg::HAND_LEFT ? "left" : e.hand() == msg::HAND_RIGHT ? "right" : "both";
    spdlog::info("gesture {} hand={} score={:.2f} parameters={}", e.symbol(), hand, e.score(), e.parameters().size());
    if (const bus::Status st = pub_.write(e); !st) spdlog::warn("could not publish a gesture: {}", st.error().message());
    if (echo_) {
        std::printf("%s\n", msg::to_json(e).dump().c_str());
        std::fflush(stdout);
    }
}

int GestureService::run(app::ShutdownSignal& stop)
{
    app::ServiceLoop loop(stop);
    loop.watch(loop_.inbox().fd(), [this] { loop_.drain(); });
    std::printf("ready\n");
    std::fflush(stdout);
    loop.run([this] { return loop_.tick(); });
    const auto& c = core_->counters();
    spdlog::info("stopped: {} samples, {} dropped, {} events", c.samples, c.dropped, c.events);
    if (refusals_.total() > 0) {
        spdlog::warn("stopped refused={} (samples with a non-finite or absurd value)", refusals_.total());
    }
    return 0;
}

}  // namespace pbi::gesture_service
