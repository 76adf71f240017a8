// A thread-safe log of one topic's samples, filled from a subscriber callback and read by
// the test with waiting: wait(pred) returns the first sample from the read position on
// that satisfies pred and moves the position past it; find(pred) searches the whole log
// and leaves the position alone; last(pred) is the newest match, without waiting.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

namespace pbi::testing {

template <class T, int kDefaultTimeoutS = 20>
class SampleLog {
public:
    using Timeout = std::chrono::milliseconds;
    static constexpr Timeout kDefaultTimeout{kDefaultTimeoutS * 1000};

    void add(const T& s)
    {
        std::lock_guard lock(m_);
        items_.push_back(s);
        cv_.notify_all();
    }
    std::optional<T> wait(std::function<bool(const T&)> pred, Timeout timeout = kDefaultTimeout)
    {
        std::unique_lock lock(m_);
        std::optional<T> found;
        cv_.wait_for(lock, timeout, [&] {
            for (; seen_ < items_.size(); ++seen_) {
                if (pred(items_[seen_])) {
                    found = items_[seen_++];
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    // The first sample ever logged that satisfies pred, waiting for one until the timeout.
    std::optional<T> find(std::function<bool(const T&)> pred, Timeout timeout = kDefaultTimeout)
    {
        std::unique_lock lock(m_);
        std::optional<T> found;
        std::size_t from = 0;
        cv_.wait_for(lock, timeout, [&] {
            for (; from < items_.size(); ++from) {
                if (pred(items_[from])) {
                    found = items_[from];
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    // The newest sample that satisfies pred, if any, now.
    std::optional<T> last(std::function<bool(const T&)> pred)
    {
        std::lock_guard lock(m_);
        for (auto it = items_.rbegin(); it != items_.rend(); ++it) {
            if (pred(*it)) return *it;
        }
        return std::nullopt;
    }
    std::optional<T> next(Timeout timeout = kDefaultTimeout)
    {
        return wait([](const T&) { return true; }, timeout);
    }
    std::size_t size()
    {
        std::lock_guard lock(m_);
        return items_.size();
    }
    std::optional<T> last()
    {
        std::lock_guard lock(m_);
        return items_.empty() ? std::nullopt : std::optional<T>(items_.back());
    }
    // Moves the read position past everything logged so far.
    void skip_all()
    {
        std::lock_guard lock(m_);
        seen_ = items_.size();
    }

private:
    std::mutex m_;
    std::condition_variable cv_;
    std::vector<T> items_;
    std::size_t seen_ = 0;
};

}  // namespace pbi::testing
