// pbi-gesture as a service: pbi/glove in through the entry gate, the core on the loop's
// one thread, pbi/gesture out.
//
//   reads   pbi/glove     GloveSample; a non-finite or absurd one (entry_gate.hpp) is refused
//                         and counted before it is queued
//   writes  pbi/gesture   GestureEvent, one per spotted gesture (core.hpp)
// Before the first sample: the models are loaded and checked; nothing is published.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>

#include <pbi_idl/pbi.h>

#include "app/inbox.hpp"
#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "gesture_service/config.hpp"
#include "gesture_service/core.hpp"

namespace pbi::gesture_service {

using Clock = std::function<std::int64_t()>;  // ns since the Unix epoch; called from any thread
std::int64_t wall_clock_ns();

// A glove sample and when it arrived: the core's age check is of the arrival, not of the
// moment the loop got to it.
struct Arrival {
    msg::GloveSample sample;
    std::int64_t at_ns = 0;
};

// The inbox behind pbi/glove's entry gate (app::EntryGate<msg::GloveSample, ArrivalInbox>):
// stamps each sample with `now` as it is pushed. Unbounded, as the glove's 60 Hz per hand
// is drained far faster than it comes. push from any thread; drain on the loop's.
class ArrivalInbox {
public:
    explicit ArrivalInbox(Clock now) : now_(std::move(now)) {}
    bool push(const msg::GloveSample& sample, std::size_t lane = 0) { return inbox_.push({sample, now_()}, lane); }
    std::deque<Arrival> drain() { return inbox_.drain(); }
    int fd() const { return inbox_.fd(); }

private:
    const Clock now_;
    app::Inbox<Arrival> inbox_;
};

// What pbi-gesture's loop does, without DDS: every sample that arrives goes through the
// core; when nothing has arrived for kIdlePeriod, the core's on_idle (a hand that went
// quiet is finished), and again every kIdlePeriod while nothing comes. Each event goes to
// `publish`. `core` is borrowed for the loop's lifetime. One thread (the ServiceLoop's).
class GestureLoop {
public:
    static constexpr std::chrono::milliseconds kIdlePeriod{50};
    using Publish = std::function<void(const msg::GestureEvent&)>;

    GestureLoop(GestureCore& core, Publish publish, Clock now);

    ArrivalInbox& inbox() { return inbox_; }
    // The inbox's fd is readable: every waiting sample through the core.
    void drain();
    // The ServiceLoop's tick: calls on_idle when it is due; returns the time until it is.
    std::chrono::nanoseconds tick();

private:
    void publish(const std::vector<msg::GestureEvent>& events);

    GestureCore& core_;
    const Publish publish_;
    const Clock now_;
    ArrivalInbox inbox_;
    bool arrived_ = false;       // a sample was handled since the last tick
    std::int64_t idle_at_ = -1;  // ns when on_idle is due; -1 before the first tick
};

class GestureService {
public:
    // Loads the models (GestureCore::create: app::ConfigError naming the file), publishes
    // on pbi/gesture and subscribes pbi/glove on `participant`, which must outlive the
    // service. `echo`: also print each event as a JSON line on stdout.
    GestureService(const GestureConfig& config, bus::Participant& participant, bool echo, Clock now = wall_clock_ns);

    // Prints "ready" and spots until SIGINT or SIGTERM; logs the counts; returns 0.
    int run(app::ShutdownSignal& stop);

private:
    void publish(const msg::GestureEvent& event);

    const bool echo_;
    std::unique_ptr<GestureCore> core_;
    bus::Publisher<msg::GestureEvent> pub_;
    app::Refusals refusals_;
    GestureLoop loop_;
    bus::Subscriber<msg::GloveSample> sub_;  // last: its callback uses loop_ and refusals_
};

}  // namespace pbi::gesture_service
