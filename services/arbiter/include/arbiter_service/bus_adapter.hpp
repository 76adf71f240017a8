// pbi-arbiter's transport: the DDS side of arbitration::Arbiter. Samples arriving on
// middleware threads are queued here and wake the service loop through an eventfd; the
// loop alone calls the arbiter. The inbox has four bounded lanes (overload.hpp, Lane),
// drained in order: Stops and cancels, requests that outrank their robot's tasks, the
// robots' statuses / capabilities / programs (arrival order), other requests. Outputs go straight to the
// publishers (thread-safe writes).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <variant>

#include "arbitration/arbiter.hpp"
#include "app/inbox.hpp"
#include "arbiter_service/overload.hpp"
#include "bus/bus.hpp"

namespace pbi::arbiter_service {

// A task request with its place in arrival order (a Stop handled ahead of older requests
// makes those void: stop_order.hpp).
struct ArrivedRequest {
    msg::TaskRequest request;
    uint64_t seq = 0;
};
using Inbound = std::variant<ArrivedRequest, msg::PrimitiveStatus, msg::RobotCapabilities, msg::Program>;

using Inbox = app::Inbox<Inbound>;

// Where a task request goes once the entry gate (app::EntryGate, as its Inbox) found it
// finite: within its source's and its robot's rates (Overload::within_rate; one over them
// is refused, counted and kept for an answer there) it is numbered in arrival order and
// queued on the lane the gate chose (Overload::classify). Thread-safe (middleware
// threads); `overload` and `inbox` are borrowed for this object's lifetime.
class RequestArrivals {
public:
    RequestArrivals(Overload& overload, Inbox& inbox) : overload_(overload), inbox_(inbox) {}
    // False only when `lane` is full (the gate's on_full answers it); a request refused
    // for its rate counts as taken, Overload having answered it.
    bool push(const msg::TaskRequest& r, std::size_t lane);

private:
    Overload& overload_;
    Inbox& inbox_;
    std::atomic<uint64_t> arrivals_{0};  // the newest request's place in arrival order
};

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

    // A status's task load goes to `overload` (borrowed for this object's lifetime) before
    // it is written: its admit() and the inbox lanes work from it.
    void watch(Overload& overload) { overload_ = &overload; }

private:
    Overload* overload_ = nullptr;
    bus::Publisher<msg::PrimitiveCommand> command_;
    bus::Publisher<msg::ArbitrationStatus> status_;
    bus::Publisher<msg::ProgramCommand> program_;
    uint64_t saves_ = 0;
};

}  // namespace pbi::arbiter_service
