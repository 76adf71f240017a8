#include "gesture/msg.hpp"

#include <vector>

namespace pbi::gesture {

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

}  // namespace pbi::gesture
