// The error types of pbi::robot are base's (base/status.hpp): a value in the steady state,
// never an exception; the message is one line saying where, what, which value.
#pragma once

#include "base/status.hpp"

namespace pbi::robot {

using base::Error;
using base::Expected;

}  // namespace pbi::robot
