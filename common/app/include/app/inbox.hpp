// A queue from middleware threads to a service's own loop. DDS callbacks push() (any
// thread, never blocking on the service's work); the loop polls fd(), readable while
// items wait, and drain()s them in arrival order on its one thread.
#pragma once

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <deque>
#include <iterator>
#include <limits>
#include <mutex>
#include <system_error>
#include <utility>

namespace pbi::app {

template <class T>
class Inbox {
public:
    // Throws std::system_error if the eventfd cannot be made.
    Inbox() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC))
    {
        if (fd_ < 0) {
            throw std::system_error(errno, std::generic_category(), "eventfd");
        }
    }
    ~Inbox() { ::close(fd_); }
    Inbox(const Inbox&) = delete;
    Inbox& operator=(const Inbox&) = delete;

    void push(T item)
    {
        {
            std::lock_guard lock(mutex_);
            items_.push_back(std::move(item));
        }
        wake();
    }
    // Up to `limit` of the oldest items (all by default); fd() stays readable while more
    // remain, so a loop that takes batches is woken again.
    std::deque<T> drain(std::size_t limit = std::numeric_limits<std::size_t>::max())
    {
        uint64_t count = 0;
        [[maybe_unused]] const auto n = ::read(fd_, &count, sizeof count);
        std::lock_guard lock(mutex_);
        if (items_.size() <= limit) {
            return std::exchange(items_, {});
        }
        std::deque<T> out(std::make_move_iterator(items_.begin()),
                          std::make_move_iterator(items_.begin() + static_cast<std::ptrdiff_t>(limit)));
        items_.erase(items_.begin(), items_.begin() + static_cast<std::ptrdiff_t>(limit));
        wake();
        return out;
    }
    int fd() const { return fd_; }

private:
    void wake()
    {
        const uint64_t one = 1;
        [[maybe_unused]] const auto n = ::write(fd_, &one, sizeof one);
    }

    int fd_ = -1;
    std::mutex mutex_;
    std::deque<T> items_;  // guarded by mutex_
};

}  // namespace pbi::app
