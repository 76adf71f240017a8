// The 22 joint angles of a CyberGlove (thesis 3.5), in the device's sensor order.
//
// Angles are radians relative to the hand lying flat on a table (the calibration pose):
// flexion is positive towards the palm, abduction positive when the fingers spread, thumb
// roll positive when the thumb rotates across the palm, wrist pitch positive in flexion
// (palm towards the forearm), wrist yaw positive towards the thumb. The same numbers mean
// the same anatomy on a left and a right glove.
#pragma once

#include <array>
#include <string_view>

namespace pbi::hand {

inline constexpr int kNumJoints = 22;
using Angles = std::array<double, kNumJoints>;

enum Joint : int {
    kThumbRoll = 0,
    kThumbMcp,
    kThumbIp,
    kThumbAbduction,
    kIndexMcp,
    kIndexPip,
    kIndexDip,
    kMiddleMcp,
    kMiddlePip,
    kMiddleDip,
    kMiddleIndexAbduction,
    kRingMcp,
    kRingPip,
    kRingDip,
    kRingMiddleAbduction,
    kPinkieMcp,
    kPinkiePip,
    kPinkieDip,
    kPinkieRingAbduction,
    kPalmArch,
    kWristPitch,
    kWristYaw,
};

// Short sensor name, e.g. "index_pip".
std::string_view joint_name(int joint);

// The physically possible range of a joint (with a margin for calibration error); a glove
// reading outside it is a broken sensor or a bad frame, never a hand.
struct JointRange {
    double min;  // rad
    double max;  // rad
};
JointRange joint_range(int joint);

}  // namespace pbi::hand
