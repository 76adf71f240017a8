// pbi-arbiter: arbitration::Arbiter over the bus, on one app::ServiceLoop.
//
//   reads   pbi/task/request        TaskRequest; each counted (Overload::note_received),
//                                   then the entry gate: a non-finite one refused
//                                   (app::Refusals), one over its rates refused and answered,
//                                   the rest numbered and queued on their lane
//                                   (Overload::classify); a full lane drops and answers it
//           pbi/primitive/status    PrimitiveStatus  } non-finite ones refused, the rest
//           pbi/robot/capabilities  RobotCapabilities} on the service lane, arrival order
//           pbi/program/library     Program          }
//   writes  pbi/primitive/command, pbi/task/status, pbi/program/command (BusOutputs)
//
// Before the first sample it publishes nothing: a robot is known from its capabilities
// or a request naming it. The loop handles the inbox in batches of batch_limit, a Stop
// that arrives meanwhile before the rest of the batch (an execute request it overtook is
// refused: stop_order.hpp); then arbiter.tick(), the refusals' answers (overload.hpp),
// and it sleeps until arbiter.next_tick(), or the answer period while anything was
// refused or dropped.
//
// On SIGINT / SIGTERM: arbiter.shutdown ("shutdown: pbi-arbiter received signal N": a
// Stop to every robot with a primitive running, a last status), the exit lines, and up
// to 1 s for the reliable samples to be acknowledged. An exception in the loop ends it
// the same way ("pbi-arbiter failed: ...") with exit code 1.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "arbiter_service/bus_adapter.hpp"
#include "arbiter_service/config.hpp"
#include "arbiter_service/overload.hpp"
#include "arbiter_service/stop_order.hpp"
#include "arbitration/arbiter.hpp"
#include "bus/bus.hpp"

namespace pbi::arbiter_service {

class ArbiterService {
public:
    // Creates the publishers and the subscriptions on `participant` (borrowed: it must
    // outlive the service); samples that arrive before run() wait in the inbox.
    ArbiterService(const ArbiterServiceConfig& config, arbitration::PolicyTree policy, bus::Participant& participant);

    // Runs until SIGINT or SIGTERM (0) or a failure of the loop (1), then shuts down as
    // above; returns the exit code.
    int run(app::ShutdownSignal& stop);

private:
    // The request subscription's callback: the request counted, then its entry gate
    // (non-finite refused; RequestArrivals: rate, arrival number, the lane of
    // Overload::classify; a full lane answered as Refusal::kInboxFull).
    bus::Callback<msg::TaskRequest> request_entry();
    void drain();
    void handle(Inbound& item);
    std::chrono::nanoseconds tick();
    void answer();
    void log_stopped(int sig) const;

    const ArbiterServiceConfig config_;
    const std::size_t rules_;  // in the policy tree, for the log
    BusOutputs outputs_;
    Overload overload_;
    Inbox inbox_;
    arbitration::Arbiter arbiter_;
    app::Refusals refusals_;
    StopOrder order_;
    RequestArrivals arrivals_;
    bus::Subscriber<msg::TaskRequest> requests_;
    bus::Subscriber<msg::PrimitiveStatus> statuses_;
    bus::Subscriber<msg::RobotCapabilities> caps_;
    bus::Subscriber<msg::Program> programs_;
};

}  // namespace pbi::arbiter_service
