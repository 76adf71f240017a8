// pbi-glove's logic, without DDS: its configuration, the source it builds from it, and the
// loop that paces, checks and hands samples to a sink.
//
// Writes pbi/glove (GloveSample, key hand): 60 Hz per hand. Reads nothing. Before the first
// sample: a simulated source has already calibrated its glove (hand flat) and performed its
// script; a recording has been opened; a serial device has been opened.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "hand/sample.hpp"
#include "hand/source.hpp"

namespace pbi::glove {

struct GloveConfig {
    std::string source = "simulated";   // simulated | recording | serial
    // simulated
    std::string user_id = "sim-user";   // GloveSample.user_id
    int user_seed = 7;                  // the simulated person (anatomy, speed, glove errors)
    bool repeat = true;                 // start the script or recording over at its end
    std::vector<std::string> script = {  // hand/script.hpp's steps
        "pause 1.0",
        "right PTI at 2.0 1.5 hold 1.0",
        "pause 1.0",
        "right WVF for 2.0",
        "pause 1.0",
        "both PTI at 1.0 0.5 and 3.0 2.0 hold 1.0",
        "pause 1.0",
        "right TNO cycles 2",
        "garbage 2.0",
        "both GPW hold 0.8",
        "pause 1.5",
    };
    // The tracker's transmitter as measured from the robot's home: x, y, z (m), yaw (rad).
    std::vector<double> transmitter = {-0.5, -1.5, 0.9, 0.0};
    // simulated: where the transmitter really is minus where it was measured (m).
    std::vector<double> transmitter_error = {0.01, -0.005, 0.0};
    // recording
    std::string recording;              // JSON lines as `pbi topic echo pbi/glove` writes them
    // serial
    std::string device;                 // e.g. /dev/ttyUSB0
    int baud = 115200;
    // every source
    double max_age = 0.5;               // s: a sample older than this when it is sent is dropped
    std::string log_level = "info";

    // Reads every key above; throws app::ConfigError (file:line:key) on a bad value or an
    // unknown key, and on a script step that does not parse.
    static GloveConfig load(app::ConfigFile& file);
};

// The configured source. Throws app::ConfigError with a one-line reason (a missing
// recording, a device that does not open).
std::unique_ptr<hand::GloveSource> make_source(const GloveConfig& config, const app::ConfigFile& file);

// Paces the source's samples (TimedSample::offset_ns after the start), stamps them with
// `now`, drops bad ones (hand::SampleValidator) with a counted warning, and passes the rest
// to `sink`.
class GloveStreamer {
public:
    using Sink = std::function<std::string(const hand::HandSample&)>;  // error text, empty on success
    using Now = std::function<std::int64_t()>;                        // ns since the Unix epoch
    // Waits up to the given time; false when the streamer must stop (a signal).
    using Wait = std::function<bool(std::chrono::nanoseconds)>;

    GloveStreamer(hand::GloveSource& source, Sink sink, Now now, Wait wait, double max_age);
    // Until the source ends, fails, or `wait` says stop. Returns why it stopped: "end",
    // "stopped", or the source's error.
    std::string run();

    struct Counters {
        long published = 0, dropped = 0, failed_writes = 0;
    };
    const Counters& counters() const { return counters_; }
    const hand::SampleValidator::Counters& dropped() const { return validator_.counters(); }

private:
    hand::GloveSource& source_;  // borrowed, outlives the streamer
    Sink sink_;
    Now now_;
    Wait wait_;
    hand::SampleValidator validator_;
    Counters counters_;
};

}  // namespace pbi::glove
