// pbi-user: a simulated person who performs a scenario (deploy/scenarios/*.yaml) with both
// gloves and a voice, watching the robot to know when to act (common/user's Person).
//
// Writes pbi/glove (GloveSample, 60 Hz per hand) and pbi/audio (AudioChunk, 16 kHz mono,
// room noise between utterances; pbi-speech with `input: topic` decodes it).
// Writes pbi/sim/obstacle for `place box` / `remove box` (what the person puts in the room).
// Reads pbi/robot/state, pbi/task/status and pbi/intention/suggestion for `wait until`
// (of the config's robot_id, or of the robot a `wait on ROBOT until` names).
// Before the first sample: every utterance is rendered (flite), then the person waits up to
// listen_timeout for a reader of pbi/glove and of pbi/audio.
// On stdout: `STEP n text` as each step starts, `DONE` at the scenario's end.
//
// The person runs on the thread that calls run(), in real time (Person paces itself and
// sleeps on the shutdown signal); the middleware's threads only note what they see
// (Sightings), which the person reads when a `wait until` asks.
#pragma once

#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "user_service/config.hpp"

namespace pbi::user_service {

// run()'s exit codes, those of pbi-user.
inline constexpr int kDone = 0;       // the scenario's end (or a signal)
inline constexpr int kTimedOut = 1;   // a `wait until`, or the wait for listeners, timed out

class UserService {
public:
    // `participant` is borrowed and must outlive the service. With `stay` the person rests
    // on after the scenario (hands still, room noise) until a signal.
    UserService(const UserConfig& config, bus::Participant& participant, bool stay);

    // Renders the utterances, waits for listeners, performs the steps. Returns kDone at the
    // end (after `DONE`) or at SIGINT/SIGTERM, kTimedOut with one line on stderr naming
    // the wait. Throws app::ConfigError when an utterance cannot be rendered (flite or sox
    // missing, an unknown voice: exit 2).
    int run(app::ShutdownSignal& stop);

private:
    const UserConfig config_;
    bus::Participant& participant_;
    const bool stay_;
};

}  // namespace pbi::user_service
