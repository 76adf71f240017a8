// pbi-interpret's transport. Out: one writer per topic (BusOutputs, Core's Outputs; writes
// are thread-safe, and each failed write is logged). In: one reader per topic, each sample
// through its app::EntryGate into the one inbox, in arrival order, where only the service
// loop takes it; middleware threads never call the logic.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "app/refusals.hpp"
#include "bus/bus.hpp"
#include "interpret_service/core.hpp"
#include "interpret_service/entry_gate.hpp"

namespace pbi::interpret_service {

// Logged at info: what was understood or not, the library's changes.
class BusOutputs : public Core::Outputs {
public:
    explicit BusOutputs(bus::Participant& p);
    void request(const msg::TaskRequest& r) override;
    void interpretation(const msg::Interpretation& i) override;
    void suggestion_response(const msg::SuggestionResponse& r) override;
    void suggestion(const msg::Suggestion& s) override;
    void trellis(const msg::IntentionTrellis& t) override;
    void program(const msg::Program& p) override;
    void program_removed(const std::string& name) override;
    // Waits up to 2 s for every matched reader of pbi/program/library to acknowledge what
    // was written; a warning if one did not.
    void settle() override;
    // Before exit: waits up to `timeout` per reliable topic for its readers' acknowledgments.
    void flush(std::chrono::milliseconds timeout);

private:
    bus::Publisher<msg::TaskRequest> requests_;
    bus::Publisher<msg::Interpretation> interpretations_;
    bus::Publisher<msg::SuggestionResponse> responses_;
    bus::Publisher<msg::Suggestion> suggestions_;
    bus::Publisher<msg::IntentionTrellis> trellis_;
    bus::Publisher<msg::Program> library_;
};

// The readers. pbi/robot/state (50 Hz per robot) and pbi/primitive/status only when the
// intention seam wants them. Destroying them waits for their callbacks.
struct Subscriptions {
    Subscriptions(bus::Participant& p, app::Refusals& refusals, Inbox& inbox, GestureLane& gestures,
                  const StopInputs& stops, bool robot_samples);
    bus::Subscriber<msg::SpeechEvent> speech;
    bus::Subscriber<msg::GestureEvent> gesture;
    bus::Subscriber<msg::Suggestion> suggestions;
    bus::Subscriber<msg::ProgramCommand> commands;
    bus::Subscriber<msg::ArbitrationStatus> statuses;
    bus::Subscriber<msg::SuggestionResponse> responses;
    std::optional<bus::Subscriber<msg::RobotState>> states;
    std::optional<bus::Subscriber<msg::PrimitiveStatus>> primitive_statuses;
};

}  // namespace pbi::interpret_service
