// pbi-robot's transport: the DDS side of RobotNode. Samples arriving on middleware
// threads are queued here and wake the service loop through an eventfd; the loop
// alone calls the node. Outputs go straight to the publishers (thread-safe writes).
#pragma once

#include <variant>

#include "app/inbox.hpp"
#include "bus/bus.hpp"
#include "robot/node.hpp"

namespace pbi::robot_service {

using Inbound = std::variant<msg::PrimitiveCommand, msg::ArbitrationStatus, msg::SimObstacle>;

// Filled from middleware threads, drained by the service loop.
using Inbox = app::Inbox<Inbound>;

// RobotNode's outputs on the bus.
class BusOutputs : public robot::Outputs {
public:
    explicit BusOutputs(bus::Participant& p);
    void capabilities(const msg::RobotCapabilities& caps) override;
    void state(const msg::RobotState& state) override;
    void map(const msg::GridMap& map) override;
    void status(const msg::PrimitiveStatus& status) override;
    void truth(const msg::SimTruth& truth) override;
    // The planned path of the running primitive (pbi/robot/path), for displays.
    void path(const msg::RobotPath& path);
    // Waits (bounded) until the reliable statuses written so far are acknowledged.
    void flush(std::chrono::milliseconds timeout);

private:
    bus::Publisher<msg::RobotCapabilities> caps_;
    bus::Publisher<msg::RobotState> state_;
    bus::Publisher<msg::GridMap> map_;
    bus::Publisher<msg::PrimitiveStatus> status_;
    bus::Publisher<msg::RobotPath> path_;
    bus::Publisher<msg::SimTruth> truth_;
};

}  // namespace pbi::robot_service
