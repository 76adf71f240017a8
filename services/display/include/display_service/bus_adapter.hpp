// pbi-display's transport: the DDS side of DisplayCore.
//
// Every subscription enters through an app::EntryGate: a sample with a NaN or infinite
// field never reaches the browsers (refused, counted, logged with the field by
// app::Refusals, the topic as its kind). What passes becomes a job calling the core, in a
// JobQueue; a sensor stream's job replaces the one of the same robot still waiting
// (drop-to-latest), so the queue stays short whatever the rate. The service's loop runs
// the jobs (the core serialises and fans out to the browsers); suggestions have a queue
// of their own, run by a Worker thread, since their ghost takes ~0.1 s to simulate and
// must not hold up the robot states. Nothing a browser does can block a callback. The
// GUI's commands go straight to the publishers (thread-safe writes).
#pragma once

#include <chrono>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "app/refusals.hpp"
#include "bus/bus.hpp"
#include "display_service/core.hpp"

namespace pbi::display_service {

// Jobs from middleware threads, run in order on the thread that calls run(). fd() is
// readable while jobs wait (for app::ServiceLoop::watch). Thread-safe: push from any
// thread; run from one.
class JobQueue {
public:
    explicit JobQueue(std::size_t limit = 10000);  // jobs waiting before the oldest is dropped
    ~JobQueue();
    JobQueue(const JobQueue&) = delete;
    JobQueue& operator=(const JobQueue&) = delete;

    void push(std::function<void()> job);
    // Replaces a waiting job with the same slot (drop-to-latest), else queues it.
    void push_latest(const std::string& slot, std::function<void()> job);
    // Runs up to `limit` waiting jobs, oldest first; fd() stays readable while more wait.
    // A job that throws is logged ("sample not shown") and the next one runs.
    void run(std::size_t limit);
    int fd() const { return fd_; }
    std::size_t dropped() const;

private:
    void wake();
    const std::size_t limit_;
    const int fd_;  // eventfd
    mutable std::mutex mutex_;
    std::deque<std::pair<std::string, std::function<void()>>> jobs_;  // guarded by mutex_
    std::map<std::string, std::function<void()>> latest_;               // guarded by mutex_
    std::size_t dropped_ = 0;                                           // guarded by mutex_
};

// A thread of its own running `queue`'s jobs one at a time. The destructor lets the job
// running finish and leaves the rest. `queue` is borrowed and must outlive the worker.
class Worker {
public:
    explicit Worker(JobQueue& queue);
    ~Worker();
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

private:
    void run();
    JobQueue& queue_;
    const int stop_;  // eventfd, written by the destructor
    std::thread thread_;
};

class BusOutputs : public Outputs {
public:
    explicit BusOutputs(bus::Participant& p);
    void task(const msg::TaskRequest& r) override;
    void program(const msg::ProgramCommand& c) override;
    void response(const msg::SuggestionResponse& r) override;
    // Waits up to `timeout` per topic for the matched readers to acknowledge what was sent.
    void flush(std::chrono::milliseconds timeout);

private:
    bus::Publisher<msg::TaskRequest> task_;
    bus::Publisher<msg::ProgramCommand> program_;
    bus::Publisher<msg::SuggestionResponse> response_;
};

// Every subscription of the display, feeding `core` through `jobs`; suggestions go
// through `ghosts`, a newer suggestion for a robot replacing one still waiting. The
// queues and the core are borrowed and must outlive the inputs.
class BusInputs {
public:
    BusInputs(bus::Participant& p, DisplayCore& core, JobQueue& jobs, JobQueue& ghosts);

private:
    // `removed`, when given, is called with a disposed instance (its key fields only).
    template <class T, class Key>
    void subscribe(bus::Participant& p, const bus::Topic<T>& topic, JobQueue& queue, DisplayCore& core,
                   void (DisplayCore::*handle)(const T&), Key key, void (DisplayCore::*removed)(const T&) = nullptr);

    app::Refusals refusals_;
    std::vector<std::shared_ptr<void>> feeds_;  // what each gate pushes into, type-erased
    std::vector<std::shared_ptr<void>> subs_;   // the bus::Subscriber<T>s; gone before feeds_
};

}  // namespace pbi::display_service
