// Readiness proven on both sides of a match, for both backends.
//
// DDS matches each side of a reader-writer pair on its own: a writer that has matched a
// reader may write before that reader has matched the writer, and a volatile reader
// drops such samples (both vendors do; under load the gap lasts seconds). So each
// participant announces on pbi/bus/matches (idl/bus.idl, intent state), per endpoint
// of its own, the GUIDs of the remote endpoints it has matched; an endpoint's
// wait_for_matched(n) holds once n of its matched peers have announced it back.
//
// Threading: a backend's listener calls changed(); the board's own thread asks the
// endpoint for its matches (MatchedNow, outside any listener) and writes the
// announcement. Lifetime: the board belongs to its participant's core and outlives
// every endpoint, since endpoints keep the core alive.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bus/bus.hpp"

namespace pbi::bus::detail {

inline constexpr const char* kMatchesTopic = "pbi/bus/matches";

// PBI's own intents prove their matches; ROS 2 nodes announce nothing, so endpoints with
// a ROS 2 profile count the matches their side sees.
constexpr bool proves_matches(Intent intent)
{
    return intent != Intent::kRos2Default && intent != Intent::kRos2SensorData && intent != Intent::kRos2Graph;
}

// 16 GUID bytes (RTPS order: prefix, then entity id) as 32 lower-case hex digits.
std::string guid_hex(const unsigned char* bytes16);

// The TypeOps of pbi::bus::EndpointMatches.
const TypeOps& endpoint_matches_ops();

class MatchBoard {
public:
    // Lists the remote endpoints a local endpoint has matched, by guid_hex.
    using MatchedNow = std::function<std::vector<std::string>()>;
    // One local endpoint, as the board knows it.
    class Local;

    MatchBoard();
    ~MatchBoard();
    MatchBoard(const MatchBoard&) = delete;
    MatchBoard& operator=(const MatchBoard&) = delete;

    // Starts announcing through `announcements` and listening on `remote` (both on
    // kMatchesTopic, intent state); `remote` must have been made with handler().
    void start(std::unique_ptr<Writer> announcements, std::unique_ptr<Reader> remote);
    SampleHandler handler();

    // A local endpoint, before its DDS entity exists (a listener may fire while the entity
    // is still being created). set_guid once it is known.
    std::shared_ptr<Local> add(MatchedNow matched_now);
    void set_guid(const std::shared_ptr<Local>& local, const std::string& guid);
    // From a listener: the endpoint's matches changed. Never blocks on DDS.
    void changed(const std::shared_ptr<Local>& local);
    // Before the endpoint's DDS entity is deleted: no more calls of its MatchedNow, and its
    // announcement is disposed.
    void remove(const std::shared_ptr<Local>& local);

    // True once at least `count` of the endpoint's matched peers have announced it.
    bool wait_confirmed(const std::shared_ptr<Local>& local, std::size_t count, Timeout timeout);

private:
    std::size_t confirmed_locked(const Local& local) const;
    void run();
    void announce(const std::string& guid, const std::vector<std::string>& matched);

    std::unique_ptr<Writer> announcements_;
    std::unique_ptr<Reader> remote_reader_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::map<std::string, std::set<std::string>> announced_;  // endpoint -> its peers, guarded by mutex_
    std::vector<std::shared_ptr<Local>> dirty_;                // guarded by mutex_
    bool stopping_ = false;                                    // guarded by mutex_
    std::thread announcer_;
};

// A started board for a backend's core: its announcement writer and reader are the
// backend's own classes (made as (core, topic, intent, ops[, handler], board = false)),
// holding the core without owning it, since the core owns the board.
template <class WriterT, class ReaderT, class CoreT>
std::unique_ptr<MatchBoard> make_match_board(CoreT* core)
{
    const std::shared_ptr<CoreT> self(std::shared_ptr<CoreT>(), core);
    auto board = std::make_unique<MatchBoard>();
    auto announcements = std::make_unique<WriterT>(self, kMatchesTopic, Intent::kState, endpoint_matches_ops(), false);
    auto remote = std::make_unique<ReaderT>(self, kMatchesTopic, Intent::kState, endpoint_matches_ops(), board->handler(),
                                            false);
    board->start(std::move(announcements), std::move(remote));
    return board;
}

}  // namespace pbi::bus::detail
