// The ping side's bookkeeping of a ping-pong run, shared by pbi-latency-peer-<vendor> (the
// PBI bus) and pbi-latency-plain-<vendor> (the vendor's own API), so that both measure
// alike: one probe in flight; 300 ms of warm-up after the first probe, then `duration` of
// round trips; a pong of another sequence number is stale and ignored. Thread-safe: the
// middleware's thread reports pongs while the main thread waits.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace pbi::bench {

// Serialized size of a probe: seq (4) + padding (4) + sent (8) + payload length (4) + payload.
inline constexpr std::size_t kProbeOverhead = 20;
inline std::size_t payload_bytes(std::size_t sample_size)
{
    return sample_size > kProbeOverhead ? sample_size - kProbeOverhead : 0;
}

struct Figures {
    double p50 = 0, p99 = 0, max = 0;
    std::size_t count = 0;
};

inline Figures summarize(std::vector<double> us)
{
    Figures f;
    if (us.empty()) {
        return f;
    }
    std::sort(us.begin(), us.end());
    auto at = [&](double q) { return us[std::min(us.size() - 1, static_cast<std::size_t>(q * us.size()))]; };
    f.p50 = at(0.50);
    f.p99 = at(0.99);
    f.max = us.back();
    f.count = us.size();
    return f;
}

// What a ping process prints for its orchestrator, and how the orchestrator reads it.
inline void print_result(const Figures& f)
{
    std::printf("RESULT %zu %.3f %.3f %.3f\n", f.count, f.p50, f.p99, f.max);
    std::fflush(stdout);
}
inline Figures parse_result(const std::string& line)
{
    Figures f;
    if (std::sscanf(line.c_str(), "RESULT %zu %lf %lf %lf", &f.count, &f.p50, &f.p99, &f.max) != 4) {
        return {};
    }
    return f;
}

class RoundTrips {
public:
    using Clock = std::chrono::steady_clock;
    explicit RoundTrips(std::chrono::duration<double> duration) : duration_(duration) {}

    // The sequence number of the first probe; the run's clock starts now (after the match,
    // which can take longer than a quick run across vendors).
    uint32_t start()
    {
        std::lock_guard lock(m_);
        start_ = sent_ = Clock::now();
        seq_ = 1;
        return seq_;
    }

    // A pong arrived: the sequence number of the next probe to send now, or nullopt when it
    // was stale or the run is over.
    std::optional<uint32_t> on_pong(uint32_t seq)
    {
        const auto now = Clock::now();
        std::lock_guard lock(m_);
        if (done_ || seq != seq_) {
            return std::nullopt;
        }
        if (now - start_ > kWarmUp) {
            us_.push_back(std::chrono::duration<double, std::micro>(now - sent_).count());
        }
        if (now - start_ > duration_ + kWarmUp) {
            done_ = true;
            cv_.notify_all();
            return std::nullopt;
        }
        sent_ = Clock::now();
        return ++seq_;
    }

    // Waits for the run's end; false if the pong stopped answering for `limit` beyond it.
    bool wait(std::chrono::duration<double> limit)
    {
        std::unique_lock lock(m_);
        const bool ended = cv_.wait_for(lock, duration_ + kWarmUp + limit, [&] { return done_; });
        done_ = true;
        return ended;
    }

    Figures figures() const
    {
        std::lock_guard lock(m_);
        return summarize(us_);
    }

private:
    static constexpr std::chrono::milliseconds kWarmUp{300};
    const std::chrono::duration<double> duration_;
    mutable std::mutex m_;
    std::condition_variable cv_;
    Clock::time_point start_, sent_;  // guarded by m_
    uint32_t seq_ = 0;
    bool done_ = false;
    std::vector<double> us_;
};

}  // namespace pbi::bench
