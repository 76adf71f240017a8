#include "arbiter_service/bus_adapter.hpp"

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "app/log.hpp"

namespace pbi::arbiter_service {

BusOutputs::BusOutputs(bus::Participant& p)
    : command_(p.publisher(bus::topics::kPrimitiveCommand)), status_(p.publisher(bus::topics::kTaskStatus)),
      program_(p.publisher(bus::topics::kProgramCommand))
{
}

namespace {

const char* outcome_name(msg::ArbitrationOutcome o)
{
    switch (o) {
    case msg::ARBITRATION_NONE: return "none";
    case msg::ARBITRATION_START: return "start";
    case msg::ARBITRATION_FIFO: return "fifo";
    case msg::ARBITRATION_PREEMPTION: return "preemption";
    case msg::ARBITRATION_OVERRIDE: return "override";
    case msg::ARBITRATION_REJECT: return "reject";
    case msg::ARBITRATION_RESUME: return "resume";
    case msg::ARBITRATION_COMPLETE: return "complete";
    }
    return "?";
}
}  // namespace

void BusOutputs::command(const msg::PrimitiveCommand& c)
{
    app::warn_if_failed(command_.write(c), bus::topics::kPrimitiveCommand.name);
}
void BusOutputs::status(const msg::ArbitrationStatus& s)
{
    if (overload_) {
        overload_->note_status(s);
    }
    app::warn_if_failed(status_.write(s), bus::topics::kTaskStatus.name);
}
void BusOutputs::program(const msg::Program& p)
{
    msg::ProgramCommand c;
    c.command_id("arbiter-" + std::to_string(::getpid()) + "-save-" + std::to_string(++saves_));
    c.stamp(p.modified());
    c.action(msg::PROGRAM_SAVE);
    c.target(p);
    c.source("arbiter");
    spdlog::info("program recorded name={} primitives={} command_id={}", p.name(), p.primitives().size(), c.command_id());
    if (program_.matched() == 0) {
        spdlog::warn("program not stored name={} reason=\"no pbi-interpret reads {}: the program runs from the "
                     "arbiter's copy until it exits\"",
                     p.name(), bus::topics::kProgramCommand.name);
    }
    app::warn_if_failed(program_.write(c), bus::topics::kProgramCommand.name);
}
void BusOutputs::decision(const std::string& robot_id, msg::ArbitrationOutcome outcome, const std::string& request_id,
                          const std::string& reason)
{
    if (outcome == msg::ARBITRATION_REJECT) {
        spdlog::warn("decision robot_id={} request_id={} outcome={} reason=\"{}\"", robot_id, request_id,
                     outcome_name(outcome), reason);
    } else {
        spdlog::debug("decision robot_id={} request_id={} outcome={} reason=\"{}\"", robot_id, request_id,
                      outcome_name(outcome), reason);
    }
}

bool RequestArrivals::push(const msg::TaskRequest& r, std::size_t lane)
{
    if (!overload_.within_rate(r, std::chrono::steady_clock::now())) {
        return true;
    }
    return inbox_.push(ArrivedRequest{r, ++arrivals_}, lane);
}

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    if (command_.matched() > 0) {
        command_.wait_for_acknowledgments(timeout);
    }
    if (status_.matched() > 0) {
        status_.wait_for_acknowledgments(timeout);
    }
    if (program_.matched() > 0) {
        program_.wait_for_acknowledgments(timeout);
    }
}

}  // namespace pbi::arbiter_service
