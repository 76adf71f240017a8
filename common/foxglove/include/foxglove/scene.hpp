// What Foxglove's 3D panel draws, derived from PBI's samples, in Foxglove's own schemas
// with JSON encoding (foxglove.SceneUpdate, foxglove.FrameTransforms, foxglove.Grid):
//   - the robot: a disc of its radius with an arrow along its heading, in frame "world",
//     and the transform world -> <robot_id>;
//   - its planned path, a line strip;
//   - a pointing target (a gesture's POINT parameters) as a sphere, an area (POINTS) as a
//     closed line, each for a few seconds;
//   - the ghost of a suggestion: a translucent disc where the suggested program's next
//     Goto ends;
//   - the probability grid map, one float32 per cell.
// Each SceneUpdate holds one entity, named by what it shows ("robot/cye", "path/cye",
// "gesture/<event_id>", "ghost/cye"): the bridge coalesces per entity.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <pbi_idl/pbi.h>

namespace pbi::foxglove {

inline constexpr const char* kWorldFrame = "world";

// The derived channels: topic, schema name, the bus topics each is made from, and
// whether a late subscriber gets the newest of each key at once (the map).
struct DerivedChannel {
    const char* topic;
    const char* schema_name;
    std::vector<const char*> sources;
    bool cached = false;
};
const std::vector<DerivedChannel>& derived_channels();

struct SceneParams {
    double robot_radius = 0.2;     // m, the drawn body (the simulated Cye's)
    double gesture_lifetime = 5;   // s a pointing target stays drawn
    double ghost_lifetime = 10;    // s a suggestion's ghost stays drawn
};

// A message of a derived channel: its channel's topic, its key (the entity, the robot),
// the JSON.
struct Derived {
    std::string channel, key, json;
};
// Every derived message a sample of a PBI topic makes (`sample` is of the topic's type).
std::vector<Derived> derive(const std::string& topic, const void* sample, const SceneParams& p = {});

// (entity id, SceneUpdate JSON) for a sample; nothing when it shows nothing.
std::vector<std::pair<std::string, std::string>> scene_of(const msg::RobotState& s, const SceneParams& p = {});
std::vector<std::pair<std::string, std::string>> scene_of(const msg::RobotPath& s, const SceneParams& p = {});
std::vector<std::pair<std::string, std::string>> scene_of(const msg::GestureEvent& s, const SceneParams& p = {});
std::vector<std::pair<std::string, std::string>> scene_of(const msg::Suggestion& s, const SceneParams& p = {});

// foxglove.FrameTransforms: world -> the robot's frame (named by its id).
std::string frame_transforms_of(const msg::RobotState& s);
// foxglove.Grid of the map: cell (0, 0) at the map's origin pose, a float32 "occupancy"
// field per cell, rows along x, base64 data as Foxglove's JSON encoding has bytes.
std::string grid_of(const msg::GridMap& m);

}  // namespace pbi::foxglove
