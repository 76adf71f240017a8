// pbi-interpret's transport: samples from middleware threads are queued in arrival order
// and wake the service loop through an eventfd; only the loop calls the interpreter and
// the library keeper. Outputs go straight to the publishers (thread-safe writes).
#pragma once

#include <functional>
#include <variant>

#include "app/inbox.hpp"
#include "bus/bus.hpp"
#include "interpretation/interpreter.hpp"
#include "interpretation/library_keeper.hpp"
#include "monitor_seam.hpp"

namespace pbi::interpret_service {

using Inbound = std::variant<msg::SpeechEvent, msg::GestureEvent, msg::Suggestion, msg::ProgramCommand,
                             msg::ArbitrationStatus, msg::RobotState, msg::PrimitiveStatus, msg::SuggestionResponse>;

using Inbox = app::Inbox<Inbound>;

// Everything the interpreter and the keeper publish; each logged (info: what was
// understood or not, the library's changes).
class BusOutputs : public interpretation::Outputs, public interpretation::LibraryOutputs {
public:
    explicit BusOutputs(bus::Participant& p);
    void request(const msg::TaskRequest& r) override;
    void interpretation(const msg::Interpretation& i) override;
    void suggestion_response(const msg::SuggestionResponse& r) override;
    void program(const msg::Program& p) override;
    void program_removed(const std::string& name) override;
    void settle() override;
    // The interpreter's kept adjustments go to the library keeper through this.
    void save_program(const msg::Program& p) override
    {
        if (on_save) {
            on_save(p);
        }
    }
    std::function<void(const msg::Program&)> on_save;
    // Each TaskRequest sent, after it is written (for the intention seam).
    std::function<void(const msg::TaskRequest&)> on_request;
    // Each SuggestionResponse sent (for the intention seam).
    std::function<void(const msg::SuggestionResponse&)> on_response;
    void flush(std::chrono::milliseconds timeout);

private:
    bus::Publisher<msg::TaskRequest> requests_;
    bus::Publisher<msg::Interpretation> interpretations_;
    bus::Publisher<msg::SuggestionResponse> responses_;
    bus::Publisher<msg::Program> library_;
};

// What intention recognition publishes: the trellis, suggestions, the accepted remainder
// (its own TaskRequest writer: not a user request) and the feed's lines (through
// BusOutputs, which logs them). `on_suggestion` also gets each suggestion at once (the
// interpreter's "yes"/"no" answer the newest).
class IntentionBus : public IntentionOutputs {
public:
    IntentionBus(bus::Participant& p, BusOutputs& lines);
    void trellis(const msg::IntentionTrellis& t) override;
    void suggestion(const msg::Suggestion& s) override;
    void request(const msg::TaskRequest& r) override;
    void interpretation(const msg::Interpretation& i) override { lines_.interpretation(i); }
    std::function<void(const msg::Suggestion&)> on_suggestion;
    void flush(std::chrono::milliseconds timeout);

private:
    BusOutputs& lines_;
    bus::Publisher<msg::IntentionTrellis> trellis_;
    bus::Publisher<msg::Suggestion> suggestions_;
    bus::Publisher<msg::TaskRequest> requests_;
};

}  // namespace pbi::interpret_service
