// The executor of one robot, behind the primitive topics: it advertises the
// primitives it runs (msg::PrimitiveSpec with typed ParameterSpecs), runs their
// control policies pi(x, t, alpha) = u, and reports each command's progress. The
// mobile vacuum robot (robot/mobile_executor.hpp) is one; a manipulator or a ROS 2
// bridge registers another kind by name, and the service around it does not change.
//
// An Executor knows nothing of DDS and nothing of time but the dt it is stepped by;
// it is not thread-safe (the service calls it from one thread).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "app/config.hpp"
#include "robot/geometry.hpp"

namespace pbi::robot {

struct World;

// One change in a command's life: ACCEPTED, RUNNING (with progress), SUCCEEDED,
// FAILED, PREEMPTED or REJECTED, with the reason in words for the last three.
struct StatusUpdate {
    std::string command_id;
    std::string primitive;
    msg::PrimitiveState state = msg::PRIMITIVE_ACCEPTED;
    double progress = 0;  // 0..1
    std::string message;
};
using Updates = std::vector<StatusUpdate>;

// The path a running primitive's planner chose, world frame, for displays.
struct PlannedPath {
    std::string command_id;      // empty when nothing planned runs
    std::vector<Vec2> waypoints;
};

class Executor {
public:
    virtual ~Executor() = default;

    // e.g. "mobile-vacuum"; RobotCapabilities.robot_kind.
    virtual std::string kind() const = 0;
    // What it can run, as advertised on pbi/robot/capabilities.
    virtual const std::vector<msg::PrimitiveSpec>& primitives() const = 0;

    // Starts (or refuses) one command. A refused command changes nothing: the robot
    // does not move and the running primitives go on. A started one may preempt
    // others, whose PREEMPTED updates come first.
    virtual Updates submit(const std::string& command_id, const msg::PrimitiveCall& call) = 0;
    // Advances the running primitives and the robot by dt seconds.
    virtual Updates step(double dt) = 0;
    // Zero velocity at once; every running primitive ends in `state` with `reason`.
    virtual Updates halt(msg::PrimitiveState state, const std::string& reason) = 0;
    // True while a primitive runs or the robot still moves.
    virtual bool active() const = 0;

    // The robot's state as it believes it (robot_id and stamp are the caller's).
    virtual void fill_state(msg::RobotState& state) const = 0;
    // The robot's own map (robot_id and stamp are the caller's); false if it has none.
    virtual bool fill_map(msg::GridMap& map) const = 0;
    // Changes whenever the map does.
    virtual uint64_t map_revision() const = 0;
    // The running primitive's planned path (none for executors that do not plan).
    virtual PlannedPath planned_path() const { return {}; }
    // Changes whenever planned_path() does.
    virtual uint64_t path_revision() const { return 0; }
    // Whether the robot is a simulation stepped by this executor (its time passes only in
    // step()), not a real one with a controller of its own.
    virtual bool simulated() const { return false; }
    // The hidden world of the simulation this executor drives, for obstacles a person
    // places (pbi/sim/obstacle); nullptr for a real robot.
    virtual World* simulated_world() { return nullptr; }
    // The simulation's ground truth (true pose, pellets collected; robot_id and stamp are
    // the caller's), for tests and displays, never for the executor's own decisions;
    // false for a real robot, which has none.
    virtual bool fill_truth(msg::SimTruth& /*truth*/) const { return false; }
};

// ---------------------------------------------------------------- parameters

// A primitive's spec plus which of its parameters may be left out.
struct PrimitiveDef {
    msg::PrimitiveSpec spec;
    std::vector<std::string> optional;  // parameter names with a default
};

// Why `call` does not fit `defs`, or nullopt when it does: primitive::check_call (the
// arbiter's check too) with each def's optional parameters the only ones it may omit.
std::optional<std::string> validate_call(const msg::PrimitiveCall& call, const std::vector<PrimitiveDef>& defs,
                                         const std::string& robot_kind);

// How every submit() begins: a call that does not fit `defs` is REJECTED (nothing
// changes), and Stop halts every running primitive of `e` (PREEMPTED), then is ACCEPTED
// and SUCCEEDED. nullopt: any other primitive, for the executor's own code.
std::optional<Updates> refused_or_stopped(Executor& e, const std::vector<PrimitiveDef>& defs,
                                          const std::string& command_id, const msg::PrimitiveCall& call);
// A REJECTED update for `call`, with the reason.
Updates rejected(const std::string& command_id, const msg::PrimitiveCall& call, const std::string& why);

// Parameter values of a call that validate_call accepted.
const msg::Parameter* find_parameter(const msg::PrimitiveCall& call, const std::string& name);
double scalar_parameter(const msg::PrimitiveCall& call, const std::string& name, double fallback);
Vec2 point_parameter(const msg::PrimitiveCall& call, const std::string& name);
std::string word_parameter(const msg::PrimitiveCall& call, const std::string& name, const std::string& fallback);

// A ParameterSpec in one expression.
msg::ParameterSpec parameter_spec(const std::string& name, msg::ParameterKind kind, const std::string& unit,
                                  double min_value, double max_value, const std::string& description,
                                  std::vector<std::string> words = {});

// ---------------------------------------------------------------- registry

// Builds an executor of one kind from the service's config file (its kind-specific
// keys; every key it reads is marked as known). Relative paths in the file are taken
// from `config_dir`. Throws app::ConfigError with file:line:key on a bad setting.
using ExecutorFactory =
    std::function<std::unique_ptr<Executor>(app::ConfigFile& file, const std::string& config_dir)>;

// Registers a kind; a second registration of a name replaces the first.
void register_executor(const std::string& kind, ExecutorFactory factory);
// The kinds registered, "mobile-vacuum" among them.
std::vector<std::string> executor_kinds();
// Throws app::ConfigError naming the kind and the known ones when it is not registered.
std::unique_ptr<Executor> make_executor(const std::string& kind, app::ConfigFile& file, const std::string& config_dir);

}  // namespace pbi::robot
