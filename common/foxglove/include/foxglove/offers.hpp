// The channels a bridge of PBI topics offers, for the topics at hand (what the bus has,
// what a recording holds):
//   - every PBI topic among them, as CDR with idl/pbi.idl as its omgidl schema (the bytes
//     and schema the MCAP recorder writes); state and stream topics keep the newest per
//     key for a slow client, state topics are also cached for late subscribers;
//   - each derived channel (foxglove/scene.hpp) with a source among them, as JSON with
//     Foxglove's own JSON schema (@foxglove/schemas, embedded at build time).
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "foxglove/bridge.hpp"

namespace pbi::foxglove {

std::vector<Offer> offers_for(const std::set<std::string>& topics);

// Foxglove's JSON schema of "foxglove.SceneUpdate", "foxglove.FrameTransforms" or
// "foxglove.Grid"; empty for another name.
std::string_view json_schema(std::string_view name);

}  // namespace pbi::foxglove
