#include "robot_service/bus_adapter.hpp"

#include <spdlog/spdlog.h>

#include "app/log.hpp"

namespace pbi::robot_service {

BusOutputs::BusOutputs(bus::Participant& p)
    : caps_(p.publisher(bus::topics::kRobotCapabilities)), state_(p.publisher(bus::topics::kRobotState)),
      map_(p.publisher(bus::topics::kRobotMap)), status_(p.publisher(bus::topics::kPrimitiveStatus)),
      path_(p.publisher(bus::topics::kRobotPath)), truth_(p.publisher(bus::topics::kSimTruth))
{
}

void BusOutputs::capabilities(const msg::RobotCapabilities& c) { app::warn_if_failed(caps_.write(c), bus::topics::kRobotCapabilities.name); }
void BusOutputs::state(const msg::RobotState& s) { app::warn_if_failed(state_.write(s), bus::topics::kRobotState.name); }
void BusOutputs::map(const msg::GridMap& m) { app::warn_if_failed(map_.write(m), bus::topics::kRobotMap.name); }
void BusOutputs::status(const msg::PrimitiveStatus& s) { app::warn_if_failed(status_.write(s), bus::topics::kPrimitiveStatus.name); }

void BusOutputs::truth(const msg::SimTruth& t) { app::warn_if_failed(truth_.write(t), bus::topics::kSimTruth.name); }

void BusOutputs::path(const msg::RobotPath& p) { app::warn_if_failed(path_.write(p), bus::topics::kRobotPath.name); }

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    if (status_.matched() > 0) {
        status_.wait_for_acknowledgments(timeout);
    }
}

}  // namespace pbi::robot_service
