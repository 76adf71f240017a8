// The state every browser sees, and its fan-out. Producers (any thread) set the latest
// state of a slot (channel + key, e.g. "robot/state" + "cye") or append an event to a
// channel; the hub keeps the newest state of every slot and the last `event_history`
// events, and hands each frame to every attached client. A client that attaches late
// first gets the whole current state at once: a "hello" frame with its id, every state,
// then the event history, with no update lost or duplicated between that snapshot and
// what follows (both happen under one lock).
//
// Frames sent to browsers are JSON text, built once and shared by every client:
//   {"ch":"hello","data":{"client":"gui-3"}}
//   {"ch":"<channel>","key":"<key>","data":<state, or null when cleared>}
//   {"ch":"<channel>","ev":true,"data":<event>}
// `data` is passed in already serialised (the caller's JSON); the hub never parses it.
//
// Thread-safe. Sink::deliver is called with the hub's lock held: it must be quick and
// must not call back into the hub (a server session queues the frame and returns).
#pragma once

#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "web/outbox.hpp"

namespace pbi::web {

// Where a client's frames go. `slot` is the state slot ("channel\nkey") or empty for an event.
class Sink {
public:
    virtual ~Sink() = default;
    virtual void deliver(const std::string& slot, Frame frame) = 0;
};

struct HubConfig {
    std::size_t event_history = 200;  // events kept for late joiners, over all channels
};

class Hub {
public:
    explicit Hub(HubConfig config = {}) : config_(config) {}

    // Replaces the state of (channel, key) and sends it to every client.
    void set_state(const std::string& channel, const std::string& key, const std::string& data_json);
    // Forgets the state of (channel, key); clients get it with data null. No-op if unknown.
    void clear_state(const std::string& channel, const std::string& key);
    // Appends an event to the history and sends it to every client.
    void event(const std::string& channel, const std::string& data_json);

    // Registers `sink` as client `client_id` and delivers the snapshot to it first.
    void attach(std::shared_ptr<Sink> sink, const std::string& client_id);
    void detach(const Sink* sink);
    void detach_all();

    std::size_t clients() const;
    // The serialised state of a slot, if set (for tests and tools).
    std::optional<std::string> state(const std::string& channel, const std::string& key) const;
    // Keys of every state slot of a channel.
    std::vector<std::string> keys(const std::string& channel) const;

    // The frame texts, for tests and for clients that build frames themselves.
    static std::string state_frame(const std::string& channel, const std::string& key, const std::string& data_json);
    static std::string event_frame(const std::string& channel, const std::string& data_json);
    static std::string slot_of(const std::string& channel, const std::string& key) { return channel + '\n' + key; }

private:
    struct State {
        std::string data;
        Frame frame;
    };
    const HubConfig config_;
    mutable std::mutex mutex_;
    std::map<std::string, State> states_;                       // guarded by mutex_, by slot
    std::deque<Frame> events_;                                  // guarded by mutex_
    std::vector<std::shared_ptr<Sink>> sinks_;                  // guarded by mutex_
};

}  // namespace pbi::web
