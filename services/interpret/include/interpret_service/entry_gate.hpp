// Where pbi-interpret's samples enter (app::EntryGate does the order: valid data, finite
// values, then the checks here, then the inbox). No DDS.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

#include <pbi_idl/pbi.h>

#include "app/inbox.hpp"
#include "interpret_service/core.hpp"
#include "interpret_service/gesture_gate.hpp"

namespace pbi::interpret_service {

// The inbox: one unbounded lane, every topic's samples in arrival order.
using Inbox = app::Inbox<Inbound>;

// Finite but impossible values of a SpeechEvent, the field and value of the first: an end
// before its start (the utterance's or a word's), a word more than kWordSlack outside its
// utterance, a confidence outside [0, 1].
inline constexpr int64_t kWordSlack = 60'000'000'000;  // ns
std::optional<std::string> absurd(const msg::SpeechEvent& e);

// The gesture events' way into the inbox, for app::EntryGate<msg::GestureEvent, GestureLane>:
// the event's user must be within their rate (GestureGate::admit), and fewer than the
// gate's `lane` gesture events may wait; otherwise it is dropped (counted by the gate).
// The loop calls taken() for each gesture event it drains. Thread-safe. `gate` and
// `inbox` are borrowed for the lane's lifetime.
class GestureLane {
public:
    GestureLane(GestureGate& gate, Inbox& inbox) : gate_(gate), inbox_(inbox) {}
    bool push(const msg::GestureEvent& e, std::size_t /*lane*/);
    void taken() { waiting_.fetch_sub(1, std::memory_order_relaxed); }
    std::size_t waiting() const { return waiting_.load(std::memory_order_relaxed); }

private:
    GestureGate& gate_;
    Inbox& inbox_;
    std::atomic<std::size_t> waiting_{0};
};

}  // namespace pbi::interpret_service
