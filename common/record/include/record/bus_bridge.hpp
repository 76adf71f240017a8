// The bus side of recording and replay: readers that hand every sample's CDR bytes to a
// Recorder, and a ReplaySink that writes recorded bytes back onto the bus. The bytes on
// the wire and in the file are the same (encapsulation header + XCDR1 of the @final
// types), so a replay is byte-exact; samples keep their own `stamp` fields, the time the
// original writer put in them.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.hpp"
#include "record/recorder.hpp"
#include "record/replayer.hpp"

namespace pbi::record {

struct BusTopic {
    std::string name;
    bus::Intent intent;
    const bus::TypeOps* ops;
    // msg::map_times for this topic's type: every TimeNs field t of `sample` becomes f(t).
    void (*map_times)(void* sample, const std::function<int64_t(int64_t)>& f);
};

// The DDS key of a sample of `topic`'s type, as bytes ("" for a topic without a key).
std::string key_of(const BusTopic& topic, const void* sample);
// The DDS key of a recorded message of a PBI topic, as bytes ("" for a topic without a
// key, an unknown topic or bytes that do not decode): which instance a state belongs to.
std::string state_key_of(const std::string& topic, const Message& message);

// Every PBI topic (bus::for_each_topic).
const std::vector<BusTopic>& bus_topics();
const BusTopic* find_bus_topic(const std::string& name);

// Subscribes to `topics` and pushes every sample into `recorder` from the middleware
// callback (encode + enqueue, nothing else). Borrows both; destroy it before
// recorder.stop() so that no callback runs during the stop.
class BusRecorder {
public:
    BusRecorder(bus::Participant& participant, Recorder& recorder, const std::vector<const BusTopic*>& topics);
    ~BusRecorder();
    BusRecorder(const BusRecorder&) = delete;
    BusRecorder& operator=(const BusRecorder&) = delete;
    // How many topics are subscribed.
    std::size_t readers() const { return readers_.size(); }

private:
    std::vector<std::unique_ptr<bus::detail::Reader>> readers_;
};

// Writes replayed messages onto the bus. prepare() refuses channels whose topic is not a
// PBI topic, whose schema name is not that topic's type, or whose encoding is not cdr.
class BusReplaySink final : public ReplaySink {
public:
    // Borrows the participant. Before the first message of a channel, waits up to
    // `match_wait` for a reader to match its writer.
    BusReplaySink(bus::Participant& participant, bus::Timeout match_wait);
    ~BusReplaySink() override;
    Status prepare(const Channel& channel, const Schema& schema) override;
    Status publish(const Channel& channel, const Message& message) override;
    // Gives every writer's readers the same deadline to match on both sides (a clean-clone
    // CI run once lost a whole --fast replay to a reader that had not matched its writer
    // yet); publishing goes on after it anyway (a recorder may join later).
    void ready() override;
    std::string state_key(const Channel& channel, const Message& message) override;
    // Waits for reliable writers' acknowledgements (before exiting); false at the timeout.
    bool wait_for_acknowledgments(bus::Timeout timeout);
    // Moves every time stamp in the samples (TimeNs fields) to the replay's clock: the
    // first message's log time becomes the wall time it is published at, later times
    // follow at `rate` (0: as fast as possible, times keep their recorded spacing). For
    // services that refuse stale samples or measure time from them. Call before run().
    void restamp(double rate);
    // After the first restamped message: its log time and the wall time it went out at.
    std::optional<std::pair<int64_t, int64_t>> restamp_origin() const
    {
        if (first_wall_ns_ == 0) return std::nullopt;
        return std::pair{first_log_ns_, first_wall_ns_};
    }

private:
    struct Out;
    bus::Participant& participant_;
    const bus::Timeout match_wait_;
    std::map<uint16_t, std::unique_ptr<Out>> out_;
    bool waited_ = false;
    std::optional<double> restamp_rate_;
    int64_t first_log_ns_ = 0;   // restamp: the first message's log time ...
    int64_t first_wall_ns_ = 0;  // ... and the wall time it was published at
};

}  // namespace pbi::record
