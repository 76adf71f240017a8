// Path planning on the robot's own map: A* over the 8-connected grid, the map's
// occupied cells grown by the robot's radius (lethal) plus a soft clearance cost, and
// unknown cells taken as free (the robot only learns obstacles by bumping into them,
// so it plans optimistically and replans after a bump). The path is shortened by
// line of sight. Pure function of its inputs; thread-compatible.
#pragma once

#include <vector>

#include "robot/expected.hpp"
#include "robot/grid_map.hpp"

namespace pbi::robot {

struct PlannerParams {
    double robot_radius = 0.2;        // m, the robot's body
    double margin = 0.05;             // m; a cell within radius + margin of an occupied cell is lethal
    double clearance = 0.15;          // m beyond the radius where cost rises toward obstacles
    double clearance_weight = 3.0;    // extra cost per metre at the obstacle's edge
    double occupied_threshold = 0.65; // probability above which a cell is an obstacle
    double start_escape = 0.35;       // m: a start inside the lethal zone may leave it this far
};

// Cells the robot's centre must not enter, and the cost field around them.
class CostMap {
public:
    CostMap(const ProbabilityGrid& map, const PlannerParams& params);
    bool lethal(Cell c) const { return !grid_.inside(c) || lethal_[grid_.index(c)] != 0; }
    bool lethal(Vec2 p) const { return lethal(grid_.cell(p)); }
    double penalty(Cell c) const { return grid_.inside(c) ? penalty_[grid_.index(c)] : 0.0; }
    // True when the straight segment a-b crosses no lethal cell.
    bool line_free(Vec2 a, Vec2 b) const;
    const ProbabilityGrid& grid() const { return grid_; }

private:
    const ProbabilityGrid& grid_;
    std::vector<uint8_t> lethal_;
    std::vector<float> penalty_;
};

// Waypoints from `start` (excluded) to `goal` (the last one, exact). Errors say why
// no path exists: the goal is off the map, inside or next to a known obstacle, or
// walled in by the obstacles found so far.
Expected<std::vector<Vec2>> plan_path(const ProbabilityGrid& map, Vec2 start, Vec2 goal, const PlannerParams& params);

}  // namespace pbi::robot
