#include "record/replayer.hpp"

#include <chrono>
#include <climits>
#include <vector>

namespace pbi::record {

int64_t SteadyReplayClock::now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void SteadyReplayClock::wait_until(int64_t t_ns)
{
    std::unique_lock lock(mutex_);
    const uint64_t w = wakes_;
    const auto deadline = t_ns == INT64_MAX ? std::chrono::steady_clock::time_point::max()
                                            : std::chrono::steady_clock::time_point(std::chrono::nanoseconds(t_ns));
    if (deadline == std::chrono::steady_clock::time_point::max()) {
        cv_.wait(lock, [&] { return wakes_ != w; });
    } else {
        cv_.wait_until(lock, deadline, [&] { return wakes_ != w; });
    }
}

void SteadyReplayClock::wake()
{
    {
        std::lock_guard lock(mutex_);
        ++wakes_;
    }
    cv_.notify_all();
}

Replayer::Replayer(Reader& reader, ReplayOptions options, ReplaySink& sink, ReplayClock& clock)
    : reader_(reader), options_(std::move(options)), sink_(sink), clock_(clock)
{
    paused_ = options_.start_paused;
}

void Replayer::pause()
{
    paused_ = true;
    clock_.wake();
}

void Replayer::resume()
{
    paused_ = false;
    clock_.wake();
}

void Replayer::toggle_pause()
{
    paused_ = !paused_;
    clock_.wake();
}

void Replayer::stop()
{
    stop_ = true;
    clock_.wake();
}

ReplayCounters Replayer::counters() const
{
    std::lock_guard lock(mutex_);
    return counters_;
}

bool Replayer::wait_for(int64_t target_ns)
{
    for (;;) {
        if (stop_) {
            return false;
        }
        if (paused_) {
            const int64_t from = clock_.now_ns();
            while (paused_ && !stop_) {
                clock_.wait_until(INT64_MAX);
            }
            paused_total_ += clock_.now_ns() - from;
            continue;
        }
        if (clock_.now_ns() >= target_ns + paused_total_) {
            return true;
        }
        clock_.wait_until(target_ns + paused_total_);
    }
}

bool Replayer::publish(const Channel& ch, const Message& m)
{
    Status st = sink_.publish(ch, m);
    std::lock_guard lock(mutex_);
    if (st) {
        ++counters_.published;
        ++counters_.by_topic[ch.topic];
    } else {
        ++counters_.failed;
        if (sink_error_) {
            sink_error_ = st;
        }
    }
    return true;
}

Status Replayer::run()
{
    const FileSummary& fs = reader_.summary();
    // Which channels to replay, prepared once.
    for (const auto& [id, ch] : fs.channels) {
        if (options_.topic_filter && !options_.topic_filter(ch.topic)) {
            continue;
        }
        const auto sc = fs.schemas.find(ch.schema_id);
        const Schema schema = sc != fs.schemas.end() ? sc->second : Schema{};
        prepared_[id] = static_cast<bool>(sink_.prepare(ch, schema));
    }
    sink_.ready();
    auto usable = [&](uint16_t id) {
        const auto it = prepared_.find(id);
        return it != prepared_.end() && it->second;
    };
    auto is_state = [&](uint16_t id) {
        const auto it = fs.channels.find(id);
        if (it == fs.channels.end()) {
            return false;
        }
        const auto m = it->second.metadata.find("pbi.intent");
        return m != it->second.metadata.end() && m->second == "state";
    };
    const uint64_t begin = fs.statistics.message_start_time;
    const uint64_t offset_ns = static_cast<uint64_t>(options_.start_offset_s * 1e9);
    Status file_status;
    do {
        // The newest state message per (channel, key) before the offset, delivered first.
        std::map<std::pair<uint16_t, std::string>, Message> state;
        bool started = false;
        int64_t wall0 = 0;
        uint64_t log0 = 0;
        paused_total_ = 0;
        auto start = [&](uint64_t log_time) {
            started = true;
            for (const auto& [key, m] : state) {
                if (!wait_for(clock_.now_ns() - paused_total_)) {
                    return false;
                }
                publish(fs.channels.at(key.first), m);
            }
            state.clear();
            wall0 = clock_.now_ns();
            log0 = log_time;
            return true;
        };
        bool stopped = false;
        Status st = reader_.for_each_message([&](const Message& m) {
            if (!usable(m.channel_id)) {
                return true;
            }
            const Channel& ch = fs.channels.at(m.channel_id);
            if (m.log_time < begin + offset_ns) {
                if (is_state(m.channel_id)) {
                    state[{m.channel_id, sink_.state_key(ch, m)}] = m;
                }
                return true;
            }
            if (!started && !start(m.log_time)) {
                stopped = true;
                return false;
            }
            if (options_.rate > 0) {
                const auto due = wall0 + static_cast<int64_t>(static_cast<double>(m.log_time - log0) / options_.rate);
                if (!wait_for(due)) {
                    stopped = true;
                    return false;
                }
            } else if (stop_ || (paused_ && !wait_for(clock_.now_ns()))) {
                stopped = true;
                return false;
            }
            publish(ch, m);
            return true;
        });
        if (!started && !stopped) {
            start(0);  // an offset past the end still delivers the state
        }
        if (!st) {
            file_status = st;
        }
        if (stopped || stop_) {
            break;
        }
        std::lock_guard lock(mutex_);
        ++counters_.loops;
    } while (options_.loop && !stop_);
    if (!file_status) {
        return file_status;
    }
    return sink_error_;
}

}  // namespace pbi::record
