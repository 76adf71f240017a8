#include "glove_service/streamer.hpp"

#include <spdlog/spdlog.h>

namespace pbi::glove_service {

GloveStreamer::GloveStreamer(glove::GloveSource& source, Sink sink, Now now, Wait wait, double max_age)
    : source_(source), sink_(std::move(sink)), now_(std::move(now)), wait_(std::move(wait)),
      validator_(hand::SampleValidator::Options{.max_age_ns = static_cast<std::int64_t>(max_age * 1e9)})
{
}

std::string GloveStreamer::run()
{
    const std::int64_t start = now_();
    for (;;) {
        auto next = source_.next();
        if (!next) return next.error().message();
        if (!next->has_value()) return "end";
        glove::TimedSample t = std::move(**next);
        if (t.offset_ns >= 0) {
            const std::int64_t due = start + t.offset_ns;
            const std::int64_t left = due - now_();
            if (left > 0 && !wait_(std::chrono::nanoseconds(left))) return "stopped";
            t.sample.stamp_ns = due;
        } else {
            t.sample.stamp_ns = now_();  // a device: stamped when read
        }
        const std::string why = validator_.check(t.sample, now_());
        if (!why.empty()) {
            const long n = ++counters_.dropped;
            if (n <= 3 || n % 100 == 0) {
                spdlog::warn("dropped a glove sample ({} so far: {} not finite, {} out of range, {} stale): {}", n,
                             validator_.counters().non_finite, validator_.counters().out_of_range,
                             validator_.counters().stale, why);
            }
            continue;
        }
        if (const std::string err = sink_(t.sample); !err.empty()) {
            if (++counters_.failed_writes <= 3) spdlog::warn("could not publish a glove sample: {}", err);
            continue;
        }
        ++counters_.published;
    }
}

}  // namespace pbi::glove_service
