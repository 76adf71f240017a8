#include "gesture_service/entry_gate.hpp"

#include <cmath>
#include <utility>

#include <spdlog/fmt/fmt.h>

namespace pbi::gesture_service {

std::optional<std::string> absurd(const msg::GloveSample& m)
{
    auto beyond = [](const std::string& field, double v, double limit) -> std::optional<std::string> {
        if (std::abs(v) > limit) {
            return field + " = " + fmt::format("{:g}", v) + " beyond +-" + fmt::format("{:g}", limit);
        }
        return std::nullopt;
    };
    if (m.hand() != msg::HAND_LEFT && m.hand() != msg::HAND_RIGHT) {
        return "hand = " + std::to_string(static_cast<int>(m.hand())) + " is not HAND_LEFT or HAND_RIGHT";
    }
    for (std::size_t j = 0; j < m.joint_angles().size(); ++j) {
        if (auto why = beyond("joint_angles[" + std::to_string(j) + "]", m.joint_angles()[j], kMaxJointAngle)) return why;
    }
    const msg::Pose3& w = m.wrist();
    for (auto [field, v] : {std::pair{"wrist.position.x", w.position().x()}, std::pair{"wrist.position.y", w.position().y()},
                            std::pair{"wrist.position.z", w.position().z()}}) {
        if (auto why = beyond(field, v, kMaxWristCoordinate)) return why;
    }
    for (auto [field, v] : {std::pair{"wrist.qw", w.qw()}, std::pair{"wrist.qx", w.qx()}, std::pair{"wrist.qy", w.qy()},
                            std::pair{"wrist.qz", w.qz()}}) {
        if (auto why = beyond(field, v, kMaxQuaternion)) return why;
    }
    return std::nullopt;
}

}  // namespace pbi::gesture_service
