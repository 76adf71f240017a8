// What pbi-bench-arbiter and pbi-bench-overload both measure: the Stop latency through
// pbi-arbiter to pbi-robot. A trial requests a Turn, waits until the robot is seen turning,
// then writes a Stop request and times it to the arrival of the robot's status that its
// Stop succeeded: the wheels commanded zero. Braking to rest is the robot's physics, not
// the path's (the simulated Cye ramps down at its deceleration limit); the trial waits for
// it too, and `pbi bench reflex` reports it.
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
    double us = 0;              // kStopped: Stop written -> the Stop's success received
    double rest_us = 0;         // kStopped: Stop written -> the first state at rest received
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
          })),
          statuses_(participant.subscriber(bus::topics::kPrimitiveStatus, [this](const msg::PrimitiveStatus& s, const bus::SampleInfo&) {
              const auto t = Clock::now();
              if (s.robot_id() != robot_ || s.primitive() != "Stop" || s.state() != msg::PRIMITIVE_SUCCEEDED) return;
              std::lock_guard lock(m_);
              stopped_at_ = t;
              ++stop_count_;
              cv_.notify_all();
          }))
    {
    }

    bool wait_for_matched(std::chrono::milliseconds timeout) const
    {
        return states_.wait_for_matched(1, timeout) && statuses_.wait_for_matched(1, timeout);
    }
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
    // waits up to 10 s for its success and the first state at rest after it.
    StopTrial stop_trial(bus::Publisher<msg::TaskRequest>& requests, const msg::TaskRequest& turn,
                         const msg::TaskRequest& stop, std::chrono::milliseconds turn_timeout)
    {
        testing::must(requests.write(turn), "stop trial");
        std::unique_lock lock(m_);
        if (!cv_.wait_for(lock, turn_timeout, [&] { return turning_; })) return {StopTrial::kNoTurn};
        const uint64_t rests = rest_count_, stops = stop_count_;
        const auto t0 = Clock::now();
        testing::must(requests.write(stop), "stop trial");
        if (!cv_.wait_for(lock, std::chrono::seconds(10), [&] { return stop_count_ > stops && rest_count_ > rests; })) {
            return {StopTrial::kNoStop};
        }
        auto us = [&](Clock::time_point t) { return std::chrono::duration<double, std::micro>(t - t0).count(); };
        return {StopTrial::kStopped, us(stopped_at_), us(rest_at_)};
    }

private:
    const std::string robot_;
    std::mutex m_;
    std::condition_variable cv_;
    bool turning_ = false;        // guarded by m_
    Clock::time_point rest_at_{};  // guarded by m_: arrival of the newest state at rest
    uint64_t rest_count_ = 0;     // guarded by m_
    Clock::time_point stopped_at_{};  // guarded by m_: arrival of the newest Stop success
    uint64_t stop_count_ = 0;         // guarded by m_
    msg::Pose2 pose_;             // guarded by m_
    bus::Subscriber<msg::RobotState> states_;  // last: their callbacks use the members above
    bus::Subscriber<msg::PrimitiveStatus> statuses_;
};

}  // namespace pbi::bench
