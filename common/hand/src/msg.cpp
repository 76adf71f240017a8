#include "hand/msg.hpp"

namespace pbi::hand {

msg::GloveSample to_msg(const HandSample& s)
{
    msg::GloveSample m;
    m.hand(s.side == Side::kLeft ? msg::HAND_LEFT : msg::HAND_RIGHT);
    m.user_id(s.user_id);
    m.stamp(s.stamp_ns);
    m.seq(s.seq);
    m.joint_angles(s.angles);
    msg::Pose3 p;
    msg::Point3 pos;
    pos.x(s.wrist.translation().x());
    pos.y(s.wrist.translation().y());
    pos.z(s.wrist.translation().z());
    p.position(pos);
    const Eigen::Quaterniond q(s.wrist.linear());
    p.qw(q.w());
    p.qx(q.x());
    p.qy(q.y());
    p.qz(q.z());
    m.wrist(p);
    return m;
}

base::Expected<HandSample> from_msg(const msg::GloveSample& m)
{
    if (m.hand() != msg::HAND_LEFT && m.hand() != msg::HAND_RIGHT) {
        return base::Error("GloveSample field 'hand': " + std::to_string(static_cast<int>(m.hand())) +
                           " is not HAND_LEFT or HAND_RIGHT");
    }
    HandSample s;
    s.side = m.hand() == msg::HAND_LEFT ? Side::kLeft : Side::kRight;
    s.user_id = m.user_id();
    s.stamp_ns = m.stamp();
    s.seq = m.seq();
    s.angles = m.joint_angles();
    const msg::Pose3& p = m.wrist();
    // The quaternion's length is checked by SampleValidator; normalise nothing here so a
    // broken tracker shows as broken.
    const Eigen::Quaterniond q(p.qw(), p.qx(), p.qy(), p.qz());
    s.wrist = Eigen::Isometry3d::Identity();
    s.wrist.linear() = q.toRotationMatrix();
    s.wrist.translation() = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
    return s;
}

}  // namespace pbi::hand
