// pbi-interpret under a gesture flood: what a misbehaving publisher's GestureEvents may
// cost. No DDS; the gesture subscriber's way into the inbox (bus_adapter.hpp's GestureLane)
// calls admit() on its middleware thread before the event is queued.
//
// Each user_id has a token bucket: `rate` events a second, bursts of up to `burst`. An
// event beyond it is dropped and counted (a person's gestures come a few a second; the
// recognizers emit one event per gesture). Users beyond `max_users` share one bucket,
// so a flood of invented user ids costs one bucket, not one each. At most `lane` gesture
// events wait in the inbox for the loop (the GestureLane counts them); the interpreter's fusion
// window (gesture_history seconds) then holds at most rate * history events per user.
// A summary line is due at the first drop and then at most once a second (log_due()).
// Thread-safe.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace pbi::interpret_service {

struct GestureGateConfig {
    double rate = 50;                 // gesture events per second per user_id (0: no limit)
    double burst = 100;               // events a user may send at once
    std::size_t max_users = 64;       // users with their own bucket; the rest share one
    std::size_t lane = 1024;          // gesture events waiting for the service loop, at most
};

class GestureGate {
public:
    using Clock = std::chrono::steady_clock;

    explicit GestureGate(GestureGateConfig config) : config_(config) {}

    // Whether an event of `user` at `now` may be queued; false: dropped (counted).
    bool admit(const std::string& user, Clock::time_point now)
    {
        std::lock_guard lock(mutex_);
        ++received_;
        if (config_.rate <= 0) {
            return true;
        }
        auto it = buckets_.find(user);
        if (it == buckets_.end()) {
            static const std::string kOthers(1, '*');
            const bool own = buckets_.size() < config_.max_users;
            it = buckets_.try_emplace(own ? user : kOthers, Bucket{config_.burst, now}).first;
        }
        Bucket& b = it->second;
        const double dt = std::chrono::duration<double>(now - b.at).count();
        b.tokens = std::min(config_.burst, b.tokens + std::max(0.0, dt) * config_.rate);
        b.at = now;
        if (b.tokens < 1) {
            ++dropped_rate_;
            return false;
        }
        b.tokens -= 1;
        return true;
    }
    // An admitted event the inbox's full gesture lane refused.
    void lane_full()
    {
        std::lock_guard lock(mutex_);
        ++dropped_full_;
    }
    // The first drop, then at most once a second, while the count grows.
    bool log_due(Clock::time_point now)
    {
        std::lock_guard lock(mutex_);
        const uint64_t total = dropped_rate_ + dropped_full_;
        if (total == logged_at_ || (logged_at_ != 0 && now - last_log_ < std::chrono::seconds(1))) {
            return false;
        }
        logged_at_ = total;
        last_log_ = now;
        return true;
    }

    uint64_t received() const { std::lock_guard lock(mutex_); return received_; }
    uint64_t dropped_rate() const { std::lock_guard lock(mutex_); return dropped_rate_; }
    uint64_t dropped_full() const { std::lock_guard lock(mutex_); return dropped_full_; }
    uint64_t dropped() const { std::lock_guard lock(mutex_); return dropped_rate_ + dropped_full_; }
    std::size_t users() const { std::lock_guard lock(mutex_); return buckets_.size(); }
    const GestureGateConfig& config() const { return config_; }

private:
    struct Bucket {
        double tokens;
        Clock::time_point at;
    };
    const GestureGateConfig config_;
    mutable std::mutex mutex_;
    std::map<std::string, Bucket> buckets_;  // guarded by mutex_
    uint64_t received_ = 0, dropped_rate_ = 0, dropped_full_ = 0, logged_at_ = 0;  // guarded by mutex_
    Clock::time_point last_log_{};           // guarded by mutex_
};

}  // namespace pbi::interpret_service
