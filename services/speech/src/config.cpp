#include "speech_service/config.hpp"

#include <algorithm>

#include <filesystem>

#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "speech/audio.hpp"
#include "speech_service/audio_source.hpp"

namespace pbi::speech_service {

namespace {

// `path` relative to `dir` unless it is empty or absolute.
std::string resolve(const std::string& dir, const std::string& path)
{
    if (path.empty() || std::filesystem::path(path).is_absolute()) {
        return path;
    }
    return (std::filesystem::path(dir) / path).lexically_normal().string();
}

void read_recognizer(app::ConfigFile& file, speech::RecognizerConfig& r)
{
    file.require("grammar", r.grammar);
    file.read("extra_dictionary", r.extra_dictionary);
    file.read("top_rule", r.top_rule);
    file.read("model", r.model);
    file.read("dictionary", r.dictionary);
    file.read("phone_lm", r.phone_lm);
    file.read("phone_beam", r.phone_beam, {.min = 1e-80, .max = 1});
    file.read("topn", r.topn, {.min = 1, .max = 64});
    file.read("confidence.offset", r.confidence_offset, {.min = -100, .max = 100});
    file.read("confidence.scale", r.confidence_scale, {.min = 1e-6, .max = 100});
    file.read("confidence.threshold", r.confidence_threshold, {.min = 0, .max = 1});
    file.read("confidence.weight_min_word", r.weight_min_word, {.min = -100, .max = 100});
    file.read("confidence.weight_word_mean", r.weight_word_mean, {.min = -100, .max = 100});
    file.read("confidence.weight_filler", r.weight_filler, {.min = -100, .max = 100});
    file.read("confidence.weight_phones", r.weight_phones, {.min = -100, .max = 100});
    file.read("confidence.word_offset", r.word_offset, {.min = -100, .max = 100});
    file.read("confidence.word_scale", r.word_scale, {.min = 1e-6, .max = 100});
    file.read("keyphrase.phrase", r.keyphrase);
    file.read("keyphrase.threshold", r.keyphrase_threshold, {.min = -100, .max = 100});
}

void read_vad(app::ConfigFile& file, speech::VadConfig& v)
{
    file.read("vad.threshold_db", v.threshold_db, {.min = 0, .max = 60});
    file.read("vad.release_db", v.release_db, {.min = 0, .max = 60});
    file.read("vad.min_speech_db", v.min_speech_db, {.min = 0, .max = 90});
    file.read("vad.floor_rise_db_per_s", v.floor_rise_db_per_s, {.min = 0, .max = 100});
    file.read("vad.floor_window_s", v.floor_window_s, {.min = 0, .max = 60});
    file.read("vad.onset_s", v.onset_s, {.min = 0.01, .max = 1});
    file.read("vad.hangover_s", v.hangover_s, {.min = 0.05, .max = 5});
    file.read("vad.early_hangover_s", v.early_hangover_s, {.min = 0, .max = 5});
    file.read("vad.early_min_words", v.early_min_words, {.min = 1, .max = 20});
    file.read("vad.early_parses", v.early_parses);
    file.read("vad.preroll_s", v.preroll_s, {.min = 0, .max = 2});
    file.read("vad.max_utterance_s", v.max_utterance_s, {.min = 0.5, .max = 60});
    file.read("vad.partial_interval_s", v.partial_interval_s, {.min = 0, .max = 10});
}

void apply(const SpeechFlags& flags, SpeechConfig& c)
{
    if (!flags.input.empty()) {
        c.input = flags.input;
    }
    if (!flags.format.empty()) {
        c.format = flags.format;
    }
    if (flags.raw_rate != 0) {
        if (flags.raw_rate < speech::kMinInputRate || flags.raw_rate > speech::kMaxInputRate) {
            throw app::ConfigError("--rate " + std::to_string(flags.raw_rate) + ": outside " +
                                   std::to_string(speech::kMinInputRate) + ".." +
                                   std::to_string(speech::kMaxInputRate) + " Hz");
        }
        c.raw_rate = flags.raw_rate;
    }
    if (flags.realtime) {
        c.realtime = true;
    }
    if (flags.wait_subscribers >= 0) {
        c.wait_subscribers = flags.wait_subscribers;
    }
    if (!flags.log_level.empty()) {
        c.log_level = flags.log_level;
    }
}

}  // namespace

SpeechConfig SpeechConfig::load(const std::string& path, const SpeechFlags& flags)
{
    if (path.empty()) {
        throw app::ConfigError("pbi-speech needs --config FILE (deploy/speech.yaml names the grammar)");
    }
    app::ConfigFile file(path);
    SpeechConfig c;
    read_recognizer(file, c.rec);
    read_vad(file, c.vad);
    file.read("input", c.input);
    file.read("format", c.format);
    file.read("resample", c.resample);
    file.read("raw_rate", c.raw_rate, {.min = speech::kMinInputRate, .max = speech::kMaxInputRate});
    file.read("realtime", c.realtime);
    file.read("source_id", c.source_id);
    file.read("wait_subscribers", c.wait_subscribers, {.min = 0, .max = 1000});
    file.read("wait_timeout", c.wait_timeout, {.min = 0, .max = 3600});
    file.read("reconnect_s", c.reconnect_s, {.min = 0.01, .max = 60});
    file.read("log_level", c.log_level);
    file.reject_unknown();
    const std::string dir = std::filesystem::absolute(path).parent_path().string();
    c.rec.grammar = resolve(dir, c.rec.grammar);
    c.rec.extra_dictionary = resolve(dir, c.rec.extra_dictionary);
    apply(flags, c);
    select_input(c.input, file.where("input"));
    try {
        speech::parse_audio_format(c.format);
    } catch (const speech::SpeechError& e) {
        throw app::ConfigError(e.what());
    }
    return c;
}

std::unique_ptr<speech::Recognizer> load_recognizer(const SpeechConfig& config)
{
    std::unique_ptr<speech::Recognizer> rec;
    try {
        rec = std::make_unique<speech::Recognizer>(config.rec);
    } catch (const speech::SpeechError& e) {
        throw app::ConfigError(e.what());
    }
    // Named ones must exist; the default ([stop]) is only a wish, for grammars that have it.
    const bool named = config.vad.early_parses != speech::VadConfig().early_parses;
    for (const std::string& parse : named ? config.vad.early_parses : std::vector<std::string>{}) {
        const auto& rules = rec->rules();
        if (std::find(rules.begin(), rules.end(), parse) == rules.end()) {
            std::string known;
            for (const auto& r : rules) known += (known.empty() ? "" : ", ") + r;
            throw app::ConfigError("vad.early_parses: '" + parse + "' is no public rule of " + config.rec.grammar +
                                   " (" + known + ")");
        }
    }
    spdlog::info("grammar path={} rules={} words={} threshold={}", config.rec.grammar, rec->rules().size(),
                 rec->vocabulary().size(), config.rec.confidence_threshold);
    return rec;
}

}  // namespace pbi::speech_service
