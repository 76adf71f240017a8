// pbi-speech: spoken commands (thesis 4.3) to SpeechEvents on pbi/speech. What it reads
// and writes: include/speech_service/service.hpp; its sources: audio_source.hpp.
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "speech_service/config.hpp"
#include "speech_service/service.hpp"

using namespace pbi;

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-speech: spoken commands to SpeechEvents on pbi/speech (PocketSphinx, JSGF grammar)"};
    std::string config_path;
    speech_service::SpeechFlags flags;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/speech.yaml)");
    cli.add_option("--input", flags.input,
                   "audio: a WAV/raw file, '-' for stdin, 'topic' for pbi/audio, 'pulse[:DEVICE]' for a PulseAudio "
                   "microphone, or 'alsa[:DEVICE]' for an ALSA one (overrides config)");
    cli.add_option("--rate", flags.raw_rate, "sample rate of raw input, Hz (overrides config raw_rate)");
    cli.add_option("--format", flags.format, "auto, wav or raw for a file or stdin (overrides config)");
    cli.add_flag("--realtime", flags.realtime, "play a file at real time, as a microphone would deliver it");
    cli.add_option("--wait-subscribers", flags.wait_subscribers, "wait for N pbi/speech readers before reading a file");
    cli.add_option("--log-level", flags.log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    return app::run_service("pbi-speech", [&] {
        const auto config = speech_service::SpeechConfig::load(config_path, flags);
        app::init_logging("pbi-speech", config.log_level);
        const auto recognizer = speech_service::load_recognizer(config);
        bus::Participant participant(bus::BusConfig::from_env("pbi-speech"));
        speech_service::SpeechService service(config, *recognizer, participant);
        return service.run(stop);
    });
}
