#include "glove/source.hpp"

namespace pbi::glove {

namespace {
constexpr std::int64_t kPeriodNs = 16'666'667;
}

ScriptSource::ScriptSource(hand::UserProfile user, std::vector<hand::ScriptStep> steps, hand::SimulatedWorld world,
                           std::uint64_t seed, bool repeat)
    : user_(std::move(user)), steps_(std::move(steps)), world_(world), seed_(seed), repeat_(repeat)
{
    run_ = hand::perform_script(user_, steps_, world_, seed_);
}

std::string ScriptSource::describe() const
{
    return "simulated user " + user_.id + ", " + std::to_string(steps_.size()) + " script steps" +
           (repeat_ ? ", repeated" : "");
}

base::Expected<std::optional<TimedSample>> ScriptSource::next()
{
    if (frame_ >= run_.frames()) {
        if (!repeat_) return std::optional<TimedSample>();
        run_ = hand::perform_script(user_, steps_, world_, ++seed_);
        frame_ = 0;
    }
    TimedSample t;
    const auto& reading = run_.readings[static_cast<size_t>(hand_)][static_cast<size_t>(frame_)];
    t.sample.side = hand_ == 0 ? hand::Side::kLeft : hand::Side::kRight;
    t.sample.user_id = user_.id;
    t.sample.seq = seq_[hand_]++;
    t.sample.angles = reading.angles;
    t.sample.wrist = reading.wrist;
    t.offset_ns = total_ * kPeriodNs;
    if (++hand_ == 2) {
        hand_ = 0;
        ++frame_;
        ++total_;
    }
    return std::optional<TimedSample>(std::move(t));
}

base::Expected<std::unique_ptr<RecordingSource>> RecordingSource::open(const std::string& path, bool repeat)
{
    auto r = RecordingReader::open(path);
    if (!r) return r.error();
    return std::unique_ptr<RecordingSource>(new RecordingSource(path, std::move(*r), repeat));
}

base::Expected<std::optional<TimedSample>> RecordingSource::next()
{
    auto s = reader_.next();
    if (!s) return s.error();
    if (!s->has_value()) {
        if (!repeat_ || count_ == 0) return std::optional<TimedSample>();
        reader_.rewind();
        base_ = last_offset_ + kPeriodNs;
        first_stamp_ = -1;
        s = reader_.next();
        if (!s) return s.error();
        if (!s->has_value()) return std::optional<TimedSample>();
    }
    ++count_;
    TimedSample t;
    t.sample = std::move(**s);
    if (first_stamp_ < 0) first_stamp_ = t.sample.stamp_ns;
    t.offset_ns = base_ + std::max<std::int64_t>(0, t.sample.stamp_ns - first_stamp_);
    last_offset_ = t.offset_ns;
    return std::optional<TimedSample>(std::move(t));
}

}  // namespace pbi::glove
