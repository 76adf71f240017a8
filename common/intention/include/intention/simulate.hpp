// Observation sequences from the real simulator (common/robot): a program's primitives
// run on a simulated Cye in a world, the believed pose sampled at 5 Hz, with the path
// variation of the thesis's four runs per program (section 6.2): a different start
// pose, goal points jittered, different odometry noise, a random pause between
// primitives, and noise on the sampled pose. Deterministic for a seed. Tests and
// benchmarks use it; the running system records real executions instead.
#pragma once

#include <cstdint>
#include <vector>

#include <pbi_idl/pbi.h>

#include "intention/model.hpp"
#include "robot/geometry.hpp"
#include "robot/world.hpp"

namespace pbi::intention {

struct RunOptions {
    uint64_t seed = 1;
    robot::Pose start;              // nominal start pose (home)
    double start_jitter = 0.15;     // m, Gaussian on x and y of the start
    double heading_jitter = 0.5;    // rad, Gaussian on the start heading
    double goal_jitter = 0.08;      // m, Gaussian on every point parameter
    double pause_max = 1.0;         // s, uniform pause before each primitive
    double sample_period = 0.2;     // s (5 Hz)
    double pose_noise = 0.01;       // m, Gaussian on each sampled x and y
    double time_limit = 240;        // s of simulated time per primitive
    double control_period = 0.02;   // s (50 Hz)
    // A primitive that FAILED (e.g. GoHome that cannot find the station after odometry
    // drift) ends the run with an error when true; when false the run goes on with the
    // next primitive, the failed one's span recorded as it ran.
    bool require_success = true;
};

// Runs `primitives` one after the other. Errors name the primitive index and why it did
// not succeed (rejected, timed out, or failed when require_success).
Expected<Execution> run_program(const robot::World& world, const std::vector<msg::PrimitiveCall>& primitives,
                                const RunOptions& options);

// Random driving for `seconds`: Move and Turn run together with a new random forward
// speed (0.1..0.4 m/s) and turn rate (-1..1 rad/s) every 1..3 s, from the start pose of
// `options` (bumps end a segment early). Observations at options.sample_period, no
// action spans.
Expected<Execution> random_drive(const robot::World& world, double seconds, const RunOptions& options);

// Goto(x, y) as a PrimitiveCall.
msg::PrimitiveCall goto_call(double x, double y);

}  // namespace pbi::intention
