#include "hand/joints.hpp"

namespace pbi::hand {

namespace {
constexpr std::string_view kNames[kNumJoints] = {
    "thumb_roll",  "thumb_mcp",  "thumb_ip",  "thumb_abduction",
    "index_mcp",   "index_pip",  "index_dip",
    "middle_mcp",  "middle_pip", "middle_dip", "middle_index_abduction",
    "ring_mcp",    "ring_pip",   "ring_dip",   "ring_middle_abduction",
    "pinkie_mcp",  "pinkie_pip", "pinkie_dip", "pinkie_ring_abduction",
    "palm_arch",   "wrist_pitch", "wrist_yaw",
};
}  // namespace

std::string_view joint_name(int joint)
{
    return joint >= 0 && joint < kNumJoints ? kNames[joint] : std::string_view("?");
}

JointRange joint_range(int joint)
{
    switch (joint) {
    case kWristPitch: return {-1.6, 1.6};
    case kWristYaw: return {-1.0, 1.0};
    case kThumbRoll: return {-1.0, 2.0};
    case kThumbAbduction:
    case kMiddleIndexAbduction:
    case kRingMiddleAbduction:
    case kPinkieRingAbduction: return {-0.8, 1.6};
    default: return {-0.8, 2.4};  // flexion joints and the palm arch
    }
}

}  // namespace pbi::hand
