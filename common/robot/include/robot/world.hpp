// The hidden world the simulated robot lives in: a rectangular room whose walls are
// its boundary, box obstacles, and pellets on the floor for the vacuum (thesis
// Appendix A: 0.2 g plastic pellets, 7 g per obstacle edge, 7 3/4 in from the edge).
// Only the simulation reads it; the robot's executor never does (it builds its own
// map from odometry and bumps).
//
// World file (deploy/worlds/*.world), one statement per line, '#' starts a comment,
// lengths in metres in the world frame (origin at the robot's home, its charging
// station):
//   room XMIN YMIN XMAX YMAX            # exactly once; the walls are its sides
//   box XMIN YMIN XMAX YMAX             # an obstacle, inside the room
//   pellet X Y                          # one pellet
//   pellets_around_boxes GRAMS OFFSET   # GRAMS of pellets along every box edge, OFFSET
//                                       # metres outside it (Appendix A: 7 0.197)
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "robot/expected.hpp"
#include "robot/geometry.hpp"

namespace pbi::robot {

inline constexpr double kPelletMassKg = 0.0002;  // 0.2 g, thesis Appendix A

struct World {
    Box room{{-1, -1}, {1, 1}};
    std::vector<Box> obstacles;
    // Obstacles a person placed while the simulation runs (pbi/sim/obstacle), by id.
    std::map<std::string, Box> placed;
    std::vector<Vec2> pellets;
    std::string source = "<memory>";  // file it came from, for messages

    // True when a disc of radius r centred at c overlaps a wall or an obstacle.
    bool collides(Vec2 c, double r) const;
    // Distance from c to the nearest wall or obstacle (negative outside the room).
    double clearance(Vec2 c) const;
    // True when p lies inside an obstacle or outside the room.
    bool occupied(Vec2 p) const { return clearance(p) <= 0; }
};

// Parses the text of a world file; `source` names it in messages. A bad statement is
// refused with "source:line: ..." naming the keyword or value.
Expected<World> parse_world(const std::string& text, const std::string& source);
// Reads and parses a world file.
Expected<World> load_world(const std::string& path);

// A seeded random room for tests and benchmarks: a room of `width` x `height` metres
// with home 0.5 m from its left wall, and `boxes` obstacles of 0.3..0.9 m sides that keep
// `gap` metres from each other, from the walls and from home, so that a robot of
// diameter < gap can pass between any two.
struct RandomWorldOptions {
    double width = 6.0;   // m along x
    double height = 5.0;  // m along y
    int boxes = 4;
    double gap = 0.6;     // m
};
World random_world(uint64_t seed, const RandomWorldOptions& options = {});

}  // namespace pbi::robot
