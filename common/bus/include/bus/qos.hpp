// QoS by intent: call sites say what a topic is for, this file alone says what
// that means in DDS terms, for every vendor.
//
// Readiness, per intent. DDS matches each side of a reader-writer pair on its own, and a
// volatile reader drops what a writer sent before the reader had matched it. Where a
// sample must not be lost so, the writer waits for wait_for_matched, which holds only
// once the reader has announced the match too (bus.hpp, common/bus/src/match_board.hpp);
// no one sleeps for it.
// - kState keeps the last value per key for late joiners (transient local): a reader that
//   matches late still gets the current state, so state needs no handshake.
// - kCommand and kEvent stay volatile on purpose: a restarted executor must not replay a
//   Goto from before its crash, nor a restarted interpreter act again on old gestures. Their
//   writers wait for the two-sided match before the first sample that must arrive.
// - kSensorStream is best effort: the next sample follows within milliseconds; only a test
//   that counts samples from the first waits for the match.
// A reliable writer's heartbeat (kHeartbeatPeriodMs) asks its readers what they are
// missing: a sample lost on the wire is resent, and wait_for_acknowledgments returns,
// within about one period. Fast DDS's default is 3 s, so on a loaded host a proof by
// acknowledgment took 3 s and a lost Stop waited as long; 100 ms is Cyclone DDS's own
// default, so both vendors repair alike.
#pragma once

#include <cstdint>
#include <string_view>

namespace pbi::bus {

enum class Intent {
    kSensorStream,  // high rate, newest wins: best effort, keep the last few per key
    kEvent,         // something happened: reliable, deep history, not kept for late joiners
    kCommand,       // must arrive: reliable, keep all, never dropped
    kState,         // the current value: reliable, the last one per key kept for late joiners
    // ROS 2's own profiles, for speaking to ROS 2 nodes (bus/ros2.hpp), not PBI topics:
    kRos2Default,     // rmw_qos_profile_default: reliable, volatile, keep last 10
    kRos2SensorData,  // rmw_qos_profile_sensor_data: best effort, volatile, keep last 5
    kRos2Graph,       // rmw's ros_discovery_info: reliable, transient local, keep last 1
};

struct Qos {
    bool reliable = true;
    bool transient_local = false;  // late-joining readers get what was written before them
    bool keep_all = false;         // else keep the last `depth` samples per key
    int32_t depth = 1;             // history per key when !keep_all
    // keep_all readers: samples per key held before the reader stops acknowledging, so a
    // reliable writer keeps (and resends) the rest: a flooding publisher's backlog waits
    // in its own process, not in the reader's (0: unlimited). Nothing is dropped.
    int32_t reader_backlog = 0;
};

// Every reliable writer's heartbeat period (Fast DDS sets it per writer; Cyclone DDS's
// HeartbeatInterval already defaults to it).
inline constexpr int32_t kHeartbeatPeriodMs = 100;

// The QoS of an intent; readers and writers of a topic use the same, so they always match.
constexpr Qos qos_for(Intent intent)
{
    switch (intent) {
    case Intent::kSensorStream: return {.reliable = false, .transient_local = false, .keep_all = false, .depth = 8};
    case Intent::kEvent: return {.reliable = true, .transient_local = false, .keep_all = false, .depth = 256};
    case Intent::kCommand:
        return {.reliable = true, .transient_local = false, .keep_all = true, .depth = 0, .reader_backlog = 4096};
    case Intent::kState: return {.reliable = true, .transient_local = true, .keep_all = false, .depth = 1};
    case Intent::kRos2Default: return {.reliable = true, .transient_local = false, .keep_all = false, .depth = 10};
    case Intent::kRos2SensorData: return {.reliable = false, .transient_local = false, .keep_all = false, .depth = 5};
    case Intent::kRos2Graph: return {.reliable = true, .transient_local = true, .keep_all = false, .depth = 1};
    }
    return {};
}

constexpr std::string_view to_string(Intent intent)
{
    switch (intent) {
    case Intent::kSensorStream: return "sensor";
    case Intent::kEvent: return "event";
    case Intent::kCommand: return "command";
    case Intent::kState: return "state";
    case Intent::kRos2Default: return "ros2-default";
    case Intent::kRos2SensorData: return "ros2-sensor-data";
    case Intent::kRos2Graph: return "ros2-graph";
    }
    return "?";
}

}  // namespace pbi::bus
