#include "robot_service/bus_adapter.hpp"

#include <spdlog/spdlog.h>

namespace pbi::robot_service {

BusOutputs::BusOutputs(bus::Participant& p)
    : caps_(p.publisher(bus::topics::kRobotCapabilities)), state_(p.publisher(bus::topics::kRobotState)),
      map_(p.publisher(bus::topics::kRobotMap)), status_(p.publisher(bus::topics::kPrimitiveStatus)),
      path_(p.publisher(bus::topics::kRobotPath)), truth_(p.publisher(bus::topics::kSimTruth))
{
}

namespace {
void check(const bus::Status& s, const char* topic)
{
    if (!s) {
        spdlog::warn("write failed topic={} reason=\"{}\"", topic, s.message);
    }
}
}  // namespace

void BusOutputs::capabilities(const msg::RobotCapabilities& c) { check(caps_.write(c), bus::topics::kRobotCapabilities.name); }
void BusOutputs::state(const msg::RobotState& s) { check(state_.write(s), bus::topics::kRobotState.name); }
void BusOutputs::map(const msg::GridMap& m) { check(map_.write(m), bus::topics::kRobotMap.name); }
void BusOutputs::status(const msg::PrimitiveStatus& s) { check(status_.write(s), bus::topics::kPrimitiveStatus.name); }

void BusOutputs::truth(const msg::SimTruth& t) { check(truth_.write(t), bus::topics::kSimTruth.name); }

void BusOutputs::path(const msg::RobotPath& p) { check(path_.write(p), bus::topics::kRobotPath.name); }

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    if (status_.matched() > 0) {
        status_.wait_for_acknowledgments(timeout);
    }
}

}  // namespace pbi::robot_service
