// The ghost robot of a suggestion (thesis 3.4, 6.2): the suggested program's remaining
// primitives run on the simulation of common/robot from the robot's current believed
// pose, in a world made of what the robot's own map knows (its extent as the room,
// every cell it has found occupied as an obstacle). The primitives run one after the
// other, as the arbiter would send them, each until it ends or the time runs out.
// Deterministic (no odometry noise); pure computation, no DDS, no threads.
#pragma once

#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

namespace pbi::display_service {

struct GhostParams {
    double max_time = 120;        // s of simulated time for the whole remainder
    double sample_period = 0.1;   // s between the poses kept for drawing
    double control_rate_hz = 50;  // simulation steps per simulated second
    double occupied_above = 0.65; // a map cell above this probability is an obstacle
};

struct GhostStep {
    std::string primitive;
    std::size_t first_pose = 0;   // index into GhostRun::poses where it started
    std::string state;            // SUCCEEDED, FAILED, REJECTED, or RUNNING (time ran out)
    std::string message;
};

struct GhostRun {
    std::vector<msg::Pose2> poses;  // every sample_period s, the first is the start
    std::vector<GhostStep> steps;
    double duration = 0;            // s simulated
    bool complete = false;          // every primitive ended before max_time
};

// Runs `remaining` from `start` on `map`. A map with no cells yields a room of
// 10 m x 10 m around the start.
GhostRun simulate_ghost(const msg::GridMap* map, const msg::Pose2& start,
                        const std::vector<msg::PrimitiveCall>& remaining, const GhostParams& params);

}  // namespace pbi::display_service
