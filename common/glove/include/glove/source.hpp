// Where glove samples come from, behind one interface: a simulated user following a
// script, a recording, or (serial.hpp) a device on a serial line. pbi-glove paces and
// publishes whatever the source yields.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/status.hpp"
#include "glove/recording.hpp"
#include "hand/sample.hpp"
#include "hand/script.hpp"

namespace pbi::glove {

struct TimedSample {
    hand::HandSample sample;
    // When the sample is due, ns after the source started; -1: now (a device that has just
    // been read). The publisher stamps paced samples with the time it sends them.
    std::int64_t offset_ns = -1;
};

class GloveSource {
public:
    virtual ~GloveSource() = default;
    // The next sample, nullopt at the end of the source, or an error (a bad recording line,
    // a device that went away): the publisher logs it and stops.
    virtual base::Expected<std::optional<TimedSample>> next() = 0;
    virtual std::string describe() const = 0;
};

// A simulated user performing a script at 60 Hz, both hands (left then right per frame);
// with `repeat` the script starts over (performed anew with the next seed) forever.
class ScriptSource : public GloveSource {
public:
    ScriptSource(hand::UserProfile user, std::vector<hand::ScriptStep> steps, hand::SimulatedWorld world,
                 std::uint64_t seed, bool repeat);
    base::Expected<std::optional<TimedSample>> next() override;
    std::string describe() const override;
    const hand::ScriptRun& run() const { return run_; }

private:
    const hand::UserProfile user_;
    const std::vector<hand::ScriptStep> steps_;
    const hand::SimulatedWorld world_;
    std::uint64_t seed_;
    const bool repeat_;
    hand::ScriptRun run_;
    long frame_ = 0;     // within run_
    long total_ = 0;     // frames since the start, over repetitions
    int hand_ = 0;       // 0 left, 1 right, next
    std::uint32_t seq_[2] = {0, 0};
};

// A recording (recording.hpp's format), replayed with its original spacing; with `repeat`
// it starts over.
class RecordingSource : public GloveSource {
public:
    static base::Expected<std::unique_ptr<RecordingSource>> open(const std::string& path, bool repeat);
    base::Expected<std::optional<TimedSample>> next() override;
    std::string describe() const override { return "recording " + path_; }

private:
    RecordingSource(std::string path, RecordingReader reader, bool repeat)
        : path_(std::move(path)), reader_(std::move(reader)), repeat_(repeat) {}
    std::string path_;
    RecordingReader reader_;
    const bool repeat_;
    std::int64_t first_stamp_ = -1, last_offset_ = 0, base_ = 0;
    long count_ = 0;
};

}  // namespace pbi::glove
