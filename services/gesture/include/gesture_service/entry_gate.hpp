// The plausibility check of pbi-gesture's entry gate (app::EntryGate refuses non-finite
// samples first, and counts both through app::Refusals): values no glove or tracker can
// send, whatever the user did. The field and value of the first one, or nothing:
//   hand not HAND_LEFT or HAND_RIGHT, a joint angle beyond +-kMaxJointAngle rad (a full
//   turn; hand::SampleValidator then checks each joint's own range), a wrist coordinate
//   beyond +-kMaxWristCoordinate m (10 km: a 1e300 pose), a quaternion component beyond
//   +-kMaxQuaternion (the validator checks its length).
#pragma once

#include <optional>
#include <string>

#include <pbi_idl/pbi.h>

namespace pbi::gesture_service {

inline constexpr double kMaxJointAngle = 6.283185307179586;
inline constexpr double kMaxWristCoordinate = 1e4;
inline constexpr double kMaxQuaternion = 10;
std::optional<std::string> absurd(const msg::GloveSample& sample);

}  // namespace pbi::gesture_service
