#include "match_board.hpp"

#include <algorithm>
#include <cstdio>

#include <bus_idl/bus.h>

namespace pbi::msg {
template <>
struct TypeName<pbi::bus::EndpointMatches> {
    static constexpr const char* value = "pbi::bus::EndpointMatches";
};
}  // namespace pbi::msg

namespace pbi::bus::detail {

std::string guid_hex(const unsigned char* bytes16)
{
    static constexpr char kHex[] = "0123456789abcdef";
    std::string s(32, '0');
    for (int i = 0; i < 16; ++i) {
        s[2 * i] = kHex[bytes16[i] >> 4];
        s[2 * i + 1] = kHex[bytes16[i] & 0xf];
    }
    return s;
}

const TypeOps& endpoint_matches_ops() { return type_ops<pbi::bus::EndpointMatches>(); }

class MatchBoard::Local {
public:
    explicit Local(MatchedNow f) : matched_now(std::move(f)) {}
    std::mutex call_mutex;  // held while matched_now runs and its announcement is written
    bool alive = true;      // guarded by call_mutex
    const MatchedNow matched_now;
    // Guarded by the board's mutex_:
    std::string guid;
    std::set<std::string> matched;  // as of the last announcement
    bool queued = false;            // in dirty_
};

MatchBoard::MatchBoard() = default;

MatchBoard::~MatchBoard()
{
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    if (announcer_.joinable()) {
        announcer_.join();
    }
    remote_reader_.reset();  // waits for a callback in flight, which uses this board
    announcements_.reset();
}

void MatchBoard::start(std::unique_ptr<Writer> announcements, std::unique_ptr<Reader> remote)
{
    announcements_ = std::move(announcements);
    remote_reader_ = std::move(remote);
    announcer_ = std::thread([this] { run(); });
}

SampleHandler MatchBoard::handler()
{
    return [this](const void* sample, const SampleInfo& info) {
        const auto& m = *static_cast<const pbi::bus::EndpointMatches*>(sample);
        {
            std::lock_guard lock(mutex_);
            if (info.valid_data) {
                announced_[m.endpoint()] = std::set<std::string>(m.matched().begin(), m.matched().end());
            } else {
                announced_.erase(m.endpoint());
            }
        }
        changed_.notify_all();
    };
}

std::shared_ptr<MatchBoard::Local> MatchBoard::add(MatchedNow matched_now)
{
    return std::make_shared<Local>(std::move(matched_now));
}

void MatchBoard::set_guid(const std::shared_ptr<Local>& local, const std::string& guid)
{
    {
        std::lock_guard lock(mutex_);
        local->guid = guid;
    }
    changed(local);
}

void MatchBoard::changed(const std::shared_ptr<Local>& local)
{
    {
        std::lock_guard lock(mutex_);
        if (local->queued) {
            return;
        }
        local->queued = true;
        dirty_.push_back(local);
    }
    changed_.notify_all();
}

void MatchBoard::remove(const std::shared_ptr<Local>& local)
{
    std::lock_guard call(local->call_mutex);
    local->alive = false;
    std::string guid;
    {
        std::lock_guard lock(mutex_);
        std::erase(dirty_, local);
        guid = local->guid;
        announced_.erase(guid);
    }
    if (!guid.empty()) {
        pbi::bus::EndpointMatches m;
        m.endpoint(guid);
        if (auto st = announcements_->dispose(&m); !st) {
            std::fprintf(stderr, "pbi-bus: %s: %s\n", kMatchesTopic, st.error().message().c_str());
        }
    }
}

bool MatchBoard::wait_confirmed(const std::shared_ptr<Local>& local, std::size_t count, Timeout timeout)
{
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return confirmed_locked(*local) >= count; });
}

std::size_t MatchBoard::confirmed_locked(const Local& local) const
{
    return static_cast<std::size_t>(std::count_if(local.matched.begin(), local.matched.end(), [&](const std::string& peer) {
        const auto it = announced_.find(peer);
        return it != announced_.end() && it->second.contains(local.guid);
    }));
}

void MatchBoard::run()
{
    for (;;) {
        std::vector<std::shared_ptr<Local>> batch;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return stopping_ || !dirty_.empty(); });
            if (stopping_) {
                return;
            }
            batch.swap(dirty_);
            for (auto& l : batch) {
                l->queued = false;
            }
        }
        for (auto& l : batch) {
            std::lock_guard call(l->call_mutex);
            std::string guid;
            {
                std::lock_guard lock(mutex_);
                guid = l->guid;
            }
            // Before its guid is set the entity is still being made; set_guid queues it again.
            if (!l->alive || guid.empty()) {
                continue;
            }
            std::vector<std::string> now = l->matched_now();
            {
                std::lock_guard lock(mutex_);
                l->matched = std::set<std::string>(now.begin(), now.end());
                announced_[guid] = l->matched;  // our own announcement, without waiting for its echo
            }
            changed_.notify_all();
            announce(guid, now);
        }
    }
}

void MatchBoard::announce(const std::string& guid, const std::vector<std::string>& matched)
{
    pbi::bus::EndpointMatches m;
    m.endpoint(guid);
    m.matched(matched);
    if (auto st = announcements_->write(&m); !st) {
        std::fprintf(stderr, "pbi-bus: %s: %s\n", kMatchesTopic, st.error().message().c_str());
    }
}

}  // namespace pbi::bus::detail
