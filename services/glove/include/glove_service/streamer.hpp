// pbi-glove's logic, without DDS: the loop that paces the source's samples, checks them
// and hands them to a sink (the service's publisher).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "glove/source.hpp"
#include "hand/sample.hpp"

namespace pbi::glove_service {

// Paces the source's samples (TimedSample::offset_ns after the first tick), stamps them
// with `now`, drops bad ones (hand::SampleValidator) with a counted warning, and passes the
// rest to `sink`. Driven by the service's app::ServiceLoop: each tick hands on what is due
// and says how long until the next sample is.
class GloveStreamer {
public:
    using Sink = std::function<std::string(const hand::HandSample&)>;  // error text, empty on success
    using Now = std::function<std::int64_t()>;                        // ns since the Unix epoch

    GloveStreamer(glove::GloveSource& source, Sink sink, Now now, double max_age);
    // Hands on every sample that is due; returns the time until the next one is. Once the
    // source has ended or failed, ended() is set and end() says why: "end" or the error.
    std::chrono::nanoseconds tick();
    bool ended() const { return !end_.empty(); }
    const std::string& end() const { return end_; }

    struct Counters {
        long published = 0, dropped = 0, failed_writes = 0;
    };
    const Counters& counters() const { return counters_; }
    const hand::SampleValidator::Counters& dropped() const { return validator_.counters(); }

private:
    void hand_on(hand::HandSample& sample);

    glove::GloveSource& source_;  // borrowed, outlives the streamer
    Sink sink_;
    Now now_;
    hand::SampleValidator validator_;
    Counters counters_;
    std::optional<std::int64_t> start_;         // the first tick's time
    std::optional<glove::TimedSample> pending_;  // read, not yet due
    std::string end_;
};

}  // namespace pbi::glove_service
