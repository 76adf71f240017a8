// pbi-arbiter's transport: the DDS side of arbitration::Arbiter. Samples arriving on
// middleware threads are queued here, in arrival order, and wake the service loop
// through an eventfd; the loop alone calls the arbiter. Outputs go straight to the
// publishers (thread-safe writes).
#pragma once

#include <chrono>
#include <climits>
#include <map>
#include <string>
#include <variant>

#include "arbitration/arbiter.hpp"
#include "app/inbox.hpp"
#include "bus/bus.hpp"

namespace pbi::arbiter_service {

using Inbound = std::variant<msg::TaskRequest, msg::PrimitiveStatus, msg::RobotCapabilities, msg::Program>;

using Inbox = app::Inbox<Inbound>;

// The Arbiter's outputs on the bus; each decision is logged (debug). A finished program
// goes to pbi-interpret, the library's one writer, as a ProgramCommand PROGRAM_SAVE
// (source "arbiter") on pbi/program/command; the library topic brings it back stored.
class BusOutputs : public arbitration::Outputs {
public:
    explicit BusOutputs(bus::Participant& p);
    void command(const msg::PrimitiveCommand& c) override;
    void status(const msg::ArbitrationStatus& s) override;
    void program(const msg::Program& p) override;
    void decision(const std::string& robot_id, msg::ArbitrationOutcome outcome, const std::string& request_id,
                  const std::string& reason) override;
    // Waits (bounded) until the reliable samples written so far are acknowledged.
    void flush(std::chrono::milliseconds timeout);

    // Overload (issue 15): whether `r` goes to the arbiter (always when max_pending is 0,
    // the default: every request is queued, none lost). Refused, counted and logged
    // (the first refusal, then at most one line a second) is a TASK_EXECUTE or
    // TASK_EXECUTE_PROGRAM for a robot that, by its newest status, has `max_pending` or
    // more suspended + queued tasks, unless it is a Stop or outranks every task the robot
    // has (it would run at once rather than queue). A flood of requests then costs a
    // count each instead of a growing queue, and the Stop and the person's commands
    // behind it are not kept waiting.
    bool admit(const msg::TaskRequest& r, std::size_t max_pending);
    uint64_t refused() const { return refused_; }

private:
    struct Load {
        std::size_t pending = 0;  // suspended + queued (as far as the status lists them)
        long top = LONG_MIN;      // the highest priority of the running, suspended and queued tasks
    };
    std::map<std::string, Load> load_;  // by robot_id; the service loop's thread only
    uint64_t refused_ = 0;
    std::chrono::steady_clock::time_point last_refusal_log_{};
    bus::Publisher<msg::PrimitiveCommand> command_;
    bus::Publisher<msg::ArbitrationStatus> status_;
    bus::Publisher<msg::ProgramCommand> program_;
    uint64_t saves_ = 0;
};

}  // namespace pbi::arbiter_service
