// The replayer: the messages of a recording, in log-time order, handed to a sink at the
// pace they were recorded (scaled by a rate, or as fast as possible), from a start offset,
// once or in a loop, with pause and resume. State topics (channel metadata pbi.intent =
// "state": what late joiners get) are delivered first even with an offset: the newest
// message before the offset of every (channel, key).
//
// Nothing here knows about DDS: the sink is record/bus_bridge.hpp's BusReplaySink in the
// `pbi replay` verb, and a vector in tests. Time comes from an injected clock.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "record/mcap.hpp"

namespace pbi::record {

class ReplaySink {
public:
    virtual ~ReplaySink() = default;
    // Called once per channel before its first message; !ok skips the channel (the
    // message says why, the replay goes on).
    virtual Status prepare(const Channel& channel, const Schema& schema) = 0;
    virtual Status publish(const Channel& channel, const Message& message) = 0;
    // Called once after every channel is prepared and before the replay's clock starts,
    // so that a wait here (for readers to match) does not shift the schedule.
    virtual void ready() {}
    // The instance a state message belongs to (its DDS key); "" when there is one only.
    virtual std::string state_key(const Channel&, const Message&) { return {}; }
};

// Monotonic time in ns, and waiting on it. wake() ends a wait early (pause, stop).
class ReplayClock {
public:
    virtual ~ReplayClock() = default;
    virtual int64_t now_ns() = 0;
    virtual void wait_until(int64_t t_ns) = 0;
    virtual void wake() = 0;
};

// std::chrono::steady_clock with a condition variable.
class SteadyReplayClock final : public ReplayClock {
public:
    int64_t now_ns() override;
    void wait_until(int64_t t_ns) override;
    void wake() override;

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    uint64_t wakes_ = 0;  // guarded by mutex_
};

struct ReplayOptions {
    std::function<bool(const std::string& topic)> topic_filter;  // empty: every topic
    double rate = 1.0;          // 1: as recorded, 2: twice as fast, 0: as fast as possible
    bool loop = false;          // start again at the end, until stop()
    double start_offset_s = 0;  // skip this much of the recording (state topics excepted)
    bool start_paused = false;
};

struct ReplayCounters {
    uint64_t published = 0;
    uint64_t failed = 0;  // sink refused
    uint64_t loops = 0;   // passes completed
    std::map<std::string, uint64_t> by_topic;
};

class Replayer {
public:
    // Borrows all three for its lifetime.
    Replayer(Reader& reader, ReplayOptions options, ReplaySink& sink, ReplayClock& clock);

    // Replays until the end (or forever with loop) or stop(). The status reports a
    // damaged recording (everything intact was still replayed) or a sink failure.
    Status run();
    // Thread-safe: from a signal watcher or a keyboard thread.
    void pause();
    void resume();
    void toggle_pause();
    void stop();
    bool paused() const { return paused_; }
    ReplayCounters counters() const;

private:
    // Waits until `target` of replay time; false when stopped.
    bool wait_for(int64_t target_ns);
    bool publish(const Channel& ch, const Message& m);

    Reader& reader_;
    const ReplayOptions options_;
    ReplaySink& sink_;
    ReplayClock& clock_;
    std::atomic<bool> paused_{false};
    std::atomic<bool> stop_{false};
    int64_t paused_total_ = 0;  // run() thread only
    std::map<uint16_t, bool> prepared_;  // run() thread only: channel -> usable
    mutable std::mutex mutex_;
    ReplayCounters counters_;  // guarded by mutex_
    Status sink_error_;        // run() thread only
};

}  // namespace pbi::record
