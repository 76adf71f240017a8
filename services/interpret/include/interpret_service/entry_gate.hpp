// Where pbi-interpret's samples enter (app::EntryGate does the order: valid data, finite
// values, then the checks here, then the inbox). No DDS.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <pbi_idl/pbi.h>

#include "app/inbox.hpp"
#include "interpret_service/core.hpp"
#include "interpret_service/gesture_gate.hpp"
#include "interpretation/semantics.hpp"

namespace pbi::interpret_service {

// The inbox: two unbounded lanes. A stop (the speech parse or gesture of a semantics rule
// whose task is Stop: StopInputs) goes on kStopLane, which the loop drains first, so that it
// never waits behind a backlog of gesture events; every other sample goes on kOrdinaryLane,
// in arrival order.
inline constexpr std::size_t kStopLane = 0, kOrdinaryLane = 1;
class Inbox : public app::Inbox<Inbound> {
public:
    Inbox() : app::Inbox<Inbound>(std::vector<std::size_t>(2, kUnbounded)) {}
};

// Which inputs are stops: the parses and gesture symbols of the rules whose task is Stop
// ("stop" and "GP2" in deploy/semantics.xml).
struct StopInputs {
    std::set<std::string> parses, gestures;
    static StopInputs of(const interpretation::Semantics& semantics);
    bool stops(const msg::SpeechEvent& e) const { return e.accepted() && parses.count(e.parse()) > 0; }
    bool stops(const msg::GestureEvent& e) const { return gestures.count(e.symbol()) > 0; }
};

// Finite but impossible values of a SpeechEvent, the field and value of the first: an end
// before its start (the utterance's or a word's), a word more than kWordSlack outside its
// utterance, a confidence outside [0, 1].
inline constexpr int64_t kWordSlack = 60'000'000'000;  // ns
std::optional<std::string> absurd(const msg::SpeechEvent& e);

// The gesture events' way into the inbox, for app::EntryGate<msg::GestureEvent, GestureLane>:
// the event's user must be within their rate (GestureGate::admit), and fewer than the
// gate's `lane` gesture events may wait; otherwise it is dropped (counted by the gate). A
// stop gesture goes on kStopLane. The loop calls taken() for each gesture event it drains.
// Thread-safe. `gate` and `inbox` are borrowed for the lane's lifetime.
class GestureLane {
public:
    GestureLane(GestureGate& gate, Inbox& inbox, StopInputs stops = {})
        : gate_(gate), inbox_(inbox), stops_(std::move(stops))
    {
    }
    bool push(const msg::GestureEvent& e, std::size_t /*lane*/);
    void taken() { waiting_.fetch_sub(1, std::memory_order_relaxed); }
    std::size_t waiting() const { return waiting_.load(std::memory_order_relaxed); }

private:
    GestureGate& gate_;
    Inbox& inbox_;
    const StopInputs stops_;
    std::atomic<std::size_t> waiting_{0};
};

}  // namespace pbi::interpret_service
