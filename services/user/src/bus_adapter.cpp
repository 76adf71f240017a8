#include "user_service/bus_adapter.hpp"

#include <utility>

namespace pbi::user_service {

void Sightings::note(const msg::RobotState& s)
{
    std::lock_guard lock(mutex_);
    user::Observation& o = seen_[s.robot_id()];
    o.robot_known = true;
    o.x = s.pose().x();
    o.y = s.pose().y();
    if (s.bumper() && !o.bumper) {
        ++o.bumps;
    }
    o.bumper = s.bumper();
    o.vacuum_on = s.vacuum_on();
}

void Sightings::note(const msg::ArbitrationStatus& s)
{
    std::lock_guard lock(mutex_);
    user::Observation& o = seen_[s.robot_id()];
    o.arbiter_known = true;
    o.task_running = !s.running().empty();
    o.running_program = s.running().empty() ? std::string() : s.running()[0].program_name();
}

void Sightings::note(const msg::Suggestion& s)
{
    std::lock_guard lock(mutex_);
    ++seen_[s.robot_id()].suggestions;
}

user::Observation Sightings::of(const std::string& robot_id) const
{
    std::lock_guard lock(mutex_);
    const auto it = seen_.find(robot_id);
    return it == seen_.end() ? user::Observation() : it->second;
}

msg::AudioChunk MicrophoneChunks::next(const std::vector<int16_t>& samples, int64_t now_ns)
{
    msg::AudioChunk c;
    c.source_id(source_id_);
    if (time_ns_ == 0) {
        time_ns_ = now_ns;
    }
    c.stamp(time_ns_);
    time_ns_ += static_cast<int64_t>(samples.size()) * 1'000'000'000 / 16000;
    c.seq(seq_++);
    c.sample_rate_hz(16000);
    c.channels(1);
    c.samples(samples);
    return c;
}

msg::SimObstacle to_obstacle(const user::ScenarioStep& step, int64_t stamp_ns)
{
    msg::SimObstacle o;
    o.obstacle_id(step.obstacle_id);
    o.stamp(stamp_ns);
    o.present(step.present);
    o.x_min(step.box[0]);
    o.y_min(step.box[1]);
    o.x_max(step.box[2]);
    o.y_max(step.box[3]);
    return o;
}

std::vector<user::ScenarioStep> rest_until_signal()
{
    // A wait for a program nobody can name, with a timeout of 31 years.
    std::vector<user::ScenarioStep> rest(1);
    rest[0].kind = user::ScenarioStep::Kind::kWait;
    rest[0].condition.kind = user::Condition::Kind::kRunning;
    rest[0].condition.program = "\x01never";
    rest[0].condition.timeout = 1e9;
    rest[0].text = "rest";
    return rest;
}

}  // namespace pbi::user_service
