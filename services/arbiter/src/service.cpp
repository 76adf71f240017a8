#include "arbiter_service/service.hpp"

#include <algorithm>
#include <exception>
#include <string>

#include <spdlog/spdlog.h>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "app/entry_gate.hpp"
#include "app/service_loop.hpp"

namespace pbi::arbiter_service {

namespace {

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::size_t lane(Lane l) { return static_cast<std::size_t>(l); }

// A robot's sample (status, capabilities, program): refused when non-finite, else on the
// service lane; one that finds the lane full is counted by the inbox.
template <class T>
app::EntryGate<T, Inbox> service_gate(app::Refusals& refusals, Inbox& inbox)
{
    return app::EntryGate<T, Inbox>(msg::TypeName<T>::value, refusals, inbox, lane(Lane::kService));
}

}  // namespace

ArbiterService::ArbiterService(const ArbiterServiceConfig& config, arbitration::PolicyTree policy,
                               bus::Participant& participant)
    : config_(config), rules_(policy.rules().size()), outputs_(participant), overload_(config.overload),
      inbox_({config.overload.stop_lane, config.overload.outranking_lane, config.overload.service_lane,
              config.overload.request_lane}),
      arbiter_(config.arbiter, std::move(policy), outputs_),
      arrivals_(overload_, inbox_),
      requests_(participant.subscriber(bus::topics::kTaskRequest, request_entry())),
      statuses_(participant.subscriber(bus::topics::kPrimitiveStatus, service_gate<msg::PrimitiveStatus>(refusals_, inbox_))),
      caps_(participant.subscriber(bus::topics::kRobotCapabilities, service_gate<msg::RobotCapabilities>(refusals_, inbox_))),
      programs_(participant.subscriber(bus::topics::kProgramLibrary, service_gate<msg::Program>(refusals_, inbox_)))
{
    // Statuses are written from the loop only, so from its first tick on their task load
    // reaches admit() and the lanes.
    outputs_.watch(overload_);
}

bus::Callback<msg::TaskRequest> ArbiterService::request_entry()
{
    const auto gate =
        app::EntryGate<msg::TaskRequest, RequestArrivals>(msg::TypeName<msg::TaskRequest>::value, refusals_, arrivals_)
            .lane_by([this](const msg::TaskRequest& r) { return lane(overload_.classify(r)); })
            .on_full([this](const msg::TaskRequest& r) { overload_.refuse(r, Refusal::kInboxFull); });
    return [this, gate](const msg::TaskRequest& r, const bus::SampleInfo& info) {
        if (!info.valid_data) {
            return;
        }
        overload_.note_received();  // every request is counted, whatever becomes of it
        gate.admit(r);
    };
}

void ArbiterService::handle(Inbound& item)
{
    const int64_t now = now_ns();
    if (auto* q = std::get_if<ArrivedRequest>(&item)) {
        const msg::TaskRequest& r = q->request;
        if (!order_.arrive(r, q->seq)) {
            overload_.refuse(r, Refusal::kOvertaken);
            return;
        }
        if (overload_.admit(r)) {
            arbiter_.on_request(r, now);
        }
    } else if (auto* s = std::get_if<msg::PrimitiveStatus>(&item)) {
        arbiter_.on_primitive_status(*s, now);
    } else if (auto* c = std::get_if<msg::RobotCapabilities>(&item)) {
        spdlog::info("capabilities robot_id={} kind={} primitives={}", c->robot_id(), c->robot_kind(), c->primitives().size());
        arbiter_.on_capabilities(*c, now);
    } else {
        arbiter_.on_program(std::get<msg::Program>(item));
    }
}

void ArbiterService::drain()
{
    const std::size_t stops = lane(Lane::kStop);
    for (auto& item : inbox_.drain(static_cast<std::size_t>(config_.batch_limit))) {
        // A Stop that arrives while a batch is handled goes before the rest of it.
        if (inbox_.waiting(stops)) {
            for (auto& s : inbox_.drain_lane(stops)) {
                handle(s);
            }
        }
        handle(item);
    }
}

// The refusals of the last period as REJECT decisions on pbi/task/status (the robot's
// status as it stands, its last decision the refused request), and a summary line at
// most once a second.
void ArbiterService::answer()
{
    const auto now = std::chrono::steady_clock::now();
    for (const auto& r : overload_.take_answers(now)) {
        auto s = arbiter_.status(r.robot_id, now_ns());
        if (!s) {
            continue;  // a robot it does not know: counted and logged, no status instance of its own
        }
        s->last_outcome(msg::ARBITRATION_REJECT);
        s->last_request_id(r.request_id);
        s->last_reason(r.reason);
        outputs_.status(*s);
    }
    if (overload_.log_due(now)) {
        spdlog::warn("overload received={} accepted={} refused={} rate_limited={} dropped={} request_lane={} "
                     "reason=\"requests refused (over request_rate={}/s of their source, or the robot's tasks at "
                     "max_pending={}) or dropped (inbox lane full); each source is answered with a REJECT on "
                     "pbi/task/status\"",
                     overload_.received(), overload_.accepted(), overload_.refused(), overload_.rate_limited(),
                     overload_.dropped(), inbox_.size(lane(Lane::kOrdinary)), overload_.config().request_rate,
                     overload_.config().max_pending);
    }
}

std::chrono::nanoseconds ArbiterService::tick()
{
    const int64_t now = now_ns();
    arbiter_.tick(now);
    answer();
    int64_t next = arbiter_.next_tick(now);
    if (overload_.refused() + overload_.dropped() > 0) {
        next = std::min<int64_t>(next, now + static_cast<int64_t>(overload_.config().answer_period * 1e9));
    }
    return std::chrono::nanoseconds(next - now_ns());
}

void ArbiterService::log_stopped(int sig) const
{
    spdlog::info("stopped signal={}", sig);
    if (refusals_.total() > 0) {
        spdlog::warn("stopped refused={} (samples with a non-finite value)", refusals_.total());
    }
    const uint64_t lost_service = inbox_.dropped(lane(Lane::kService));
    // Requests still in the inbox at the signal: never decided (the shutdown drops every task anyway).
    const std::size_t waiting =
        inbox_.size(lane(Lane::kStop)) + inbox_.size(lane(Lane::kOutranking)) + inbox_.size(lane(Lane::kOrdinary));
    if (overload_.refused() + overload_.dropped() + lost_service > 0) {
        spdlog::warn("stopped overload received={} accepted={} refused={} rate_limited={} dropped={} "
                     "non_finite={} waiting={} service_dropped={} max_pending={} inbox_requests={} "
                     "request_lane_high_water={}",
                     overload_.received(), overload_.accepted(), overload_.refused(), overload_.rate_limited(),
                     overload_.dropped(), refusals_.count(msg::TypeName<msg::TaskRequest>::value), waiting,
                     lost_service, config_.overload.max_pending, config_.overload.request_lane,
                     inbox_.high_water(lane(Lane::kOrdinary)));
    } else {
        spdlog::info("stopped overload received={} accepted={} refused=0 dropped=0", overload_.received(),
                     overload_.accepted());
    }
}

int ArbiterService::run(app::ShutdownSignal& stop)
{
    spdlog::info("active policy={} rules={} heartbeat_s={}", config_.policy.empty() ? "builtin" : config_.policy, rules_,
                 config_.arbiter.heartbeat_period);
    int code = 0;
    try {
        app::ServiceLoop loop(stop);
        loop.watch(inbox_.fd(), [this] { drain(); });
        const int sig = loop.run([this] { return tick(); });
        arbiter_.shutdown("shutdown: pbi-arbiter received signal " + std::to_string(sig), now_ns());
        log_stopped(sig);
    } catch (const std::exception& e) {
        arbiter_.shutdown(std::string("pbi-arbiter failed: ") + e.what(), now_ns());
        spdlog::error("failed reason=\"{}\"", e.what());
        code = 1;
    }
    outputs_.flush(std::chrono::milliseconds(1000));
    return code;
}

}  // namespace pbi::arbiter_service
