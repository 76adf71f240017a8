// pbi-glove's logic, without DDS: the loop that paces the source's samples, checks them
// and hands them to a sink (the service's publisher).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "glove/source.hpp"
#include "hand/sample.hpp"

namespace pbi::glove_service {

// Paces the source's samples (TimedSample::offset_ns after the start), stamps them with
// `now`, drops bad ones (hand::SampleValidator) with a counted warning, and passes the rest
// to `sink`.
class GloveStreamer {
public:
    using Sink = std::function<std::string(const hand::HandSample&)>;  // error text, empty on success
    using Now = std::function<std::int64_t()>;                        // ns since the Unix epoch
    // Waits up to the given time; false when the streamer must stop (a signal).
    using Wait = std::function<bool(std::chrono::nanoseconds)>;

    GloveStreamer(glove::GloveSource& source, Sink sink, Now now, Wait wait, double max_age);
    // Until the source ends, fails, or `wait` says stop. Returns why it stopped: "end",
    // "stopped", or the source's error.
    std::string run();

    struct Counters {
        long published = 0, dropped = 0, failed_writes = 0;
    };
    const Counters& counters() const { return counters_; }
    const hand::SampleValidator::Counters& dropped() const { return validator_.counters(); }

private:
    glove::GloveSource& source_;  // borrowed, outlives the streamer
    Sink sink_;
    Now now_;
    Wait wait_;
    hand::SampleValidator validator_;
    Counters counters_;
};

}  // namespace pbi::glove_service
