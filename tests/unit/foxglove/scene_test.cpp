// The derived scene against values worked out by hand: where each entity is drawn, the
// heading as a quaternion, the grid's bytes, and which derived messages a sample makes.
#include "foxglove/scene.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pbi_idl/parameters.hpp>

namespace pbi::foxglove {
namespace {

using json = nlohmann::json;

json only_entity(const std::vector<std::pair<std::string, std::string>>& updates, const std::string& id)
{
    EXPECT_EQ(updates.size(), 1u);
    if (updates.size() != 1) return json();
    EXPECT_EQ(updates[0].first, id);
    const json u = json::parse(updates[0].second);
    EXPECT_EQ(u["entities"].size(), 1u);
    EXPECT_EQ(u["entities"][0]["id"], id);
    return u["entities"][0];
}

TEST(FoxgloveScene, TheRobotIsADiscWithAnArrowAlongItsHeadingAndItsFrame)
{
    msg::RobotState s;
    s.robot_id("cye");
    s.stamp(1'500'000'000);  // 1.5 s
    s.pose().x(1.25);
    s.pose().y(-0.5);
    s.pose().theta(M_PI / 2);
    s.active_primitive("Goto");
    const json e = only_entity(scene_of(s, {.robot_radius = 0.3}), "robot/cye");
    EXPECT_EQ(e["timestamp"], json::parse(R"({"sec":1,"nsec":500000000})"));
    EXPECT_EQ(e["frame_id"], "world");
    EXPECT_EQ(e["cylinders"][0]["pose"]["position"]["x"], 1.25);
    EXPECT_EQ(e["cylinders"][0]["pose"]["position"]["y"], -0.5);
    EXPECT_DOUBLE_EQ(e["cylinders"][0]["size"]["x"].get<double>(), 0.6);  // the diameter
    const json q = e["arrows"][0]["pose"]["orientation"];  // a quarter turn about z: (0, 0, sin 45°, cos 45°)
    EXPECT_DOUBLE_EQ(q["z"].get<double>(), std::sqrt(0.5));
    EXPECT_DOUBLE_EQ(q["w"].get<double>(), std::sqrt(0.5));
    EXPECT_EQ(e["texts"][0]["text"], "cye: Goto");

    const json tf = json::parse(frame_transforms_of(s))["transforms"][0];
    EXPECT_EQ(tf["parent_frame_id"], "world");
    EXPECT_EQ(tf["child_frame_id"], "cye");
    EXPECT_EQ(tf["translation"], json::parse(R"({"x":1.25,"y":-0.5,"z":0.0})"));
    EXPECT_DOUBLE_EQ(tf["rotation"]["z"].get<double>(), std::sqrt(0.5));
}

TEST(FoxgloveScene, PointingIsASphereAnAreaAClosedLineAndAWaveNothing)
{
    msg::GestureEvent point;
    point.event_id("g1");
    point.symbol("Point");
    point.end_time(2'000'000'000);
    point.parameters({msg::point_parameter("target", 2.0, 1.0)});
    const json e = only_entity(scene_of(point, {.gesture_lifetime = 4}), "gesture/g1");
    EXPECT_EQ(e["spheres"][0]["pose"]["position"]["x"], 2.0);
    EXPECT_EQ(e["spheres"][0]["pose"]["position"]["y"], 1.0);
    EXPECT_EQ(e["lifetime"], json::parse(R"({"sec":4,"nsec":0})"));

    msg::GestureEvent area;
    area.event_id("g2");
    msg::Parameter corners;
    corners.name("area");
    corners.kind(msg::PARAMETER_POINTS);
    msg::Point3 a, b;
    a.x(0), a.y(0), b.x(1), b.y(2);
    corners.points({a, b});
    area.parameters({corners});
    const json l = only_entity(scene_of(area), "gesture/g2")["lines"][0];
    EXPECT_EQ(l["type"], 1);  // LINE_LOOP
    ASSERT_EQ(l["points"].size(), 2u);
    EXPECT_EQ(l["points"][1]["y"], 2.0);

    msg::GestureEvent wave;
    wave.event_id("g3");
    wave.parameters({msg::scalar_parameter("velocity", 0.3)});
    EXPECT_TRUE(scene_of(wave).empty());
}

TEST(FoxgloveScene, TheGhostStandsWhereTheSuggestionsNextGotoEnds)
{
    msg::Suggestion s;
    s.robot_id("cye");
    s.program_name("one");
    s.remaining({msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")}),
                 msg::primitive_call("Goto", {msg::point_parameter("position", 3.0, -1.0)}),
                 msg::primitive_call("Goto", {msg::point_parameter("position", 9.0, 9.0)})});
    const json e = only_entity(scene_of(s), "ghost/cye");
    EXPECT_EQ(e["cylinders"][0]["pose"]["position"]["x"], 3.0);
    EXPECT_EQ(e["cylinders"][0]["pose"]["position"]["y"], -1.0);
    EXPECT_EQ(e["texts"][0]["text"], "suggested: one");
    s.remaining({msg::primitive_call("GoHome")});
    EXPECT_TRUE(scene_of(s).empty());
}

TEST(FoxgloveScene, APathIsALineStripAndAnEmptyPathClearsIt)
{
    msg::RobotPath p;
    p.robot_id("cye");
    msg::Point3 a, b;
    a.x(0), b.x(1);
    p.waypoints({a, b});
    EXPECT_EQ(only_entity(scene_of(p), "path/cye")["lines"][0]["type"], 0);  // LINE_STRIP
    p.waypoints({});
    EXPECT_TRUE(only_entity(scene_of(p), "path/cye")["lines"].empty());
}

TEST(FoxgloveScene, TheGridIsTheMapsFloatsLittleEndianInBase64)
{
    msg::GridMap m;
    m.robot_id("cye");
    m.resolution(0.05);
    m.width(2);
    m.height(1);
    m.origin().x(-1.5);
    m.occupancy({1.0f, 0.5f});  // 0x3f800000, 0x3f000000 -> bytes 00 00 80 3f 00 00 00 3f
    const json g = json::parse(grid_of(m));
    EXPECT_EQ(g["data"], "AACAPwAAAD8=");
    EXPECT_EQ(g["column_count"], 2);
    EXPECT_EQ(g["row_stride"], 8);
    EXPECT_EQ(g["cell_stride"], 4);
    EXPECT_EQ(g["fields"], json::parse(R"([{"name":"occupancy","offset":0,"type":7}])"));
    EXPECT_EQ(g["pose"]["position"]["x"], -1.5);
}

TEST(FoxgloveScene, ASampleMakesTheDerivedMessagesOfItsTopic)
{
    msg::RobotState s;
    s.robot_id("cye");
    const auto from_state = derive("pbi/robot/state", &s);
    ASSERT_EQ(from_state.size(), 2u);
    EXPECT_EQ(from_state[0].channel, "/pbi/scene");
    EXPECT_EQ(from_state[0].key, "robot/cye");
    EXPECT_EQ(from_state[1].channel, "/pbi/tf");
    EXPECT_EQ(from_state[1].key, "cye");
    msg::GridMap m;
    m.robot_id("cye");
    const auto from_map = derive("pbi/robot/map", &m);
    ASSERT_EQ(from_map.size(), 1u);
    EXPECT_EQ(from_map[0].channel, "/pbi/map");
    msg::SpeechEvent speech;
    EXPECT_TRUE(derive("pbi/speech", &speech).empty());
    for (const auto& d : derived_channels()) {
        EXPECT_FALSE(d.sources.empty()) << d.topic;
    }
}

}  // namespace
}  // namespace pbi::foxglove
