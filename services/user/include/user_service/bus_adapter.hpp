// pbi-user's side of the bus, without the middleware: what the person sees of each robot,
// gathered from the topics pbi-user reads, and the messages of what the person does.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "user/scenario.hpp"

namespace pbi::user_service {

// What the person has seen of each robot (by robot_id), for `wait until`. Thread-safe: the
// middleware's threads note() while the person asks of().
class Sightings {
public:
    // pbi/robot/state: position, vacuum, bumper (a contact counted when it begins).
    void note(const msg::RobotState& s);
    // pbi/task/status: the arbiter knows the robot; whether and which program runs.
    void note(const msg::ArbitrationStatus& s);
    // pbi/intention/suggestion: one more suggestion for the robot.
    void note(const msg::Suggestion& s);
    // What was seen of `robot_id` so far (nothing known: all defaults).
    user::Observation of(const std::string& robot_id) const;

private:
    mutable std::mutex mutex_;
    std::map<std::string, user::Observation> seen_;  // guarded by mutex_
};

// The person's microphone on pbi/audio: 16 kHz mono chunks, numbered from 0; the first is
// stamped `now_ns`, each next one where the previous ended (the samples are continuous).
class MicrophoneChunks {
public:
    explicit MicrophoneChunks(std::string source_id) : source_id_(std::move(source_id)) {}
    msg::AudioChunk next(const std::vector<int16_t>& samples, int64_t now_ns);

private:
    const std::string source_id_;
    uint32_t seq_ = 0;
    int64_t time_ns_ = 0;  // the stamp of the next chunk; 0 before the first
};

// `place box` / `remove box` for the simulated room (pbi/sim/obstacle).
msg::SimObstacle to_obstacle(const user::ScenarioStep& step, int64_t stamp_ns);

// What the person does after the scenario with --stay: rest (hands still, room noise on the
// microphone) until a signal.
std::vector<user::ScenarioStep> rest_until_signal();

}  // namespace pbi::user_service
