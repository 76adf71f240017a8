#include "bus_adapter.hpp"

#include <spdlog/spdlog.h>

#include "app/log.hpp"

namespace pbi::interpret_service {

namespace {
void check(const bus::Status& s, const char* topic)
{
    if (!s) {
        spdlog::warn("write failed topic={} reason={}", topic, app::quoted(s.message));
    }
}
}  // namespace

BusOutputs::BusOutputs(bus::Participant& p)
    : requests_(p.publisher(bus::topics::kTaskRequest)), interpretations_(p.publisher(bus::topics::kInterpretation)),
      responses_(p.publisher(bus::topics::kSuggestionResponse)), library_(p.publisher(bus::topics::kProgramLibrary))
{
}

void BusOutputs::request(const msg::TaskRequest& r)
{
    check(requests_.write(r), bus::topics::kTaskRequest.name);
    if (on_request) {
        on_request(r);
    }
}

void BusOutputs::interpretation(const msg::Interpretation& i)
{
    if (i.understood()) {
        spdlog::info("understood robot_id={} rule={} summary={} request_id={} command_id={}", i.robot_id(), i.rule(),
                     app::quoted(i.summary()), i.request_id(), i.command_id());
    } else {
        spdlog::info("not_understood robot_id={} rule={} reason={} command_id={}", i.robot_id(), i.rule(),
                     app::quoted(i.reason()), i.command_id());
    }
    check(interpretations_.write(i), bus::topics::kInterpretation.name);
}

void BusOutputs::suggestion_response(const msg::SuggestionResponse& r)
{
    check(responses_.write(r), bus::topics::kSuggestionResponse.name);
    if (on_response) {
        on_response(r);
    }
}

void BusOutputs::program(const msg::Program& p)
{
    spdlog::info("library program={} revision={} primitives={}", p.name(), p.revision(), p.primitives().size());
    check(library_.write(p), bus::topics::kProgramLibrary.name);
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
    check(library_.dispose(key), bus::topics::kProgramLibrary.name);
}

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    if (requests_.matched() > 0) {
        requests_.wait_for_acknowledgments(timeout);
    }
    if (interpretations_.matched() > 0) {
        interpretations_.wait_for_acknowledgments(timeout);
    }
    if (library_.matched() > 0) {
        library_.wait_for_acknowledgments(timeout);
    }
}

IntentionBus::IntentionBus(bus::Participant& p, BusOutputs& lines)
    : lines_(lines), trellis_(p.publisher(bus::topics::kTrellis)), suggestions_(p.publisher(bus::topics::kSuggestion)),
      requests_(p.publisher(bus::topics::kTaskRequest))
{
}

void IntentionBus::trellis(const msg::IntentionTrellis& t) { check(trellis_.write(t), bus::topics::kTrellis.name); }

void IntentionBus::suggestion(const msg::Suggestion& s)
{
    check(suggestions_.write(s), bus::topics::kSuggestion.name);
    if (on_suggestion) {
        on_suggestion(s);
    }
}

void IntentionBus::flush(std::chrono::milliseconds timeout)
{
    if (requests_.matched() > 0) {
        requests_.wait_for_acknowledgments(timeout);
    }
    if (suggestions_.matched() > 0) {
        suggestions_.wait_for_acknowledgments(timeout);
    }
}

void IntentionBus::request(const msg::TaskRequest& r)
{
    spdlog::info("suggestion request robot_id={} request_id={} primitives={}", r.robot_id(), r.request_id(),
                 r.primitives().size());
    check(requests_.write(r), bus::topics::kTaskRequest.name);
}

}  // namespace pbi::interpret_service
