// The one check of a PrimitiveCall against the PrimitiveSpecs a robot advertises in its
// RobotCapabilities. The arbiter runs it on every primitive of a task before it starts;
// each executor runs it on every command before it moves, so both refuse the same calls
// with the same reason.
//
// The reason is one line that names the primitive, the parameter and the value:
//   "Goto: parameter 'position' x = 11 m is outside [-10, 10]"
//   "Vacuum: parameter 'state' = 'maybe' is not one of 'on', 'off'"
//   "unknown primitive 'Fly': this robot (mobile-vacuum) runs Goto, Move, Stop, Vacuum"
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

namespace pbi::primitive {

// Whether a parameter of the spec may be left out of a call (it has a default).
using MayOmit = std::function<bool(const std::string& parameter)>;
// The arbiter's rule: the spec does not say which parameters have defaults, so a missing
// one is left to the executor, which knows.
inline bool any_may_be_omitted(const std::string&) { return true; }

// Why `call` does not fit `spec` (an unknown, duplicated or missing parameter, the wrong
// kind or count of values, a non-finite value, a value outside [min_value, max_value], a
// word not allowed), or nullopt when it fits. `call.primitive()` is not compared with
// `spec.name()`: the caller found the spec by name.
std::optional<std::string> check_call(const msg::PrimitiveCall& call, const msg::PrimitiveSpec& spec,
                                      const MayOmit& may_omit);

// As check_call, after finding the spec of `call.primitive()` among `specs`; an unknown
// primitive names those the robot (of `robot_kind`) runs.
std::optional<std::string> check_call(const msg::PrimitiveCall& call, const std::vector<msg::PrimitiveSpec>& specs,
                                      const std::string& robot_kind, const MayOmit& may_omit);

// "a scalar", "a vector", "a point", "points", "a word".
const char* kind_name(msg::ParameterKind kind);

}  // namespace pbi::primitive
