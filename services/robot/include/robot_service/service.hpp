// pbi-robot: robot::RobotNode over the bus, on one app::ServiceLoop.
//
//   reads   pbi/primitive/command   PrimitiveCommand  } each through an app::EntryGate:
//           pbi/task/status         ArbitrationStatus } a non-finite or absurd sample
//           pbi/sim/obstacle        SimObstacle       } (entry_gate.hpp) is refused and
//                                   counted; a refused command for this robot is answered
//                                   PRIMITIVE_REJECTED; the rest go to the node in order
//   writes  pbi/robot/capabilities, state, map, path, pbi/primitive/status, pbi/sim/truth
//           (BusOutputs; the path when the executor's planned path changed, path.hpp)
//
// The node (topics, deadman, lifecycle: robot/node.hpp) is activated when run() starts:
// capabilities, a first state and map. It then ticks every control period of wall time
// (ControlClock: more than 50 periods behind, it skips ahead, logged as "control loop
// behind by ... s"). On SIGINT / SIGTERM, and on an exception in the loop, the node is
// deactivated first (zero velocity, running primitives PREEMPTED with "shutdown: pbi-robot
// received signal N" or "pbi-robot failed: ..."), the exit lines are logged, and the
// statuses get up to 1 s to be acknowledged.
#pragma once

#include <cstdint>
#include <memory>

#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "robot/executor.hpp"
#include "robot/node.hpp"
#include "robot_service/bus_adapter.hpp"
#include "robot_service/config.hpp"

namespace pbi::robot_service {

class RobotService {
public:
    // Builds the node around `executor` (owned) and its publishers and subscriptions on
    // `participant` (borrowed: it must outlive the service); samples that arrive before
    // run() wait in the inbox.
    RobotService(const RobotServiceConfig& config, std::unique_ptr<robot::Executor> executor,
                 bus::Participant& participant);

    // Runs until SIGINT or SIGTERM (0) or a failure of the loop (1), the robot braked on
    // either way out; returns the exit code.
    int run(app::ShutdownSignal& stop);

private:
    // Activates the node and runs the loop until the signal, which it returns.
    int serve(app::ShutdownSignal& stop);
    void handle(Inbound& item);

    const RobotServiceConfig config_;
    BusOutputs outputs_;
    Inbox inbox_;
    robot::RobotNode node_;
    app::Refusals refusals_;
    bus::Subscriber<msg::PrimitiveCommand> commands_;
    bus::Subscriber<msg::ArbitrationStatus> heartbeats_;
    bus::Subscriber<msg::SimObstacle> obstacles_;
};

}  // namespace pbi::robot_service
