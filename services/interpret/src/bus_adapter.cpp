#include "interpret_service/bus_adapter.hpp"

#include <spdlog/spdlog.h>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "app/entry_gate.hpp"
#include "app/log.hpp"

namespace pbi::interpret_service {

namespace {


template <class T>
void flush_one(bus::Publisher<T>& p, std::chrono::milliseconds timeout)
{
    if (p.matched() > 0) {
        p.wait_for_acknowledgments(timeout);
    }
}

template <class T, class Lane = Inbox>
app::EntryGate<T, Lane> gate(app::Refusals& refusals, Lane& lane)
{
    return app::EntryGate<T, Lane>(msg::TypeName<T>::value, refusals, lane, kOrdinaryLane);
}

}  // namespace

BusOutputs::BusOutputs(bus::Participant& p)
    : requests_(p.publisher(bus::topics::kTaskRequest)), interpretations_(p.publisher(bus::topics::kInterpretation)),
      responses_(p.publisher(bus::topics::kSuggestionResponse)), suggestions_(p.publisher(bus::topics::kSuggestion)),
      trellis_(p.publisher(bus::topics::kTrellis)), library_(p.publisher(bus::topics::kProgramLibrary))
{
}

void BusOutputs::request(const msg::TaskRequest& r) { app::warn_if_failed(requests_.write(r), bus::topics::kTaskRequest.name); }

void BusOutputs::interpretation(const msg::Interpretation& i)
{
    if (i.understood()) {
        spdlog::info("understood robot_id={} rule={} summary={} request_id={} command_id={}", i.robot_id(), i.rule(),
                     app::quoted(i.summary()), i.request_id(), i.command_id());
    } else {
        spdlog::info("not_understood robot_id={} rule={} reason={} command_id={}", i.robot_id(), i.rule(),
                     app::quoted(i.reason()), i.command_id());
    }
    app::warn_if_failed(interpretations_.write(i), bus::topics::kInterpretation.name);
}

void BusOutputs::suggestion_response(const msg::SuggestionResponse& r)
{
    app::warn_if_failed(responses_.write(r), bus::topics::kSuggestionResponse.name);
}

void BusOutputs::suggestion(const msg::Suggestion& s) { app::warn_if_failed(suggestions_.write(s), bus::topics::kSuggestion.name); }

void BusOutputs::trellis(const msg::IntentionTrellis& t) { app::warn_if_failed(trellis_.write(t), bus::topics::kTrellis.name); }

void BusOutputs::program(const msg::Program& p)
{
    spdlog::info("library program={} revision={} primitives={}", p.name(), p.revision(), p.primitives().size());
    app::warn_if_failed(library_.write(p), bus::topics::kProgramLibrary.name);
}

void BusOutputs::settle()
{
    constexpr std::chrono::seconds kHeld{2};
    if (library_.matched() > 0 && !library_.wait_for_acknowledgments(kHeld)) {
        spdlog::warn("library reason=\"not acknowledged by every reader of {} within {} s\"",
                     bus::topics::kProgramLibrary.name, kHeld.count());
    }
}

void BusOutputs::program_removed(const std::string& name)
{
    spdlog::info("library removed program={}", name);
    msg::Program key;
    key.name(name);
    app::warn_if_failed(library_.dispose(key), bus::topics::kProgramLibrary.name);
}

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    flush_one(requests_, timeout);
    flush_one(interpretations_, timeout);
    flush_one(suggestions_, timeout);
    flush_one(library_, timeout);
}

Subscriptions::Subscriptions(bus::Participant& p, app::Refusals& refusals, Inbox& inbox, GestureLane& gestures,
                             const StopInputs& stops, bool robot_samples)
    : speech(p.subscriber(bus::topics::kSpeech,
                          gate<msg::SpeechEvent>(refusals, inbox)
                              .plausible([](const msg::SpeechEvent& e) { return absurd(e); })
                              .lane_by([stops](const msg::SpeechEvent& e) { return stops.stops(e) ? kStopLane : kOrdinaryLane; }))),
      gesture(p.subscriber(bus::topics::kGesture, gate<msg::GestureEvent>(refusals, gestures))),
      suggestions(p.subscriber(bus::topics::kSuggestion, gate<msg::Suggestion>(refusals, inbox))),
      commands(p.subscriber(bus::topics::kProgramCommand, gate<msg::ProgramCommand>(refusals, inbox))),
      statuses(p.subscriber(bus::topics::kTaskStatus, gate<msg::ArbitrationStatus>(refusals, inbox))),
      responses(p.subscriber(bus::topics::kSuggestionResponse, gate<msg::SuggestionResponse>(refusals, inbox)))
{
    if (robot_samples) {
        states.emplace(p.subscriber(bus::topics::kRobotState, gate<msg::RobotState>(refusals, inbox)));
        primitive_statuses.emplace(p.subscriber(bus::topics::kPrimitiveStatus, gate<msg::PrimitiveStatus>(refusals, inbox)));
    }
}

}  // namespace pbi::interpret_service
