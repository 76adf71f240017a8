// Conversion of a spotted gesture into the pbi/gesture topic type (GestureEvent,
// idl/pbi.idl). No DDS here.
#pragma once

#include <string>

#include <pbi_idl/pbi.h>

#include "gesture/spotter.hpp"

namespace pbi::gesture {

msg::GestureEvent to_msg(const SpottedGesture& g, const std::string& event_id);

}  // namespace pbi::gesture
