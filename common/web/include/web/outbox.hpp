// One client's queue of frames waiting to be sent, bounded so that a slow or vanished
// client costs a fixed amount of memory and never slows anyone else.
//
//   - a state frame belongs to a slot ("robot/state/cye"); a newer frame for a slot that
//     is still waiting replaces the waiting one in place (drop-to-latest), so a stream
//     never piles up;
//   - an event frame is appended; when more than `event_limit` events wait, or the bytes
//     waiting exceed `byte_limit`, the oldest waiting events are dropped and counted.
// Frames are shared, immutable strings: one serialisation serves every client. A frame is
// text (JSON) or binary, as the WebSocket sends it.
// Not thread-safe (the owner locks).
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

namespace pbi::web {

using Frame = std::shared_ptr<const std::string>;

struct Outgoing {
    Frame frame;
    bool binary = false;
};

class Outbox {
public:
    // byte_limit 0: events are bounded by count only.
    explicit Outbox(std::size_t event_limit, std::size_t byte_limit = 0)
        : event_limit_(event_limit), byte_limit_(byte_limit)
    {
    }

    void push_state(const std::string& slot, Frame frame, bool binary = false);
    void push_event(Frame frame, bool binary = false);
    // The oldest waiting frame, if any.
    std::optional<Outgoing> pop();

    std::size_t size() const { return entries_.size(); }
    bool empty() const { return entries_.empty(); }
    // Bytes of the frames waiting.
    std::size_t bytes() const { return bytes_; }
    // State frames replaced before they were sent.
    std::size_t coalesced() const { return coalesced_; }
    // Event frames dropped because too many were waiting.
    std::size_t dropped() const { return dropped_; }

private:
    struct Entry {
        std::string slot;  // empty for an event
        Outgoing out;
    };
    void drop_oldest_event();
    const std::size_t event_limit_;
    const std::size_t byte_limit_;
    std::list<Entry> entries_;
    std::unordered_map<std::string, std::list<Entry>::iterator> by_slot_;
    std::size_t events_ = 0;
    std::size_t bytes_ = 0;
    std::size_t coalesced_ = 0;
    std::size_t dropped_ = 0;
};

}  // namespace pbi::web
