// pbi-glove as a service: the configured source (config.hpp), paced and checked by the
// streamer (streamer.hpp), onto the bus.
//
//   reads   nothing
//   writes  pbi/glove   GloveSample (key hand): 60 Hz per hand
// Before the first sample: a simulated source has already calibrated its glove (hand flat)
// and performed its script; a recording has been opened; a serial device has been opened.
#pragma once

#include <cstddef>
#include <memory>

#include "app/config.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "glove_service/config.hpp"
#include "glove_service/streamer.hpp"

namespace pbi::glove_service {

// When to start publishing (pbi-glove --wait-readers, --wait-timeout).
struct StartWhen {
    std::size_t readers = 0;  // once this many readers of pbi/glove are matched (0: at once)
    double timeout = 30;      // s to wait for them
};

class GloveService {
public:
    // Builds the source (make_source: app::ConfigError naming the key of `file`) and the
    // publisher on `participant`, which must outlive the service.
    GloveService(const GloveConfig& config, const app::ConfigFile& file, bus::Participant& participant,
                 StartWhen start = {}, GloveStreamer::Now now = nullptr);

    // Waits for the readers (too few in time: 1, with the reason on stderr), prints
    // "publishing", streams until the source ends, fails or SIGINT / SIGTERM arrives, and
    // prints "done N samples". Returns 0, or 1 when the source failed (its error on stderr).
    int run(app::ShutdownSignal& stop);

private:
    const GloveConfig config_;
    const StartWhen start_;
    const GloveStreamer::Now now_;
    std::unique_ptr<glove::GloveSource> source_;
    bus::Publisher<msg::GloveSample> pub_;
};

}  // namespace pbi::glove_service
