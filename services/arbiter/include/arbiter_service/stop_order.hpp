// The order of Stops and the requests they overtake. The Stop lane is drained ahead of the
// others, so a Stop or a cancel can be handled before requests that arrived earlier.
// Those would have started before it and been dropped by it (both drop every task): an
// execute request for a robot older than a Stop or cancel already handled for it is
// refused instead (counted and answered by the caller as Refusal::kOvertaken), so the
// robot does not move after it. Other robots' requests, and requests newer than the Stop,
// are not affected.
//
// Arrival numbers are RequestArrivals' (bus_adapter.hpp). Not thread-safe: the service
// loop alone calls it.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <pbi_idl/pbi.h>

namespace pbi::arbiter_service {

class StopOrder {
public:
    // Whether `r`, number `seq` in arrival order, goes on to the arbiter: false for an
    // execute request (not itself a Stop) older than a Stop or cancel handled for its
    // robot. A Stop or cancel is noted (stopped()) and passes.
    bool arrive(const msg::TaskRequest& r, uint64_t seq);

    // Notes that a Stop or cancel of r's robot, number `seq`, was handled.
    void stopped(const msg::TaskRequest& r, uint64_t seq);
    // Whether a request of r's robot numbered `seq` arrived before the newest Stop or
    // cancel handled for that robot.
    bool overtaken(const msg::TaskRequest& r, uint64_t seq) const;

private:
    std::map<std::string, uint64_t> newest_;  // robot -> arrival number of its newest Stop handled
};

}  // namespace pbi::arbiter_service
