#include "glove_service/service.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>

#include <spdlog/spdlog.h>

#include "app/service_loop.hpp"
#include "hand/msg.hpp"

namespace pbi::glove_service {

namespace {

std::int64_t wall_clock_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

}  // namespace

GloveService::GloveService(const GloveConfig& config, const app::ConfigFile& file, bus::Participant& participant,
                           StartWhen start, GloveStreamer::Now now)
    : config_(config), start_(start), now_(now ? std::move(now) : wall_clock_ns), source_(make_source(config, file)),
      pub_(participant.publisher(bus::topics::kGlove))
{
    spdlog::info("source: {}", source_->describe());
}

int GloveService::run(app::ShutdownSignal& stop)
{
    if (start_.readers > 0 &&
        !pub_.wait_for_matched(start_.readers,
                               std::chrono::duration_cast<bus::Timeout>(std::chrono::duration<double>(start_.timeout)))) {
        std::cerr << "pbi-glove: no " << start_.readers << " reader(s) of pbi/glove within " << start_.timeout << " s\n";
        return 1;
    }
    GloveStreamer streamer(
        *source_,
        [this](const hand::HandSample& s) {
            const bus::Status st = pub_.write(hand::to_msg(s));
            return st ? std::string() : st.error().message();
        },
        now_, config_.max_age);
    std::printf("publishing\n");
    std::fflush(stdout);
    app::ServiceLoop loop(stop);
    const int sig = loop.run([&] {
        const auto wait = streamer.tick();
        if (streamer.ended()) loop.finish();
        return wait;
    });
    const std::string why = sig != 0 ? "stopped" : streamer.end();
    const auto& c = streamer.counters();
    spdlog::info("stopped ({}): {} samples published, {} dropped", why, c.published, c.dropped);
    std::printf("done %ld samples\n", c.published);
    std::fflush(stdout);
    if (why != "end" && why != "stopped") {
        std::cerr << "pbi-glove: " << why << "\n";
        return 1;
    }
    // Let reliable-less readers see the last samples before the participant goes.
    if (why == "end") (void)stop.wait_for(std::chrono::milliseconds(200));
    return 0;
}

}  // namespace pbi::glove_service
