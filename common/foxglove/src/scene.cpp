#include "foxglove/scene.hpp"

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

namespace pbi::foxglove {

namespace {

using json = nlohmann::json;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json time_of(int64_t ns)
{
    if (ns < 0) ns = 0;
    return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}};
}
json duration_of(double s)
{
    const auto ns = static_cast<int64_t>(s * 1e9);
    return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}};
}
json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
// A rotation by theta about z.
json yaw(double theta) { return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(theta / 2)}, {"w", std::cos(theta / 2)}}; }
json pose(double x, double y, double z, double theta) { return {{"position", vec3(x, y, z)}, {"orientation", yaw(theta)}}; }
json colour(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

// An entity with every primitive list present (the schema requires them).
json entity(const std::string& id, int64_t stamp, double lifetime_s)
{
    json e{{"timestamp", time_of(stamp)}, {"frame_id", kWorldFrame}, {"id", id}, {"lifetime", duration_of(lifetime_s)},
           {"frame_locked", false}, {"metadata", json::array()}};
    for (const char* list : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
        e[list] = json::array();
    }
    return e;
}

std::vector<std::pair<std::string, std::string>> one(const json& e)
{
    return {{e["id"].get<std::string>(), dump({{"deletions", json::array()}, {"entities", {e}}})}};
}

json disc(double x, double y, double radius, const json& c)
{
    return {{"pose", pose(x, y, 0.05, 0)}, {"size", vec3(2 * radius, 2 * radius, 0.1)}, {"bottom_scale", 1.0},
            {"top_scale", 1.0}, {"color", c}};
}

json line(const std::vector<json>& points, bool closed, const json& c)
{
    return {{"type", closed ? 1 : 0},  // LINE_STRIP, LINE_LOOP
            {"pose", pose(0, 0, 0, 0)},
            {"thickness", 0.03},
            {"scale_invariant", false},
            {"points", points},
            {"color", c},
            {"colors", json::array()},
            {"indices", json::array()}};
}

json text(double x, double y, double z, const std::string& t)
{
    return {{"pose", pose(x, y, z, 0)}, {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
            {"color", colour(1, 1, 1, 1)}, {"text", t}};
}

const msg::Parameter* parameter(const std::vector<msg::Parameter>& ps, msg::ParameterKind kind)
{
    for (const auto& p : ps) {
        if (p.kind() == kind && !p.points().empty()) return &p;
    }
    return nullptr;
}

std::string base64(const unsigned char* data, std::size_t n)
{
    static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((n + 2) / 3 * 4);
    for (std::size_t i = 0; i < n; i += 3) {
        const uint32_t v = (uint32_t{data[i]} << 16) | (i + 1 < n ? uint32_t{data[i + 1]} << 8 : 0) |
                           (i + 2 < n ? uint32_t{data[i + 2]} : 0);
        out.push_back(abc[(v >> 18) & 63]);
        out.push_back(abc[(v >> 12) & 63]);
        out.push_back(i + 1 < n ? abc[(v >> 6) & 63] : '=');
        out.push_back(i + 2 < n ? abc[v & 63] : '=');
    }
    return out;
}

}  // namespace

const std::vector<DerivedChannel>& derived_channels()
{
    static const std::vector<DerivedChannel> all{
        {"/pbi/scene", "foxglove.SceneUpdate",
         {"pbi/robot/state", "pbi/robot/path", "pbi/gesture", "pbi/intention/suggestion"}},
        {"/pbi/tf", "foxglove.FrameTransforms", {"pbi/robot/state"}},
        {"/pbi/map", "foxglove.Grid", {"pbi/robot/map"}, true},
    };
    return all;
}

std::vector<Derived> derive(const std::string& topic, const void* sample, const SceneParams& p)
{
    std::vector<Derived> out;
    auto scene = [&](const auto& typed) {
        for (auto& [entity, update] : scene_of(typed, p)) out.push_back({"/pbi/scene", std::move(entity), std::move(update)});
    };
    if (topic == "pbi/robot/state") {
        const auto& s = *static_cast<const msg::RobotState*>(sample);
        scene(s);
        out.push_back({"/pbi/tf", s.robot_id(), frame_transforms_of(s)});
    } else if (topic == "pbi/robot/path") {
        scene(*static_cast<const msg::RobotPath*>(sample));
    } else if (topic == "pbi/gesture") {
        scene(*static_cast<const msg::GestureEvent*>(sample));
    } else if (topic == "pbi/intention/suggestion") {
        scene(*static_cast<const msg::Suggestion*>(sample));
    } else if (topic == "pbi/robot/map") {
        const auto& m = *static_cast<const msg::GridMap*>(sample);
        out.push_back({"/pbi/map", m.robot_id(), grid_of(m)});
    }
    return out;
}

std::vector<std::pair<std::string, std::string>> scene_of(const msg::RobotState& s, const SceneParams& p)
{
    const auto& q = s.pose();
    json e = entity("robot/" + s.robot_id(), s.stamp(), 0);
    e["cylinders"].push_back(disc(q.x(), q.y(), p.robot_radius, colour(0.2, 0.5, 0.9, 1)));
    e["arrows"].push_back({{"pose", pose(q.x(), q.y(), 0.12, q.theta())},
                           {"shaft_length", p.robot_radius},
                           {"shaft_diameter", 0.03},
                           {"head_length", 0.08},
                           {"head_diameter", 0.08},
                           {"color", colour(1, 1, 1, 1)}});
    e["texts"].push_back(text(q.x(), q.y(), 0.35, s.robot_id() + (s.active_primitive().empty() ? "" : ": " + s.active_primitive())));
    return one(e);
}

std::vector<std::pair<std::string, std::string>> scene_of(const msg::RobotPath& s, const SceneParams&)
{
    std::vector<json> points;
    for (const auto& w : s.waypoints()) points.push_back(vec3(w.x(), w.y(), 0.02));
    json e = entity("path/" + s.robot_id(), s.stamp(), 0);
    if (points.size() >= 2) e["lines"].push_back(line(points, false, colour(0.1, 0.8, 0.3, 1)));
    return one(e);  // an empty path clears the drawn one
}

std::vector<std::pair<std::string, std::string>> scene_of(const msg::GestureEvent& s, const SceneParams& p)
{
    json e = entity("gesture/" + s.event_id(), s.end_time(), p.gesture_lifetime);
    if (const auto* target = parameter(s.parameters(), msg::PARAMETER_POINT)) {
        const auto& t = target->points()[0];
        e["spheres"].push_back({{"pose", pose(t.x(), t.y(), 0.05, 0)}, {"size", vec3(0.15, 0.15, 0.15)},
                                {"color", colour(1, 0.6, 0, 0.9)}});
        e["texts"].push_back(text(t.x(), t.y(), 0.25, s.symbol()));
    } else if (const auto* area = parameter(s.parameters(), msg::PARAMETER_POINTS)) {
        std::vector<json> corners;
        for (const auto& c : area->points()) corners.push_back(vec3(c.x(), c.y(), 0.03));
        e["lines"].push_back(line(corners, true, colour(1, 0.6, 0, 0.9)));
    } else {
        return {};
    }
    return one(e);
}

std::vector<std::pair<std::string, std::string>> scene_of(const msg::Suggestion& s, const SceneParams& p)
{
    for (const auto& call : s.remaining()) {
        if (call.primitive() != "Goto") continue;
        const auto* goal = parameter(call.parameters(), msg::PARAMETER_POINT);
        if (goal == nullptr) continue;
        const auto& g = goal->points()[0];
        json e = entity("ghost/" + s.robot_id(), s.stamp(), p.ghost_lifetime);
        e["cylinders"].push_back(disc(g.x(), g.y(), p.robot_radius, colour(0.6, 0.6, 1, 0.35)));
        e["texts"].push_back(text(g.x(), g.y(), 0.35, "suggested: " + s.program_name()));
        return one(e);
    }
    return {};
}

std::string frame_transforms_of(const msg::RobotState& s)
{
    const auto& q = s.pose();
    return dump({{"transforms",
                  {{{"timestamp", time_of(s.stamp())},
                    {"parent_frame_id", kWorldFrame},
                    {"child_frame_id", s.robot_id()},
                    {"translation", vec3(q.x(), q.y(), 0)},
                    {"rotation", yaw(q.theta())}}}}});
}

std::string grid_of(const msg::GridMap& m)
{
    std::vector<unsigned char> bytes(m.occupancy().size() * 4);
    for (std::size_t i = 0; i < m.occupancy().size(); ++i) {
        const float v = m.occupancy()[i];
        uint32_t u;
        std::memcpy(&u, &v, 4);
        for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<unsigned char>((u >> (8 * b)) & 0xff);  // little-endian
    }
    const auto& o = m.origin();
    return dump({{"timestamp", time_of(m.stamp())},
                 {"frame_id", kWorldFrame},
                 {"pose", pose(o.x(), o.y(), 0, o.theta())},
                 {"column_count", m.width()},
                 {"cell_size", {{"x", m.resolution()}, {"y", m.resolution()}}},
                 {"row_stride", m.width() * 4},
                 {"cell_stride", 4},
                 {"fields", {{{"name", "occupancy"}, {"offset", 0}, {"type", 7}}}},  // FLOAT32
                 {"data", base64(bytes.data(), bytes.size())}});
}

}  // namespace pbi::foxglove
