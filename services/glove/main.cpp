// pbi-glove: publishes pbi/glove at 60 Hz per hand from a simulated user following a
// script, a recording, or a serial glove (services/glove/glove_service.hpp).
#include <chrono>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "glove_service.hpp"
#include "hand/msg.hpp"

int main(int argc, char** argv)
{
    using namespace pbi;
    app::ShutdownSignal shutdown;
    CLI::App cli("pbi-glove: glove and wrist tracker samples on pbi/glove, 60 Hz per hand");
    std::string config_path, log_level;
    std::vector<std::string> steps;
    bool once = false;
    int wait_readers = 0;
    double wait_timeout = 30;
    cli.add_option("--config", config_path, "YAML config (deploy/glove.yaml)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    cli.add_option("--step", steps, "A script step (repeatable), replacing the config's script");
    cli.add_flag("--once", once, "Play the script or recording once, then exit");
    cli.add_option("--wait-readers", wait_readers, "Start once this many readers of pbi/glove are matched")
        ->check(CLI::Range(0, 100));
    cli.add_option("--wait-timeout", wait_timeout, "Seconds to wait for them");
    CLI11_PARSE(cli, argc, argv);

    glove::GloveConfig config;
    std::unique_ptr<app::ConfigFile> file;
    std::unique_ptr<hand::GloveSource> source;
    try {
        file = config_path.empty() ? std::make_unique<app::ConfigFile>() : std::make_unique<app::ConfigFile>(config_path);
        config = glove::GloveConfig::load(*file);
        if (!steps.empty()) {
            auto parsed = hand::parse_script(steps);
            if (!parsed) throw app::ConfigError("--step: " + parsed.error().message());
            config.script = steps;
        }
        if (once) config.repeat = false;
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-glove", config.log_level);
        source = glove::make_source(config, *file);
    } catch (const std::exception& e) {
        std::cerr << "pbi-glove: " << e.what() << "\n";
        return 2;
    }
    spdlog::info("source: {}", source->describe());
    int code = 0;
    {
        bus::Participant participant(bus::BusConfig::from_env("pbi-glove"));
        auto pub = participant.publisher(bus::topics::kGlove);
        if (wait_readers > 0 &&
            !pub.wait_for_matched(static_cast<std::size_t>(wait_readers),
                                  std::chrono::duration_cast<bus::Timeout>(std::chrono::duration<double>(wait_timeout)))) {
            std::cerr << "pbi-glove: no " << wait_readers << " reader(s) of pbi/glove within " << wait_timeout << " s\n";
            return 1;
        }
        glove::GloveStreamer streamer(
            *source,
            [&](const hand::HandSample& s) {
                const bus::Status st = pub.write(hand::to_msg(s));
                return st ? std::string() : st.message;
            },
            [] {
                return std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                    .count();
            },
            [&](std::chrono::nanoseconds d) { return shutdown.wait_for(d) == 0; }, config.max_age);
        std::printf("publishing\n");
        std::fflush(stdout);
        const std::string why = streamer.run();
        const auto& c = streamer.counters();
        spdlog::info("stopped ({}): {} samples published, {} dropped", why, c.published, c.dropped);
        std::printf("done %ld samples\n", c.published);
        std::fflush(stdout);
        if (why != "end" && why != "stopped") {
            std::cerr << "pbi-glove: " << why << "\n";
            code = 1;
        }
        // Let reliable-less readers see the last samples before the participant goes.
        if (why == "end") (void)shutdown.wait_for(std::chrono::milliseconds(200));
    }
    return code;
}
