#include "interpret_service/core.hpp"

#include <utility>

#include <spdlog/spdlog.h>

namespace pbi::interpret_service {

namespace {

interpretation::InterpreterConfig with_prefix(interpretation::InterpreterConfig c, const std::string& prefix)
{
    c.id_prefix = prefix;
    return c;
}

intention::MonitorSeamConfig seam_config(const InterpretConfig& config, const std::string& prefix)
{
    intention::MonitorSeamConfig c = config.seam;
    c.robots.clear();
    for (const auto& r : config.interpreter.robots) {
        c.robots.push_back(r.id);
    }
    c.id_prefix = prefix + "g";
    return c;
}

}  // namespace

Core::Core(const InterpretConfig& config, interpretation::Semantics semantics, store::ProgramLibrary& library,
           Outputs& out, const std::string& id_prefix, Clock clock)
    : out_(out), clock_(std::move(clock)), prefix_(id_prefix),
      interp_(std::move(semantics), with_prefix(config.interpreter, id_prefix), interp_port_),
      keeper_(library, interp_port_, id_prefix + "c")
{
    interp_.set_program_lookup([&library](const std::string& name) { return library.find(name); });
    if (config.intention) {
        seam_ = std::make_unique<intention::MonitorSeam>(seam_config(config, id_prefix), seam_port_, clock_);
    }
}

void Core::start()
{
    keeper_.publish_all();
    library_changed();
    if (seam_) {
        seam_->restore();
    }
}

void Core::handle(const Inbound& item, int64_t now)
{
    if (const auto* e = std::get_if<msg::SpeechEvent>(&item)) {
        interp_.on_speech(*e, now);
        pass_answers();
    } else if (const auto* g = std::get_if<msg::GestureEvent>(&item)) {
        interp_.on_gesture(*g, now);
        pass_answers();
    } else if (const auto* s = std::get_if<msg::Suggestion>(&item)) {
        if (!own_suggestions_.echo(*s)) {
            interp_.on_suggestion(*s);
        }
    } else if (const auto* c = std::get_if<msg::ProgramCommand>(&item)) {
        spdlog::info("program_command id={} action={} program={} source={}", c->command_id(), static_cast<int>(c->action()),
                     c->target().name(), c->source());
        keeper_.on_command(*c, now);
        library_changed();
    } else if (const auto* a = std::get_if<msg::ArbitrationStatus>(&item)) {
        interp_.on_task_status(*a);
        if (seam_) {
            seam_->on_task_status(*a);
        }
    } else if (const auto* r = std::get_if<msg::RobotState>(&item)) {
        if (seam_) {
            seam_->on_robot_state(*r);
        }
    } else if (const auto* answer = std::get_if<msg::SuggestionResponse>(&item)) {
        if (!own_responses_.echo(*answer) && seam_) {
            seam_->on_response(*answer);
        }
    } else if (seam_) {
        seam_->on_primitive_status(std::get<msg::PrimitiveStatus>(item));
    }
}

void Core::tick(int64_t now)
{
    interp_.tick(now);
    pass_answers();
    if (seam_) {
        seam_->tick(now);
    }
}

void Core::keep(const msg::Program& p)
{
    // The keeper's answer ("saved program one rev 2") names this id.
    keeper_.save(p, "interpret", prefix_ + "keep-" + std::to_string(++kept_), clock_());
    library_changed();
}

void Core::library_changed()
{
    if (seam_) {
        seam_->on_library(keeper_.library().programs());
    }
}

void Core::pass_answers()
{
    for (const auto& a : std::exchange(answers_, {})) {
        if (seam_) {
            seam_->on_response(a);
        }
    }
}

void Core::InterpreterPort::request(const msg::TaskRequest& r)
{
    core_.out_.request(r);
    if (core_.seam_) {
        core_.seam_->on_user_request(r);
    }
}

void Core::InterpreterPort::suggestion_response(const msg::SuggestionResponse& r)
{
    core_.own_responses_.wrote(r);
    core_.out_.suggestion_response(r);
    core_.answers_.push_back(r);
}

void Core::SeamPort::suggestion(const msg::Suggestion& s)
{
    core_.own_suggestions_.wrote(s);
    core_.out_.suggestion(s);
    core_.interp_.on_suggestion(s);
}

}  // namespace pbi::interpret_service
