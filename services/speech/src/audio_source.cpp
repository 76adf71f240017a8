#include "speech_service/audio_source.hpp"

#include <filesystem>

#include "app/config.hpp"
#include "sources.hpp"

namespace pbi::speech_service {

const std::vector<AudioInput>& audio_inputs()
{
    static const std::vector<AudioInput> inputs = {
        {"-", "-", false, detail::open_file},
        {"topic", "topic", false, detail::open_topic},
        {"pulse", "pulse[:DEVICE]", true, detail::open_pulse},
        {"alsa", "alsa[:DEVICE]", true, detail::open_alsa},
        {"", "a file path", false, detail::open_file},
    };
    return inputs;
}

InputChoice select_input(const std::string& input, const std::string& where)
{
    if (input == "mic") {
        throw app::ConfigError(where + "'mic': a live microphone is 'pulse[:DEVICE]' (PulseAudio source name) or "
                                       "'alsa[:DEVICE]' (ALSA PCM)");
    }
    std::string names;
    for (const AudioInput& in : audio_inputs()) {
        if (in.name.empty()) {  // the file source: any path that exists
            if (std::filesystem::exists(input)) {
                return {&in, input};
            }
            continue;
        }
        if (input == in.name) {
            return {&in, in.name == "-" ? input : std::string()};
        }
        const std::string prefix = std::string(in.name) + ":";
        if (in.takes_device && input.rfind(prefix, 0) == 0) {
            return {&in, input.substr(prefix.size())};
        }
        names += (names.empty() ? "'" : ", '") + std::string(in.usage) + "'";
    }
    throw app::ConfigError("input '" + input + "': no such file (or " + names + ")");
}

std::unique_ptr<AudioSource> open_audio_source(const SpeechConfig& config, const SourceContext& context)
{
    const InputChoice choice = select_input(config.input);
    try {
        return choice.input->open(config, choice.argument, context);
    } catch (const speech::SpeechError& e) {
        // A source that cannot be opened (no such device, a file that is no WAV) is a
        // configuration error: one line and exit 2.
        throw app::ConfigError(e.what());
    }
}

}  // namespace pbi::speech_service
