// Which writer-reader pairs on the bus have matched, and on which side, as the endpoints
// themselves announce it on pbi/bus/matches (the proof behind wait_for_matched,
// common/bus/src/match_board.hpp). For a tool or a test that must know that what one
// process writes reaches another process's reader (a volatile reader drops what was sent
// before it matched), and for `pbi topic matches`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bus/bus.hpp"

namespace pbi::bus {

enum class Matched {
    kNeither,     // discovered, neither side has announced the other
    kWriterOnly,  // the writer lists the reader, the reader not (yet) the writer
    kReaderOnly,
    kBoth,        // what the writer sends from now on reaches the reader
    kUnannounced,  // neither endpoint announces its matches: not a PBI endpoint (a ROS 2
                   // node's), or its first announcement is still on the way
};

const char* to_string(Matched m);

struct EndpointPair {
    EndpointInfo writer;
    EndpointInfo reader;
    Matched matched = Matched::kNeither;
};

class MatchWatch {
public:
    // Starts listening to the announcements; until they arrive, pairs read kNeither.
    explicit MatchWatch(Participant& participant);
    ~MatchWatch();
    MatchWatch(const MatchWatch&) = delete;
    MatchWatch& operator=(const MatchWatch&) = delete;

    // Every writer-reader pair of one topic in one partition that discovery has seen
    // (on Fast DDS this participant's own endpoints carry no participant name), by topic.
    std::vector<EndpointPair> pairs() const;
    // True once a writer of `topic` in a participant whose name begins with `writer` and a
    // reader of it in one whose name begins with `reader` have matched on both sides;
    // false at the timeout.
    bool wait_for_pair(const std::string& topic, const std::string& writer, const std::string& reader,
                       Timeout timeout) const;

private:
    struct State;
    Participant& participant_;
    std::shared_ptr<State> state_;
    std::unique_ptr<detail::Reader> announcements_;  // last: its handler uses state_
};

}  // namespace pbi::bus
