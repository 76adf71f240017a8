// pbi-gesture's logic, without DDS: glove samples in, gesture events out.
//
// Reads pbi/glove (GloveSample). Writes pbi/gesture (GestureEvent): one event per spotted
// gesture, with the parameters of gesture/spotter.hpp; two hands pointing together give one
// PT2 event whose "corners" are the area's corners. Before the first sample it has loaded
// and checked its models (and the user's transform, if configured) and publishes nothing.
// Samples that fail hand::SampleValidator (NaN, angles out of range, stale or repeated
// stamps) are dropped with a counted warning. Not thread-safe: one thread calls it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "gesture/online.hpp"
#include "gesture/spotter.hpp"
#include "gesture_service/config.hpp"
#include "hand/sample.hpp"
#include "hmm/model.hpp"

namespace pbi::gesture_service {

class GestureCore {
public:
    // Loads and checks the models; throws app::ConfigError naming the file and the problem.
    static std::unique_ptr<GestureCore> create(const GestureConfig& config);

    // One sample as received at `now_ns`; returns the events to publish.
    std::vector<msg::GestureEvent> on_sample(const msg::GloveSample& sample, std::int64_t now_ns);
    // Nothing arrived for a while: finishes the hands that have been quiet for idle_timeout.
    std::vector<msg::GestureEvent> on_idle(std::int64_t now_ns);

    struct Counters {
        long samples = 0, dropped = 0, other_users = 0, events = 0;
        long idle = 0;        // on_idle calls
        int model_swaps = 0;  // adapted models taken into use (adapt_online)
    };
    const Counters& counters() const { return counters_; }
    const hand::SampleValidator::Counters& validation() const { return validator_.counters(); }

private:
    GestureCore(const GestureConfig& config, std::unique_ptr<hmm::ModelSet> models);
    std::vector<msg::GestureEvent> publishable(std::vector<gesture::SpottedGesture> gestures);

    const GestureConfig config_;
    std::unique_ptr<hmm::ModelSet> models_;  // the spotter borrows it (and online_ as its base)
    std::unique_ptr<gesture::GestureSpotter> spotter_;
    std::unique_ptr<gesture::OnlineAdaptation> online_;  // adapt_online only
    std::shared_ptr<const hmm::ModelSet> latest_;      // newest adapted models
    std::shared_ptr<const hmm::ModelSet> in_use_[2];   // what each hand's spotter borrows now
    hand::SampleValidator validator_;
    Counters counters_;
};

}  // namespace pbi::gesture_service
