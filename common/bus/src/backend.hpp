// The seam between the typed bus and a DDS vendor. One file per vendor implements
// these (fastdds_backend.cpp, cyclonedds_backend.cpp); CMake compiles the chosen one.
#pragma once

#include <memory>
#include <vector>

#include "bus/bus.hpp"

namespace pbi::bus::detail {

std::shared_ptr<Core> make_core(const BusConfig& config);
std::vector<EndpointInfo> endpoints(const Core& core);
bool wait_for_endpoints(const Core& core, const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                        Timeout timeout);
const char* vendor_name();
std::string participant_guid(const Core& core);

}  // namespace pbi::bus::detail
