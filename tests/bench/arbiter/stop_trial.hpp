// What pbi-bench-arbiter and pbi-bench-overload both measure: the Stop latency through
// pbi-arbiter to pbi-robot. A trial requests a Turn, waits until the robot is seen turning,
// then writes a Stop request and times it to the arrival of the first RobotState at rest.
//
//   bench::RobotMotion motion(participant, "cye");
//   auto t = motion.stop_trial(requests, turn_request, stop_request, 10s);
//   if (t.outcome == bench::StopTrial::kStopped) us.push_back(t.us);
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <pbi_idl/parameters.hpp>

#include "bus/bus.hpp"
#include "must.hpp"

namespace pbi::bench {

using Clock = std::chrono::steady_clock;

// The value at rank q * (n - 1), rounded to the nearest; 0 for no values.
inline double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
}

// Turn at `w` rad/s for 30 s: the motion a Stop trial interrupts.
inline msg::PrimitiveCall turn_call(double w)
{
    return msg::primitive_call("Turn", {msg::scalar_parameter("angular_velocity", w), msg::scalar_parameter("duration", 30)});
}

struct StopTrial {
    enum Outcome { kStopped, kNoTurn, kNoStop };
    Outcome outcome = kNoTurn;  // kNoTurn: the Stop was not written
    double us = 0;              // kStopped: Stop written -> the first state at rest received
};

// The RobotState of one robot as a Stop trial reads it. Thread-safe.
class RobotMotion {
public:
    RobotMotion(bus::Participant& participant, std::string robot)
        : robot_(std::move(robot)),
          states_(participant.subscriber(bus::topics::kRobotState, [this](const msg::RobotState& s, const bus::SampleInfo&) {
              const auto t = Clock::now();  // before the lock: a trial holds it while it writes the Stop
              if (s.robot_id() != robot_) return;
              std::lock_guard lock(m_);
              const bool rest = s.velocity().vx() == 0 && s.velocity().omega() == 0;
              pose_ = s.pose();
              turning_ = std::abs(s.velocity().omega()) > 0.2;
              if (rest) {
                  rest_at_ = t;
                  ++rest_count_;
              }
              cv_.notify_all();
          }))
    {
    }

    bool wait_for_matched(std::chrono::milliseconds timeout) const { return states_.wait_for_matched(1, timeout); }
    // True once a state at rest has been received.
    bool wait_at_rest(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return rest_count_ > 0; });
    }
    msg::Pose2 pose()
    {
        std::lock_guard lock(m_);
        return pose_;
    }

    // Writes `turn`, waits up to `turn_timeout` for the robot to turn, writes `stop` and
    // waits up to 10 s for the first state at rest after it.
    StopTrial stop_trial(bus::Publisher<msg::TaskRequest>& requests, const msg::TaskRequest& turn,
                         const msg::TaskRequest& stop, std::chrono::milliseconds turn_timeout)
    {
        testing::must(requests.write(turn), "stop trial");
        std::unique_lock lock(m_);
        if (!cv_.wait_for(lock, turn_timeout, [&] { return turning_; })) return {StopTrial::kNoTurn};
        const uint64_t rests = rest_count_;
        const auto t0 = Clock::now();
        testing::must(requests.write(stop), "stop trial");
        if (!cv_.wait_for(lock, std::chrono::seconds(10), [&] { return rest_count_ > rests; })) return {StopTrial::kNoStop};
        return {StopTrial::kStopped, std::chrono::duration<double, std::micro>(rest_at_ - t0).count()};
    }

private:
    const std::string robot_;
    std::mutex m_;
    std::condition_variable cv_;
    bool turning_ = false;        // guarded by m_
    Clock::time_point rest_at_{};  // guarded by m_: arrival of the newest state at rest
    uint64_t rest_count_ = 0;     // guarded by m_
    msg::Pose2 pose_;             // guarded by m_
    bus::Subscriber<msg::RobotState> states_;  // last: its callback uses the members above
};

}  // namespace pbi::bench
