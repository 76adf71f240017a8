#include "glove_service/streamer.hpp"

#include <spdlog/spdlog.h>

namespace pbi::glove_service {

GloveStreamer::GloveStreamer(glove::GloveSource& source, Sink sink, Now now, double max_age)
    : source_(source), sink_(std::move(sink)), now_(std::move(now)),
      validator_(hand::SampleValidator::Options{.max_age_ns = static_cast<std::int64_t>(max_age * 1e9)})
{
}

std::chrono::nanoseconds GloveStreamer::tick()
{
    if (!start_) start_ = now_();
    while (!ended()) {
        if (!pending_) {
            auto next = source_.next();
            if (!next) {
                end_ = next.error().message();
                break;
            }
            if (!next->has_value()) {
                end_ = "end";
                break;
            }
            pending_ = std::move(**next);
        }
        if (pending_->offset_ns >= 0) {
            const std::int64_t due = *start_ + pending_->offset_ns;
            if (const std::int64_t left = due - now_(); left > 0) return std::chrono::nanoseconds(left);
            pending_->sample.stamp_ns = due;
        } else {
            pending_->sample.stamp_ns = now_();  // a device: stamped when read
        }
        hand_on(pending_->sample);
        pending_.reset();
    }
    return std::chrono::nanoseconds(0);
}

void GloveStreamer::hand_on(hand::HandSample& sample)
{
    if (const std::string why = validator_.check(sample, now_()); !why.empty()) {
        const long n = ++counters_.dropped;
        if (n <= 3 || n % 100 == 0) {
            spdlog::warn("dropped a glove sample ({} so far: {} not finite, {} out of range, {} stale): {}", n,
                         validator_.counters().non_finite, validator_.counters().out_of_range,
                         validator_.counters().stale, why);
        }
        return;
    }
    if (const std::string err = sink_(sample); !err.empty()) {
        if (++counters_.failed_writes <= 3) spdlog::warn("could not publish a glove sample: {}", err);
        return;
    }
    ++counters_.published;
}

}  // namespace pbi::glove_service
