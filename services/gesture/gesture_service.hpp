// pbi-gesture's logic, without DDS.
//
// Reads pbi/glove (GloveSample). Writes pbi/gesture (GestureEvent): one event per spotted
// gesture, with the parameters of hand/spotter.hpp; two hands pointing together give one
// PT2 event whose "corners" are the area's corners. Before the first sample it has loaded
// and checked its models (and the user's transform, if configured) and publishes nothing.
// Samples that fail hand::SampleValidator (NaN, angles out of range, stale or repeated
// stamps) are dropped with a counted warning.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "app/config.hpp"
#include "hand/online.hpp"
#include "hand/sample.hpp"
#include "hand/spotter.hpp"
#include "hmm/model.hpp"

namespace pbi::gesture {

struct GestureConfig {
    std::string models = "deploy/models/gesture.hmm";  // pbi-gesture train's output
    std::string transform;        // optional: a user's adaptation (pbi-gesture adapt / pbi model adapt)
    std::string user_id;          // only this user's samples ("" every user)
    double beam = 300;            // hand::SpotterOptions, log units
    double penalty = -10;         // word insertion penalty, log
    int max_delay = 120;          // frames (decision_margin <= 0 only)
    double decision_margin = 5;   // log units; <= 0: common/hmm's recogniser decides (slower, see hand/decoder.hpp)
    double pair_window = 0.5;     // s: how long one hand's pointing or fist waits for the other's
    double max_gap = 0.25;        // s: a longer gap between a hand's sample stamps restarts its recogniser
    double idle_timeout = 1.0;    // s: a hand that sent nothing this long is finished (its last gesture reported)
    double max_age = 0.5;         // s: samples older than this on arrival are dropped
    bool adapt_online = false;    // unsupervised adaptation while running (hand/online.hpp)
    double adapt_chunk = 30;      // s of one hand's motion per adaptation step
    std::string log_level = "info";

    // Throws app::ConfigError (file:line:key) on a bad value or unknown key.
    static GestureConfig load(app::ConfigFile& file);
    hand::SpotterOptions spotter_options() const;
};

// The entry gate's check of a finite sample (issue 15; main.cpp refuses non-finite ones
// first, and counts both through app::Refusals): values no glove or tracker can send,
// whatever the user did. The field and value of the first one, or nothing:
//   hand not HAND_LEFT or HAND_RIGHT, a joint angle beyond +-kMaxJointAngle rad (a full
//   turn; hand::SampleValidator then checks each joint's own range), a wrist coordinate
//   beyond +-kMaxWristCoordinate m (10 km: a 1e300 pose), a quaternion component beyond
//   +-kMaxQuaternion (the validator checks its length).
inline constexpr double kMaxJointAngle = 6.283185307179586;
inline constexpr double kMaxWristCoordinate = 1e4;
inline constexpr double kMaxQuaternion = 10;
std::optional<std::string> absurd(const msg::GloveSample& sample);

class GestureService {
public:
    // Loads and checks the models; throws app::ConfigError naming the file and the problem.
    static std::unique_ptr<GestureService> create(const GestureConfig& config);

    // One sample as received at `now_ns`; returns the events to publish.
    std::vector<msg::GestureEvent> on_sample(const msg::GloveSample& sample, std::int64_t now_ns);
    // Nothing arrived for a while.
    std::vector<msg::GestureEvent> on_idle(std::int64_t now_ns);

    struct Counters {
        long samples = 0, dropped = 0, other_users = 0, events = 0;
        int model_swaps = 0;  // adapted models taken into use (adapt_online)
    };
    const Counters& counters() const { return counters_; }
    const hand::SampleValidator::Counters& validation() const { return validator_.counters(); }

private:
    GestureService(const GestureConfig& config, std::unique_ptr<hmm::ModelSet> models);
    std::vector<msg::GestureEvent> publishable(std::vector<hand::SpottedGesture> gestures);

    const GestureConfig config_;
    std::unique_ptr<hmm::ModelSet> models_;  // the spotter borrows it (and online_ as its base)
    std::unique_ptr<hand::GestureSpotter> spotter_;
    std::unique_ptr<hand::OnlineAdaptation> online_;   // adapt_online only
    std::shared_ptr<const hmm::ModelSet> latest_;      // newest adapted models
    std::shared_ptr<const hmm::ModelSet> in_use_[2];   // what each hand's spotter borrows now
    hand::SampleValidator validator_;
    Counters counters_;
};

}  // namespace pbi::gesture
