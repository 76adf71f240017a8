// A queue from middleware threads to a service's own loop. DDS callbacks push() (any
// thread, never blocking on the service's work); the loop polls fd(), readable while
// items wait, and drain()s them on its one thread.
//
// Lanes, for overload: an Inbox has one or more lanes, each FIFO with its own
// capacity. drain() takes lane 0 first, then lane 1, and so on, so an urgent item (a
// Stop) pushed on an earlier lane overtakes a backlog on a later one. A push onto a full
// lane is refused: push() returns false, the item is not kept, and the lane's dropped()
// count grows; nothing already queued is ever lost. The default Inbox is one unbounded
// lane: arrival order, nothing refused (as before lanes existed).
// Thread-safe: push from any thread; drain, drain_lane from the loop's thread.
#pragma once

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <deque>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace pbi::app {

template <class T>
class Inbox {
public:
    static constexpr std::size_t kUnbounded = std::numeric_limits<std::size_t>::max();

    // One unbounded lane. Throws std::system_error if the eventfd cannot be made.
    Inbox() : Inbox(std::vector<std::size_t>{kUnbounded}) {}
    // One lane per capacity (items it holds at most; kUnbounded: no limit), lane 0 drained
    // first. Throws std::invalid_argument for no lane or a capacity of 0.
    explicit Inbox(const std::vector<std::size_t>& capacities) : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC))
    {
        if (fd_ < 0) {
            throw std::system_error(errno, std::generic_category(), "eventfd");
        }
        if (capacities.empty()) {
            ::close(fd_);
            throw std::invalid_argument("Inbox: at least one lane");
        }
        lanes_.reserve(capacities.size());
        for (const std::size_t c : capacities) {
            if (c == 0) {
                ::close(fd_);
                throw std::invalid_argument("Inbox: a lane's capacity must be at least 1");
            }
            lanes_.push_back(std::make_unique<Lane>(c));
        }
    }
    ~Inbox() { ::close(fd_); }
    Inbox(const Inbox&) = delete;
    Inbox& operator=(const Inbox&) = delete;

    // Queues `item` on `lane` (0 when there is one); false (not queued, counted in
    // dropped(lane)) when the lane holds its capacity. Throws std::out_of_range for a
    // lane that does not exist.
    bool push(T item, std::size_t lane = 0)
    {
        Lane& l = *lanes_.at(lane);
        bool was_empty = false;
        {
            std::lock_guard lock(mutex_);
            if (l.items.size() >= l.capacity) {
                l.dropped.fetch_add(1, std::memory_order_relaxed);
                return false;
            }
            was_empty = total_ == 0;
            l.items.push_back(std::move(item));
            ++total_;
            l.size.store(l.items.size(), std::memory_order_relaxed);
            l.high_water = std::max(l.high_water, l.items.size());
        }
        // fd() is readable whenever anything waits: only the first item since the inbox was
        // last empty needs the (system) call, so a flood costs one wake per drain, not per item.
        if (was_empty) {
            wake();
        }
        return true;
    }
    // Up to `limit` items (all by default), lane 0's first, each lane's oldest first; fd()
    // stays readable while more remain, so a loop that takes batches is woken again.
    std::deque<T> drain(std::size_t limit = kUnbounded)
    {
        uint64_t count = 0;
        [[maybe_unused]] const auto n = ::read(fd_, &count, sizeof count);
        std::deque<T> out;
        bool more = false;
        {
            std::lock_guard lock(mutex_);
            for (auto& l : lanes_) {
                take(*l, out, limit);
                more = more || !l->items.empty();
            }
        }
        if (more) {
            wake();
        }
        return out;
    }
    // Up to `limit` of one lane's oldest items (a loop working through a batch takes the
    // urgent lane between items this way). Keeps fd() readable while anything remains.
    std::deque<T> drain_lane(std::size_t lane, std::size_t limit = kUnbounded)
    {
        std::deque<T> out;
        Lane& l = *lanes_.at(lane);
        {
            std::lock_guard lock(mutex_);
            take(l, out, limit);
        }
        return out;
    }
    // Whether `lane` holds anything now (a relaxed read, no lock: for a loop to poll
    // between items).
    bool waiting(std::size_t lane) const { return lanes_.at(lane)->size.load(std::memory_order_relaxed) > 0; }
    // Items queued on `lane` now.
    std::size_t size(std::size_t lane = 0) const { return lanes_.at(lane)->size.load(std::memory_order_relaxed); }
    // Pushes refused on `lane` because it was full, since construction.
    uint64_t dropped(std::size_t lane = 0) const { return lanes_.at(lane)->dropped.load(std::memory_order_relaxed); }
    // The most items `lane` ever held at once.
    std::size_t high_water(std::size_t lane = 0) const
    {
        std::lock_guard lock(mutex_);
        return lanes_.at(lane)->high_water;
    }
    std::size_t capacity(std::size_t lane = 0) const { return lanes_.at(lane)->capacity; }
    std::size_t lanes() const { return lanes_.size(); }
    int fd() const { return fd_; }

private:
    struct Lane {
        explicit Lane(std::size_t c) : capacity(c) {}
        const std::size_t capacity;
        std::deque<T> items;                // guarded by mutex_
        std::size_t high_water = 0;         // guarded by mutex_
        std::atomic<std::size_t> size{0};   // items.size(), written under mutex_
        std::atomic<uint64_t> dropped{0};
    };

    // Moves up to `limit` - out.size() of l's oldest items to `out`; mutex_ held.
    void take(Lane& l, std::deque<T>& out, std::size_t limit)
    {
        const std::size_t room = limit > out.size() ? limit - out.size() : 0;
        const std::size_t n = std::min(room, l.items.size());
        total_ -= n;
        if (n == l.items.size() && out.empty()) {
            out = std::exchange(l.items, {});
        } else {
            const auto end = l.items.begin() + static_cast<std::ptrdiff_t>(n);
            out.insert(out.end(), std::make_move_iterator(l.items.begin()), std::make_move_iterator(end));
            l.items.erase(l.items.begin(), end);
        }
        l.size.store(l.items.size(), std::memory_order_relaxed);
    }
    void wake()
    {
        const uint64_t one = 1;
        [[maybe_unused]] const auto n = ::write(fd_, &one, sizeof one);
    }

    int fd_ = -1;
    mutable std::mutex mutex_;
    std::vector<std::unique_ptr<Lane>> lanes_;  // fixed after construction
    std::size_t total_ = 0;                     // items in all lanes; guarded by mutex_
};

}  // namespace pbi::app
