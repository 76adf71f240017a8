// The arbiter's heartbeat, played by a test: testing::heartbeat(robot, request) written
// every 100 ms on pbi/task/status, which keeps pbi-robot's deadman from stopping the
// request's commands. Stopping the heartbeats (stop(), or the end of the object) is how a
// test makes the deadman fire.
//
//   auto& status = rig.publisher(bus::topics::kTaskStatus);
//   std::optional<Heartbeats> beats(std::in_place, status, "cye");
//   ...
//   beats.reset();                          // silence: the deadman stops the robot
//   beats.emplace(status, "cye");           // and again
//
// Lifetime: `out` is borrowed and must outlive the Heartbeats (declare it after the rig).
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include <pbi_idl/pbi.h>

#include "bus/bus.hpp"

namespace pbi::testing {

class Heartbeats {
public:
    static constexpr std::chrono::milliseconds kPeriod{100};

    // Starts writing at once, the first heartbeat now.
    Heartbeats(bus::Publisher<msg::ArbitrationStatus>& out, const std::string& robot,
               const std::string& request = "test");
    ~Heartbeats();  // stop()
    Heartbeats(const Heartbeats&) = delete;
    Heartbeats& operator=(const Heartbeats&) = delete;

    // No heartbeat after this returns. Idempotent.
    void stop();

private:
    void run(msg::ArbitrationStatus beat);

    bus::Publisher<msg::ArbitrationStatus>& out_;
    std::mutex m_;
    std::condition_variable cv_;
    bool beating_ = true;  // guarded by m_
    std::thread thread_;   // last: it uses the members above
};

}  // namespace pbi::testing
