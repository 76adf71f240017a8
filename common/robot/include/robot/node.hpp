// The robot executor service's logic, between the bus adapter and an Executor:
//
//   reads   pbi/primitive/command   PrimitiveCommand for this robot_id: run it
//           pbi/task/status         ArbitrationStatus for this robot_id: the arbiter's
//                                   heartbeat (it republishes it periodically)
//   writes  pbi/robot/capabilities  once at activation (state: late joiners get it)
//           pbi/robot/state         every control tick (50 Hz of simulated time)
//           pbi/robot/map           when it changed, at most every map_period s (wall)
//           pbi/primitive/status    every status change of every command
//           pbi/sim/truth           with every state sample, when the executor is
//                                   simulated: the true pose and the pellets collected
//
// Deadman: while the robot is active (a primitive runs or it moves), if neither a
// PrimitiveCommand nor an ArbitrationStatus for this robot has arrived for
// deadman_timeout seconds of wall time (the arbiter's liveness is a real-time fact,
// whatever the simulation's time scale), the robot brakes and every running primitive
// ends FAILED with a reason naming the deadman. Before the first sample it waits
// idle: an idle robot needs no heartbeat.
//
// Lifecycle: construct (configure), activate() (capabilities, first state and map),
// tick() / on_* while running, deactivate(reason) on every exit path, which brakes
// (zero velocity) before anything else. Times: `wall_now` is injected (steady,
// nanoseconds); simulated time advances by 1/control_rate_hz per tick and is stamped
// on the samples as epoch_ns + simulated time. Not thread-safe: one thread calls it.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <pbi_idl/pbi.h>

#include "robot/executor.hpp"

namespace pbi::robot {

// Where the node's samples go (the service hands them to DDS publishers).
class Outputs {
public:
    virtual ~Outputs() = default;
    virtual void capabilities(const msg::RobotCapabilities& caps) = 0;
    virtual void state(const msg::RobotState& state) = 0;
    virtual void map(const msg::GridMap& map) = 0;
    virtual void status(const msg::PrimitiveStatus& status) = 0;
    // The simulation's ground truth, stamped as the state of the same tick; only for a
    // simulated executor. Outputs that do not want it keep this default.
    virtual void truth(const msg::SimTruth& /*truth*/) {}
};

struct NodeConfig {
    std::string robot_id = "cye";   // the DDS key of every sample
    double control_rate_hz = 50;    // ticks per second of simulated time
    double time_scale = 1.0;        // simulated seconds per wall second
    double deadman_timeout = 1.0;   // s of wall time without command or heartbeat
    double map_period = 1.0;        // s of wall time between map samples, at most
};

class RobotNode {
public:
    using WallClock = std::function<int64_t()>;  // steady nanoseconds

    // `executor` is owned, `out` borrowed for the node's lifetime.
    RobotNode(NodeConfig config, std::unique_ptr<Executor> executor, Outputs& out, WallClock wall_now,
              int64_t epoch_ns);
    ~RobotNode();  // deactivates if still active

    void activate();
    // A command sample; others' robot_id are ignored. Returns false for those.
    bool on_command(const msg::PrimitiveCommand& command);
    // The arbiter's status for this robot keeps the deadman quiet only while it still
    // runs, suspends or queues the task of a primitive the robot runs: a restarted
    // arbiter, which knows nothing of the dead one's tasks, lets the deadman stop them.
    // (Commands with no request id, sent by hand, are kept by any status.)
    bool on_heartbeat(const msg::ArbitrationStatus& status);
    // An obstacle placed into or removed from the simulated room (others' robot_id are
    // ignored). Returns what was done or why not, for the log: a real robot, or a box
    // placed on top of the robot, is refused.
    std::string on_obstacle(const msg::SimObstacle& obstacle);
    // One control period: the deadman check, the executor's step, the state sample.
    void tick();
    // Brakes, ends the running primitives as PREEMPTED with `reason`, publishes the
    // final state. Idempotent.
    void deactivate(const std::string& reason);

    // Wall time between ticks.
    int64_t tick_period_wall_ns() const;
    double sim_time() const { return static_cast<double>(ticks_) / config_.control_rate_hz; }
    bool deadman_tripped() const { return tripped_; }
    const Executor& executor() const { return *executor_; }
    Executor& executor() { return *executor_; }
    const NodeConfig& config() const { return config_; }

private:
    void publish(const Updates& updates);
    void publish_state();
    void publish_map(bool force);
    int64_t stamp() const;

    const NodeConfig config_;
    std::unique_ptr<Executor> executor_;
    Outputs& out_;
    const WallClock wall_now_;
    const int64_t epoch_ns_;
    uint64_t ticks_ = 0;
    bool active_ = false;
    bool tripped_ = false;
    int64_t last_contact_ = 0;
    std::map<std::string, std::string> live_requests_;  // command id -> request id, until it ends
    bool orphan_warned_ = false;
    int64_t last_map_ = 0;
    uint64_t map_revision_ = ~0ull;
};

}  // namespace pbi::robot
