// What both backends keep about the bus: matched-reader counts and the discovery graph
// (`pbi topic list`), each with waiting by condition and deadline.
#pragma once

#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "bus/bus.hpp"

namespace pbi::bus::detail {

// Counts the remote endpoints matched with one writer or reader.
class MatchCounter {
public:
    void set(int64_t count)
    {
        {
            std::lock_guard lock(mutex_);
            count_ = count < 0 ? 0 : static_cast<std::size_t>(count);
        }
        changed_.notify_all();
    }
    std::size_t get() const
    {
        std::lock_guard lock(mutex_);
        return count_;
    }
    bool wait_for(std::size_t wanted, Timeout timeout) const
    {
        std::unique_lock lock(mutex_);
        return changed_.wait_for(lock, timeout, [&] { return count_ >= wanted; });
    }

private:
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::size_t count_ = 0;  // guarded by mutex_
};

// Participants (by a key the backend chooses) and their endpoints (by GUID).
class DiscoveryGraph {
public:
    void set_participant(const std::string& key, std::string name, std::string user_data = "")
    {
        change([&] { participants_[key] = {std::move(name), std::move(user_data)}; });
    }
    // Removes the participant and every endpoint it had.
    void remove_participant(const std::string& key)
    {
        change([&] {
            participants_.erase(key);
            std::erase_if(endpoints_, [&](const auto& e) { return e.second.participant_key == key; });
        });
    }
    void set_endpoint(const std::string& guid, std::string participant_key, EndpointInfo info)
    {
        change([&] { endpoints_[guid] = Endpoint{std::move(participant_key), std::move(info)}; });
    }
    void remove_endpoint(const std::string& guid)
    {
        change([&] { endpoints_.erase(guid); });
    }

    std::vector<EndpointInfo> endpoints() const
    {
        std::lock_guard lock(mutex_);
        std::vector<EndpointInfo> all;
        for (const auto& [guid, e] : endpoints_) {
            EndpointInfo info = e.info;
            if (auto it = participants_.find(e.participant_key); it != participants_.end()) {
                info.participant = it->second.name;
                info.participant_user_data = it->second.user_data;
            }
            all.push_back(std::move(info));
        }
        return all;
    }

    bool wait_for(const std::function<bool(const std::vector<EndpointInfo>&)>& pred, Timeout timeout) const
    {
        const auto deadline = Clock::now() + timeout;
        for (;;) {
            uint64_t seen = 0;
            {
                std::lock_guard lock(mutex_);
                seen = generation_;
            }
            if (pred(endpoints())) {
                return true;
            }
            std::unique_lock lock(mutex_);
            if (!changed_.wait_until(lock, deadline, [&] { return generation_ != seen; })) {
                lock.unlock();
                return pred(endpoints());
            }
        }
    }

private:
    template <class F>
    void change(F&& f)
    {
        {
            std::lock_guard lock(mutex_);
            f();
            ++generation_;
        }
        changed_.notify_all();
    }

    struct Endpoint {
        std::string participant_key;
        EndpointInfo info;
    };
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::map<std::string, Endpoint> endpoints_;  // by GUID, guarded by mutex_
    struct ParticipantRecord {
        std::string name;
        std::string user_data;
    };
    std::map<std::string, ParticipantRecord> participants_;  // by key, guarded by mutex_
    uint64_t generation_ = 0;                    // +1 per change, guarded by mutex_
};

}  // namespace pbi::bus::detail
