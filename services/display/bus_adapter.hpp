// pbi-display's transport: the DDS side of DisplayCore. Subscription callbacks only
// queue the sample (a sensor stream keeps just the newest per robot, so the queue stays
// short whatever the rate) and return; one worker thread feeds the core (a second one
// simulates suggestions' ghosts), which
// serialises and fans out to the browsers. Nothing a browser does can block a callback.
// The GUI's commands go straight to the publishers (thread-safe writes).
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <mutex>
#include <thread>
#include <vector>

#include "bus/bus.hpp"
#include "display.hpp"

namespace pbi::display_service {

// Jobs from middleware threads, run in order on one worker thread.
class Worker {
public:
    explicit Worker(std::size_t limit = 10000);  // jobs waiting before the oldest is dropped
    ~Worker();                                     // finishes the job running, drops the rest
    void push(std::function<void()> job);
    // Replaces a waiting job with the same slot (drop-to-latest), else queues it.
    void push_latest(const std::string& slot, std::function<void()> job);
    std::size_t dropped() const;

private:
    void run();
    const std::size_t limit_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<std::pair<std::string, std::function<void()>>> jobs_;  // guarded by mutex_
    std::map<std::string, std::function<void()>> latest_;               // guarded by mutex_
    std::size_t dropped_ = 0;                                           // guarded by mutex_
    bool stop_ = false;                                                 // guarded by mutex_
    std::thread thread_;
};

class BusOutputs : public display::Outputs {
public:
    explicit BusOutputs(bus::Participant& p);
    void task(const msg::TaskRequest& r) override;
    void program(const msg::ProgramCommand& c) override;
    void response(const msg::SuggestionResponse& r) override;
    void flush(std::chrono::milliseconds timeout);

private:
    bus::Publisher<msg::TaskRequest> task_;
    bus::Publisher<msg::ProgramCommand> program_;
    bus::Publisher<msg::SuggestionResponse> response_;
};

// Every subscription of the display, feeding `core` through `worker`; suggestions go
// through `ghosts` (their ghost takes ~0.1 s to simulate, which must not hold up the
// robot states), a newer suggestion for a robot replacing one still waiting.
class BusInputs {
public:
    BusInputs(bus::Participant& p, display::DisplayCore& core, Worker& worker, Worker& ghosts);

private:
    std::vector<std::shared_ptr<void>> subs_;  // the bus::Subscriber<T>s, type-erased
};

}  // namespace pbi::display_service
