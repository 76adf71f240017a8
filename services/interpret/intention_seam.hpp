// The seam for intention recognition (thesis chapter 6) in pbi-interpret. The service
// hands what the recogniser needs to an IntentionSeam and calls tick() from its loop;
// common/intention's monitor (robot states, program-execution start/stop, the library ->
// trellis + suggestions) plugs in by implementing this and being made in main.cpp's
// make_intention(). The default does nothing. Suggestions it publishes on
// pbi/intention/suggestion come back to the interpreter (the service subscribes), so
// "yes"/"no" answer them; the answers go out on pbi/intention/response.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <pbi_idl/pbi.h>

namespace pbi::interpret_service {

class IntentionSeam {
public:
    virtual ~IntentionSeam() = default;
    // The whole library, at start and after every change.
    virtual void on_library(const std::map<std::string, msg::Program>& /*programs*/) {}
    // The arbiter's status: a running task with program_name set is a program executing;
    // its start and stop are the changes of that.
    virtual void on_task_status(const msg::ArbitrationStatus& /*status*/) {}
    // Robot poses, when wants_robot_state() (pbi/robot/state is 50 Hz per robot, so the
    // service subscribes only then).
    virtual bool wants_robot_state() const { return false; }
    virtual void on_robot_state(const msg::RobotState& /*state*/) {}
    // The robots' primitive statuses (RUNNING / SUCCEEDED / FAILED: the spans of a
    // program's primitives), when wants_primitive_status().
    virtual bool wants_primitive_status() const { return false; }
    virtual void on_primitive_status(const msg::PrimitiveStatus& /*status*/) {}
    // Every TaskRequest this service sent for the user's words and gestures (user
    // activity: a command the user gives while a suggestion is open).
    virtual void on_user_request(const msg::TaskRequest& /*request*/) {}
    // An answer to a suggestion (pbi/intention/response: the GUI's, and this service's own
    // for "yes"/"no", which may arrive twice: once directly, once over the bus).
    virtual void on_response(const msg::SuggestionResponse& /*response*/) {}
    // Called from the service loop at least every 100 ms.
    virtual void tick(int64_t /*now_ns*/) {}
};

}  // namespace pbi::interpret_service
