// The robot's own probability grid map (Map-N-Zap, thesis 3.4): built only from what
// the robot senses, free where its body went, occupied where it bumped, at the poses
// its odometry believes. Cells hold log-odds; 0 (p = 0.5) is unknown. Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "robot/geometry.hpp"

namespace pbi::robot {

struct GridSpec {
    double resolution = 0.05;   // m per cell
    Vec2 origin{-5, -5};        // world position of cell (0, 0)'s outer corner
    int width = 200;            // cells along x
    int height = 200;           // cells along y
};

struct Cell {
    int i = 0;  // along x
    int j = 0;  // along y
    bool operator==(const Cell&) const = default;
};

class ProbabilityGrid {
public:
    explicit ProbabilityGrid(GridSpec spec);

    const GridSpec& spec() const { return spec_; }
    bool inside(Cell c) const { return c.i >= 0 && c.j >= 0 && c.i < spec_.width && c.j < spec_.height; }
    bool inside(Vec2 p) const { return inside(cell(p)); }
    Cell cell(Vec2 p) const;
    Vec2 center(Cell c) const;
    std::size_t index(Cell c) const { return static_cast<std::size_t>(c.j) * spec_.width + c.i; }

    // Occupancy probability 0..1 (0.5 unknown, and outside the grid).
    double probability(Cell c) const;
    double probability(Vec2 p) const { return probability(cell(p)); }
    bool known(Cell c) const { return inside(c) && log_odds_[index(c)] != 0; }

    // Evidence that the disc at c of radius r is free (the robot's body was there).
    void observe_free(Vec2 c, double r);
    // Evidence that p is occupied (the robot bumped into it).
    void observe_occupied(Vec2 p);
    // Number of updates that changed some cell, so readers can tell a changed map.
    uint64_t revision() const { return revision_; }

    // Row-major probabilities, width * height values (GridMap's layout).
    std::vector<float> probabilities() const;

    static constexpr float kFree = -0.4f;      // log-odds per free observation
    static constexpr float kOccupied = 2.0f;   // log-odds per bump
    static constexpr float kClamp = 4.0f;

private:
    GridSpec spec_;
    std::vector<float> log_odds_;
    uint64_t revision_ = 0;
};

}  // namespace pbi::robot
