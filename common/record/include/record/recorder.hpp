// The recorder: messages handed over by any thread (a DDS callback) are queued and written
// to MCAP files by one writer thread, so a slow disk never blocks the middleware. When the
// queue is full a message is dropped and counted, never lost silently: the counts are in
// counters() and in a "pbi.record" metadata record of every file.
//
// Nothing here knows about DDS; record/bus_bridge.hpp feeds it from the bus.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "record/mcap.hpp"

namespace pbi::record {

struct RecorderOptions {
    std::string output;              // first file, e.g. "run.mcap"; split files are run_001.mcap, ...
    WriterOptions writer;            // compression and chunk size
    uint64_t split_bytes = 0;        // start a new file once one reaches this many bytes; 0: never
    double split_seconds = 0;        // start a new file after this much log time (s); 0: never
    std::size_t queue_bytes = 256u << 20;  // message bytes held for the writer thread before dropping
};

struct RecordedTopic {
    std::string name;       // "pbi/robot/state"
    std::string type_name;  // schema name, "pbi::msg::RobotState"
    std::string intent;     // "sensor", "event", "command", "state" (channel metadata pbi.intent)
};

struct RecorderCounters {
    uint64_t received = 0;  // handed to push()
    uint64_t written = 0;   // written into a file
    uint64_t dropped = 0;   // refused because the queue was full
    uint64_t chunks = 0;    // chunks written, all files
    std::map<std::string, uint64_t> dropped_by_topic;
    std::vector<std::string> files;  // every file opened, in order
};

namespace detail {
struct Queued {
    std::size_t topic = 0;
    uint64_t log_time = 0, publish_time = 0;
    std::vector<std::byte> data;
};
}  // namespace detail

class Recorder {
public:
    // Opens the first file and starts the writer thread; nullptr and `status` on failure.
    static std::unique_ptr<Recorder> start(const RecorderOptions& options, std::string_view schema_text,
                                           Status& status);
    ~Recorder();  // stop()
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // Registers a topic; returns the index push() takes. Thread-safe.
    std::size_t add_topic(const RecordedTopic& topic);
    // Queues one message (its bytes as they travelled). Thread-safe, never blocks on I/O.
    // False when it was dropped because the queue is full.
    bool push(std::size_t topic, uint64_t log_time_ns, uint64_t publish_time_ns, std::vector<std::byte> data);
    // Called on the writer thread after every chunk written and every new file.
    void on_progress(std::function<void(const RecorderCounters&)> f);

    // Writes what is queued, closes the file (summary and all) and joins the thread.
    // Idempotent; returns the first write error met, if any.
    Status stop();
    RecorderCounters counters() const;
    // Blocks until `n` messages are written or stop() is called; true if they were.
    bool wait_for_written(uint64_t n);

private:
    Recorder() = default;
    void run();
    Status open_file();
    Status write_one(detail::Queued& q);

    RecorderOptions options_;
    std::string schema_text_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::condition_variable written_cv_;  // counters_.written grew, or stopping_
    std::deque<detail::Queued> queue_;         // guarded by mutex_
    std::size_t queued_bytes_ = 0;              // guarded by mutex_
    bool stopping_ = false;                     // guarded by mutex_
    std::vector<RecordedTopic> topics_;         // guarded by mutex_
    RecorderCounters counters_;                 // guarded by mutex_
    Status error_;                              // guarded by mutex_
    std::function<void(const RecorderCounters&)> progress_;  // guarded by mutex_
    // Writer thread only.
    std::unique_ptr<Writer> writer_;
    uint64_t file_start_time_ = 0;
    bool file_has_messages_ = false;
    std::map<std::size_t, uint16_t> channel_of_topic_;
    std::map<std::string, uint16_t> schema_of_type_;
    std::map<std::size_t, uint32_t> sequence_;
    int file_number_ = 0;
    std::thread thread_;
    bool stopped_ = false;
};

// "run.mcap", 3 -> "run_003.mcap"; 0 -> "run.mcap".
std::string split_file_name(const std::string& first, int n);

}  // namespace pbi::record
