#include "hand/msg.hpp"

#include <pbi_idl/pbi_reflect.hpp>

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

hmm::Expected<HandSample> from_msg(const msg::GloveSample& m)
{
    if (m.hand() != msg::HAND_LEFT && m.hand() != msg::HAND_RIGHT) {
        return hmm::Error("GloveSample field 'hand': " + std::to_string(static_cast<int>(m.hand())) +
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

msg::GestureEvent to_msg(const SpottedGesture& g, const std::string& event_id)
{
    msg::GestureEvent e;
    e.event_id(event_id);
    e.user_id(g.user_id);
    e.symbol(g.symbol);
    e.hand(g.hands == Hands::kLeft ? msg::HAND_LEFT : g.hands == Hands::kRight ? msg::HAND_RIGHT : msg::HAND_BOTH);
    e.start_time(g.start_ns);
    e.end_time(g.end_ns);
    e.score(g.score);
    std::vector<msg::Parameter> params;
    for (const Param& p : g.params) {
        msg::Parameter m;
        m.name(p.name);
        switch (p.kind) {
        case Param::Kind::kScalar: m.kind(msg::PARAMETER_SCALAR); break;
        case Param::Kind::kVector: m.kind(msg::PARAMETER_VECTOR); break;
        case Param::Kind::kPoint: m.kind(msg::PARAMETER_POINT); break;
        case Param::Kind::kPoints: m.kind(msg::PARAMETER_POINTS); break;
        case Param::Kind::kWord: m.kind(msg::PARAMETER_WORD); break;
        }
        m.values(p.values);
        std::vector<msg::Point3> pts;
        for (const Eigen::Vector3d& v : p.points) {
            msg::Point3 q;
            q.x(v.x());
            q.y(v.y());
            q.z(v.z());
            pts.push_back(q);
        }
        m.points(pts);
        m.word(p.word);
        params.push_back(m);
    }
    e.parameters(params);
    return e;
}

hmm::Expected<RecordingReader> RecordingReader::open(const std::string& path)
{
    RecordingReader r(path);
    if (!r.in_) return hmm::Error(path + ": cannot open the glove recording");
    return r;
}

void RecordingReader::rewind()
{
    in_.clear();
    in_.seekg(0);
    line_ = 0;
}

hmm::Expected<std::optional<HandSample>> RecordingReader::next()
{
    std::string text;
    while (std::getline(in_, text)) {
        ++line_;
        if (text.find_first_not_of(" \t\r") == std::string::npos || text[0] == '#') continue;
        const std::string where = path_ + ":" + std::to_string(line_) + ": ";
        msg::GloveSample m;
        try {
            msg::from_json(nlohmann::ordered_json::parse(text), m, "");
        } catch (const std::exception& e) {
            return hmm::Error(where + e.what());
        }
        auto s = from_msg(m);
        if (!s) return hmm::Error(where + s.error().message());
        return std::optional<HandSample>(std::move(*s));
    }
    return std::optional<HandSample>();
}

}  // namespace pbi::hand
