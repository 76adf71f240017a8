// The executor of the mobile vacuum robot, thesis Table 6:
//   Goto(position)            drive to a point, A* on the robot's own map, replanning
//                             after every bump that reveals an obstacle
//   AreaCoverage(p0, p1)      boustrophedon sweep of the rectangle with opposite corners
//                             p0 and p1, stripes one nozzle (the robot's width) apart
//   GoHome()                  drive home and dock; docking recalibrates the odometry
//   Move(velocity, duration)  add a forward velocity to whatever runs, for duration s
//   Turn(angular_velocity, duration)   add an angular velocity likewise
//   Stop()                    zero velocity at once; every running primitive is preempted
//   Vacuum(state)             "on" / "off"
// Goto, AreaCoverage and GoHome are exclusive: a new one preempts the one running.
// Move and Turn are overlays: they add to it (a new Move replaces a running Move).
// A bump ends a Move or Turn as FAILED.
//
// The executor sees only what the base senses (odometry, motor current); its map is
// built from that. Not thread-safe.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "robot/base.hpp"
#include "robot/executor.hpp"
#include "robot/grid_map.hpp"
#include "robot/planner.hpp"
#include "robot/sim.hpp"

namespace pbi::robot {

struct MobileParams {
    GridSpec map;                   // the robot's own map; Goto targets must lie on it
    PlannerParams planner;          // robot_radius is taken from the drive
    DriveParams drive;              // the limits the policies plan with (the base's own)
    double goal_tolerance = 0.05;   // m: Goto and GoHome succeed within it
    double waypoint_tolerance = 0.12;  // m: AreaCoverage passes its inner waypoints within it
    double coverage_overlap = 0.1;  // fraction of the nozzle width stripes overlap
    double coverage_step = 0.25;    // m between waypoints along a stripe
    double backoff = 0.12;          // m driven back after a bump before replanning
    int max_bumps = 40;             // per Goto / GoHome before it fails
    double stall_timeout = 30.0;    // s without getting closer before a Goto fails
    double move_duration = 1.0;     // s, Move and Turn when no duration is given
    double max_duration = 60.0;     // s, the longest Move or Turn
    double progress_period = 0.5;   // s between RUNNING updates
};

class MobileExecutor : public Executor {
public:
    // `base` is owned. `params.drive` should be the base's own limits.
    MobileExecutor(std::unique_ptr<Base> base, MobileParams params);
    ~MobileExecutor() override;  // brakes the base

    std::string kind() const override { return "mobile-vacuum"; }
    const std::vector<msg::PrimitiveSpec>& primitives() const override { return specs_; }
    Updates submit(const std::string& command_id, const msg::PrimitiveCall& call) override;
    Updates step(double dt) override;
    Updates halt(msg::PrimitiveState state, const std::string& reason) override;
    bool active() const override;
    void fill_state(msg::RobotState& state) const override;
    bool fill_map(msg::GridMap& map) const override;
    uint64_t map_revision() const override { return map_.revision(); }
    // Goto and GoHome: the A* path of the latest (re)plan; AreaCoverage: its waypoints.
    PlannedPath planned_path() const override;
    uint64_t path_revision() const override { return path_revision_; }

    const ProbabilityGrid& map() const { return map_; }
    Base& base() { return *base_; }
    bool simulated() const override;
    World* simulated_world() override;
    bool fill_truth(msg::SimTruth& truth) const override;
    const MobileParams& params() const { return params_; }
    // The primitive definitions with the optional parameters, for validation.
    const std::vector<PrimitiveDef>& definitions() const { return defs_; }

    class Policy;  // a running primitive (internal)

private:
    struct Running {
        std::string command_id;
        std::string primitive;
        std::unique_ptr<Policy> policy;
        double since_progress = 0;
        bool announced = false;
    };
    Updates finish(std::optional<Running>& slot, msg::PrimitiveState state, const std::string& message);
    void step_slot(std::optional<Running>& slot, const Sensing& s, bool bump, double dt, double& v, double& w,
                   Updates& out);

    std::unique_ptr<Base> base_;
    const MobileParams params_;
    ProbabilityGrid map_;
    std::vector<PrimitiveDef> defs_;
    std::vector<msg::PrimitiveSpec> specs_;
    std::optional<Running> main_;   // Goto, AreaCoverage, GoHome
    std::optional<Running> move_;   // Move overlay
    std::optional<Running> turn_;   // Turn overlay
    bool prev_bumper_ = false;
    double last_v_ = 0;             // last commanded forward velocity (bump direction)
    std::optional<Vec2> last_free_mark_;
    void note_path();
    std::pair<std::string, uint64_t> path_key_;  // running command and its policy's plan count
    uint64_t path_revision_ = 0;
};

// The "mobile-vacuum" kind: a SimulatedRobot in the world file named by the config key
// `world`, with the keys start.*, drive.*, odometry.*, motor.*, map.*, planner.*,
// executor.* (see deploy/robot.yaml for every key with its unit).
std::unique_ptr<Executor> make_mobile_vacuum_executor(app::ConfigFile& file, const std::string& config_dir);

// Builds the executor around a simulation of `world` (tests and benchmarks); `sim`
// receives a borrowed pointer to the simulation, valid while the executor lives.
std::unique_ptr<MobileExecutor> make_simulated_executor(World world, const SimParams& sim, MobileParams params,
                                                        SimulatedRobot** sim_out = nullptr);

}  // namespace pbi::robot
