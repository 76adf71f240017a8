#include "bus/matches.hpp"

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include <bus_idl/bus.h>

#include "match_board.hpp"

namespace pbi::bus {

const char* to_string(Matched m)
{
    switch (m) {
    case Matched::kNeither: return "neither";
    case Matched::kWriterOnly: return "writer-only";
    case Matched::kReaderOnly: return "reader-only";
    case Matched::kBoth: return "both";
    case Matched::kUnannounced: return "unannounced";
    }
    return "?";
}

using Announced = std::map<std::string, std::set<std::string>>;  // endpoint guid -> its matched peers

struct MatchWatch::State {
    mutable std::mutex m;
    mutable std::condition_variable cv;
    Announced announced;  // guarded by m
};

MatchWatch::MatchWatch(Participant& participant)
    : participant_(participant), state_(std::make_shared<State>()),
      announcements_(participant.reader(detail::kMatchesTopic, Intent::kState, detail::endpoint_matches_ops(),
                                        [s = state_](const void* sample, const SampleInfo& info) {
                                            const auto& a = *static_cast<const EndpointMatches*>(sample);
                                            std::lock_guard lock(s->m);
                                            if (info.valid_data) {
                                                s->announced[a.endpoint()] = {a.matched().begin(), a.matched().end()};
                                            } else {
                                                s->announced.erase(a.endpoint());
                                            }
                                            s->cv.notify_all();
                                        }))
{
}

MatchWatch::~MatchWatch() = default;

namespace {
std::vector<EndpointPair> pair_up(const std::vector<EndpointInfo>& endpoints, const Announced& announced)
{
    auto lists = [&](const std::string& endpoint, const std::string& peer) {
        const auto it = announced.find(endpoint);
        return it != announced.end() && it->second.contains(peer);
    };
    std::vector<EndpointPair> out;
    for (const auto& w : endpoints) {
        if (w.kind != EndpointInfo::Kind::kPublisher || w.topic == detail::kMatchesTopic) continue;
        for (const auto& r : endpoints) {
            if (r.kind != EndpointInfo::Kind::kSubscriber || r.topic != w.topic || r.partition != w.partition) continue;
            const bool by_writer = lists(w.guid, r.guid), by_reader = lists(r.guid, w.guid);
            Matched m = Matched::kUnannounced;
            if (by_writer && by_reader) {
                m = Matched::kBoth;
            } else if (by_writer) {
                m = Matched::kWriterOnly;
            } else if (by_reader) {
                m = Matched::kReaderOnly;
            } else if (announced.contains(w.guid) || announced.contains(r.guid)) {
                m = Matched::kNeither;
            }
            out.push_back({w, r, m});
        }
    }
    std::sort(out.begin(), out.end(), [](const EndpointPair& a, const EndpointPair& b) {
        return std::tie(a.writer.topic, a.writer.participant, a.reader.participant) <
               std::tie(b.writer.topic, b.writer.participant, b.reader.participant);
    });
    return out;
}
}  // namespace

std::vector<EndpointPair> MatchWatch::pairs() const
{
    const auto endpoints = participant_.endpoints();
    std::lock_guard lock(state_->m);
    return pair_up(endpoints, state_->announced);
}

bool MatchWatch::wait_for_pair(const std::string& topic, const std::string& writer, const std::string& reader,
                               Timeout timeout) const
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    auto found = [&](const std::vector<EndpointPair>& pairs) {
        return std::any_of(pairs.begin(), pairs.end(), [&](const EndpointPair& p) {
            return p.matched == Matched::kBoth && p.writer.topic == topic && p.writer.participant.rfind(writer, 0) == 0 &&
                   p.reader.participant.rfind(reader, 0) == 0;
        });
    };
    for (;;) {
        if (found(pairs())) return true;
        if (std::chrono::steady_clock::now() >= deadline) return false;
        // Woken by an announcement; discovery's own changes are looked at every 50 ms.
        std::unique_lock lock(state_->m);
        state_->cv.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
    }
}

}  // namespace pbi::bus
