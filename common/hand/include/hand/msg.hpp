// Conversion between the hand library's HandSample and the pbi/glove topic type
// (GloveSample, idl/pbi.idl). No DDS here.
#pragma once

#include <pbi_idl/pbi.h>

#include "base/status.hpp"
#include "hand/sample.hpp"

namespace pbi::hand {

msg::GloveSample to_msg(const HandSample& s);
// HAND_BOTH is not a glove: an error naming the field.
base::Expected<HandSample> from_msg(const msg::GloveSample& m);

}  // namespace pbi::hand
