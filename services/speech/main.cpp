// pbi-speech: spoken commands (thesis 4.3) to SpeechEvents.
//
// Reads:  audio from one source (config `input`): a WAV/raw file path, "-" for standard
//         input, "topic" for pbi/audio (AudioChunk), "pulse[:DEVICE]" for a live
//         PulseAudio microphone or "alsa[:DEVICE]" for an ALSA one (reopened when lost). Other rates than 16 kHz are resampled (`resample: true`)
//         or refused with a message naming the rate.
// Writes: pbi/speech (SpeechEvent) once per utterance, accepted or rejected (accepted is
//         false for speech outside the grammar); words with system-clock times.
// Before the first sample nothing is published. A file or stdin source exits 0 at its
// end, after the events are acknowledged; "topic" runs until SIGINT/SIGTERM.
// Times: a file/stdin stream starts at the system clock when its first sample is read and
// advances by the sample count (played at real time with `realtime: true`); pbi/audio
// carries the capture time of each chunk.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <pbi_idl/pbi_reflect.hpp>
#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "alsa.hpp"
#include "pulse.hpp"
#include "sources.hpp"
#include "speech/audio.hpp"
#include "speech/recognizer.hpp"
#include "speech/stream.hpp"

using namespace pbi;

namespace {

struct ServiceConfig {
    speech::RecognizerConfig rec;
    speech::VadConfig vad;
    std::string input = "topic";   // file path, "-" (stdin), "topic" (pbi/audio) or "pulse[:DEVICE]"
    std::string format = "auto";   // auto, wav, raw (file and stdin)
    bool resample = true;          // other rates than 16 kHz: resample (true) or refuse
    int raw_rate = 16000;          // Hz, of raw input (file or stdin)
    bool realtime = false;         // play a file at real time (stdin and topic are paced by their writer)
    std::string source_id;         // SpeechEvent.source_id; default: the file name, "stdin" or the chunk's
    int wait_subscribers = 0;      // wait for this many pbi/speech readers before reading a file
    double wait_timeout = 10;      // s, for wait_subscribers
    double reconnect_s = 0.5;      // s between attempts to open a lost microphone
    std::string log_level = "info";
};

int64_t system_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

std::string resolve(const std::string& dir, const std::string& path)
{
    if (path.empty() || std::filesystem::path(path).is_absolute()) {
        return path;
    }
    return (std::filesystem::path(dir) / path).lexically_normal().string();
}

class Publisher {
public:
    Publisher(bus::Participant& p, std::string source_id)
        : pub_(p.publisher(bus::topics::kSpeech)), source_id_(std::move(source_id))
    {
    }
    void publish(const std::vector<speech::Utterance>& us, const std::string& source_id, int64_t now_ns)
    {
        for (const auto& u : us) {
            if (!u.final) {
                spdlog::debug("partial source={} text={}", source_id, app::quoted(u.text));
                continue;
            }
            const auto e = speech_service::to_event(u, source_id, seq_++);
            const auto status = pub_.write(e);
            spdlog::info("utterance source={} text={} parse={} confidence={:.3f} accepted={} delay_ms={:.0f}{}",
                         source_id, app::quoted(u.text), u.parse.empty() ? "-" : u.parse, u.confidence, u.accepted,
                         static_cast<double>(now_ns - u.end_ns) * 1e-6,
                         status.ok ? "" : " write_error=" + app::quoted(status.message));
            // One line per event on stdout for scripts and tests.
            std::cout << "EVENT " << e.event_id() << ' ' << (u.accepted ? "accepted" : "rejected") << ' '
                      << (u.parse.empty() ? "-" : u.parse) << ' ' << u.text << std::endl;
        }
    }
    // Waits (at most 2 s) until the readers have every event published.
    void flush()
    {
        if (seq_ > 0) {
            pub_.wait_for_acknowledgments(std::chrono::seconds(2));
        }
    }
    bus::Publisher<msg::SpeechEvent>& raw() { return pub_; }

private:
    bus::Publisher<msg::SpeechEvent> pub_;
    std::string source_id_;
    uint64_t seq_ = 0;
};

int run_stream(app::ShutdownSignal& stop, const ServiceConfig& cfg, speech::Recognizer& rec, Publisher& out)
{
    const bool from_stdin = cfg.input == "-";
    const int fd = from_stdin ? STDIN_FILENO : ::open(cfg.input.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw speech::SpeechError(cfg.input + ": cannot open the audio input");
    }
    speech_service::FdStreambuf buf(fd, stop.fd());
    std::istream in(&buf);
    speech::PcmReader reader(in, from_stdin ? "stdin" : cfg.input, speech::parse_audio_format(cfg.format),
                             cfg.resample, cfg.raw_rate);
    if (reader.input_rate() != speech::kSampleRate) {
        spdlog::info("resampling input={} rate={} to=16000", cfg.input, reader.input_rate());
    }
    const std::string source =
        !cfg.source_id.empty() ? cfg.source_id : from_stdin ? "stdin" : std::filesystem::path(cfg.input).filename().string();
    if (cfg.wait_subscribers > 0 &&
        !out.raw().wait_for_matched(static_cast<size_t>(cfg.wait_subscribers),
                                    std::chrono::milliseconds(static_cast<int64_t>(cfg.wait_timeout * 1000)))) {
        spdlog::warn("no {} pbi/speech reader(s) after {} s; reading anyway", cfg.wait_subscribers, cfg.wait_timeout);
    }
    speech::StreamRecognizer stream(rec, cfg.vad);
    constexpr size_t kBlock = 320;  // 20 ms
    int16_t block[kBlock];
    int64_t t0 = 0;
    const auto steady0 = std::chrono::steady_clock::now();
    int64_t samples = 0;
    int sig = 0;
    while (const size_t n = reader.read(block, kBlock)) {
        if (samples == 0) {
            t0 = system_ns();
            // The clock anchor of the stream, for scripts and tests that know the audio.
            std::cout << "STREAM " << source << " start_ns=" << t0 << std::endl;
        }
        const int64_t stamp = t0 + samples * 1'000'000'000 / speech::kSampleRate;
        samples += static_cast<int64_t>(n);
        if (cfg.realtime) {
            // Pace like a microphone: these samples exist only once they have been "captured".
            const auto due = steady0 + std::chrono::nanoseconds(samples * 1'000'000'000 / speech::kSampleRate);
            const auto wait = due - std::chrono::steady_clock::now();
            if (wait > std::chrono::nanoseconds(0) && (sig = stop.wait_for(wait)) != 0) {
                break;
            }
        } else if ((sig = stop.wait_for(std::chrono::nanoseconds(0))) != 0) {
            break;
        }
        out.publish(stream.push(block, n, stamp), source, system_ns());
    }
    if (!from_stdin) {
        ::close(fd);
    }
    if (sig == 0 && buf.stopped()) {
        sig = stop.wait_for(std::chrono::nanoseconds(0));
    }
    out.publish(stream.finish(), source, system_ns());
    out.flush();
    spdlog::info("end of input source={} seconds={:.2f}{}", source, static_cast<double>(samples) / speech::kSampleRate,
                 sig != 0 ? " signal=" + std::to_string(sig) : "");
    return 0;
}

int run_topic(app::ShutdownSignal& stop, bus::Participant& participant, const ServiceConfig& cfg,
              speech::Recognizer& rec, Publisher& out)
{
    speech_service::AudioInbox inbox;
    speech_service::ChunkConverter converter(cfg.resample);
    // The entry gate: absurd chunks are refused where they enter, counted per field and
    // logged (the first of each field, then every 1000th); the service goes on.
    app::Refusals refusals;
    const std::string type = msg::TypeName<msg::AudioChunk>::value;
    auto sub = participant.subscriber(bus::topics::kAudio, [&](const msg::AudioChunk& c, const bus::SampleInfo& info) {
        if (!info.valid_data) {
            return;
        }
        if (const auto why = speech_service::absurd_chunk(c)) {
            refusals.refuse(type + "." + why->substr(0, why->find(' ')), why);
            return;
        }
        inbox.push(c);
    });
    // One stream per microphone; a decoder is shared, so one microphone is decoded at a time
    // (the first to speak); the others are still tracked for their VAD state.
    std::map<std::string, speech::StreamRecognizer> streams;
    std::map<std::string, std::string> refused;
    std::vector<int16_t> samples;
    pollfd fds[2] = {{stop.fd(), POLLIN, 0}, {inbox.fd(), POLLIN, 0}};
    for (;;) {
        if (::poll(fds, 2, -1) < 0 && errno != EINTR) {
            throw std::system_error(errno, std::generic_category(), "poll");
        }
        if (fds[0].revents & POLLIN) {
            const int sig = stop.wait_for(std::chrono::nanoseconds(0));
            for (auto& [id, s] : streams) {
                out.publish(s.finish(), cfg.source_id.empty() ? id : cfg.source_id, system_ns());
            }
            out.flush();
            spdlog::info("stopped signal={} refused={}", sig, refusals.total());
            return 0;
        }
        if (fds[1].revents & POLLIN) {
            for (const auto& c : inbox.drain()) {
                std::string error;
                int64_t stamp = 0;
                if (!converter.convert(c, samples, stamp, error)) {
                    if (refused[c.source_id()] != error) {
                        spdlog::error("refused reason={}", app::quoted(error));
                        refused[c.source_id()] = error;
                    }
                    continue;
                }
                auto it = streams.find(c.source_id());
                if (it == streams.end()) {
                    if (!streams.empty()) {
                        spdlog::warn("ignoring second microphone source={} (one decoder)", c.source_id());
                        continue;
                    }
                    it = streams.emplace(c.source_id(), speech::StreamRecognizer(rec, cfg.vad)).first;
                    spdlog::info("audio source={} first_seq={}", c.source_id(), c.seq());
                }
                out.publish(it->second.push(samples.data(), samples.size(), stamp),
                            cfg.source_id.empty() ? c.source_id() : cfg.source_id, system_ns());
            }
        }
    }
}

bool is_pulse(const std::string& input) { return input == "pulse" || input.rfind("pulse:", 0) == 0; }
bool is_alsa(const std::string& input) { return input == "alsa" || input.rfind("alsa:", 0) == 0; }

// A live microphone (PulseAudio or ALSA), read in 20 ms blocks until SIGINT/SIGTERM. The
// first sample of a block was captured (latency + block length) before the read returned.
// The first open failing is a configuration error (exit 2); once recording, a lost
// source (the sound server or device gone) ends the utterance in progress and is opened
// again every reconnect_s until it is back.
int run_live(app::ShutdownSignal& stop, const ServiceConfig& cfg, speech::Recognizer& rec, Publisher& out)
{
    const bool pulse = is_pulse(cfg.input);
    const std::string device = cfg.input.size() > (pulse ? 6 : 5) ? cfg.input.substr(pulse ? 6 : 5) : "";
    const auto open = [&]() -> std::unique_ptr<speech_service::Microphone> {
        if (pulse) {
            return std::make_unique<speech_service::PulseSource>(device, "pbi-speech commands");
        }
        return std::make_unique<speech_service::AlsaSource>(device.empty() ? "default" : device);
    };
    const std::string kind = pulse ? "pulse" : "alsa";
    const std::string source = !cfg.source_id.empty() ? cfg.source_id : device.empty() ? kind : device;
    auto mic = open();
    spdlog::info("microphone {} device={}", kind, device.empty() ? "(default)" : device);
    std::cout << "STREAM " << source << " start_ns=" << system_ns() << std::endl;
    speech::StreamRecognizer stream(rec, cfg.vad);
    constexpr size_t kBlock = 320;  // 20 ms
    int16_t block[kBlock];
    int sig = 0;
    uint64_t reconnects = 0;
    while ((sig = stop.wait_for(std::chrono::nanoseconds(0))) == 0) {
        try {
            mic->read(block, kBlock);
        } catch (const speech::SpeechError& e) {
            spdlog::warn("microphone lost {} device={} reason={}; reconnecting every {} s", kind,
                         device.empty() ? "(default)" : device, app::quoted(e.what()), cfg.reconnect_s);
            mic.reset();
            out.publish(stream.finish(), source, system_ns());
            std::string last;
            while ((sig = stop.wait_for(std::chrono::milliseconds(static_cast<int64_t>(cfg.reconnect_s * 1000)))) == 0) {
                try {
                    mic = open();
                    break;
                } catch (const speech::SpeechError& again) {
                    if (last != again.what()) {
                        last = again.what();
                        spdlog::info("microphone still away reason={}", app::quoted(last));
                    }
                }
            }
            if (!mic) {
                break;
            }
            ++reconnects;
            spdlog::info("microphone back {} device={} reconnects={}", kind, device.empty() ? "(default)" : device,
                         reconnects);
            std::cout << "RECONNECTED " << source << " count=" << reconnects << std::endl;
            continue;
        }
        const int64_t stamp = system_ns() - mic->latency_ns() - static_cast<int64_t>(kBlock) * 1'000'000'000 / speech::kSampleRate;
        out.publish(stream.push(block, kBlock, stamp), source, system_ns());
    }
    out.publish(stream.finish(), source, system_ns());
    out.flush();
    spdlog::info("stopped signal={} reconnects={}", sig, reconnects);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-speech: spoken commands to SpeechEvents on pbi/speech (PocketSphinx, JSGF grammar)"};
    std::string config_path, input, format, log_level;
    bool realtime = false;
    int wait_subscribers = -1;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/speech.yaml)");
    cli.add_option("--input", input,
                   "audio: a WAV/raw file, '-' for stdin, 'topic' for pbi/audio, 'pulse[:DEVICE]' for a PulseAudio "
                   "microphone, or 'alsa[:DEVICE]' for an ALSA one (overrides config)");
    int raw_rate = 0;
    cli.add_option("--rate", raw_rate, "sample rate of raw input, Hz (overrides config raw_rate)");
    cli.add_option("--format", format, "auto, wav or raw for a file or stdin (overrides config)");
    cli.add_flag("--realtime", realtime, "play a file at real time, as a microphone would deliver it");
    cli.add_option("--wait-subscribers", wait_subscribers, "wait for N pbi/speech readers before reading a file");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    ServiceConfig cfg;
    std::unique_ptr<speech::Recognizer> rec;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        if (config_path.empty()) {
            throw app::ConfigError("pbi-speech needs --config FILE (deploy/speech.yaml names the grammar)");
        }
        const std::string dir = std::filesystem::absolute(config_path).parent_path().string();
        auto& r = cfg.rec;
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
        auto& v = cfg.vad;
        file.read("vad.threshold_db", v.threshold_db, {.min = 0, .max = 60});
        file.read("vad.release_db", v.release_db, {.min = 0, .max = 60});
        file.read("vad.min_speech_db", v.min_speech_db, {.min = 0, .max = 90});
        file.read("vad.floor_rise_db_per_s", v.floor_rise_db_per_s, {.min = 0, .max = 100});
        file.read("vad.onset_s", v.onset_s, {.min = 0.01, .max = 1});
        file.read("vad.hangover_s", v.hangover_s, {.min = 0.05, .max = 5});
        file.read("vad.early_hangover_s", v.early_hangover_s, {.min = 0, .max = 5});
        file.read("vad.early_min_words", v.early_min_words, {.min = 1, .max = 20});
        file.read("vad.preroll_s", v.preroll_s, {.min = 0, .max = 2});
        file.read("vad.max_utterance_s", v.max_utterance_s, {.min = 0.5, .max = 60});
        file.read("vad.partial_interval_s", v.partial_interval_s, {.min = 0, .max = 10});
        file.read("input", cfg.input);
        file.read("format", cfg.format);
        file.read("resample", cfg.resample);
        file.read("raw_rate", cfg.raw_rate, {.min = speech::kMinInputRate, .max = speech::kMaxInputRate});
        file.read("realtime", cfg.realtime);
        file.read("source_id", cfg.source_id);
        file.read("wait_subscribers", cfg.wait_subscribers, {.min = 0, .max = 1000});
        file.read("wait_timeout", cfg.wait_timeout, {.min = 0, .max = 3600});
        file.read("reconnect_s", cfg.reconnect_s, {.min = 0.01, .max = 60});
        file.read("log_level", cfg.log_level);
        file.reject_unknown();
        r.grammar = resolve(dir, r.grammar);
        r.extra_dictionary = resolve(dir, r.extra_dictionary);
        if (!input.empty()) {
            cfg.input = input;
        }
        if (!format.empty()) {
            cfg.format = format;
        }
        if (raw_rate != 0) {
            if (raw_rate < speech::kMinInputRate || raw_rate > speech::kMaxInputRate) {
                throw app::ConfigError("--rate " + std::to_string(raw_rate) + ": outside " +
                                       std::to_string(speech::kMinInputRate) + ".." +
                                       std::to_string(speech::kMaxInputRate) + " Hz");
            }
            cfg.raw_rate = raw_rate;
        }
        if (realtime) {
            cfg.realtime = true;
        }
        if (wait_subscribers >= 0) {
            cfg.wait_subscribers = wait_subscribers;
        }
        if (!log_level.empty()) {
            cfg.log_level = log_level;
        }
        if (cfg.input == "mic") {
            throw app::ConfigError(file.where("input") +
                                   "'mic': a live microphone is 'pulse[:DEVICE]' (PulseAudio source name) or 'alsa[:DEVICE]' (ALSA PCM)");
        }
        if (cfg.input != "topic" && cfg.input != "-" && !is_pulse(cfg.input) && !is_alsa(cfg.input) &&
            !std::filesystem::exists(cfg.input)) {
            throw app::ConfigError("input '" + cfg.input +
                                   "': no such file (or '-', 'topic', 'pulse[:DEVICE]', 'alsa[:DEVICE]')");
        }
        speech::parse_audio_format(cfg.format);
        app::init_logging("pbi-speech", cfg.log_level);
        rec = std::make_unique<speech::Recognizer>(cfg.rec);
        spdlog::info("grammar path={} rules={} words={} threshold={}", r.grammar, rec->rules().size(),
                     rec->vocabulary().size(), r.confidence_threshold);
    } catch (const std::exception& e) {
        std::cerr << "pbi-speech: " << e.what() << '\n';
        return 2;
    }

    try {
        bus::Participant participant(bus::BusConfig::from_env("pbi-speech"));
        Publisher out(participant, cfg.source_id);
        if (cfg.input == "topic") {
            return run_topic(stop, participant, cfg, *rec, out);
        }
        if (is_pulse(cfg.input) || is_alsa(cfg.input)) {
            return run_live(stop, cfg, *rec, out);
        }
        return run_stream(stop, cfg, *rec, out);
    } catch (const bus::ConfigError& e) {
        std::cerr << "pbi-speech: " << e.what() << '\n';
        return 2;
    } catch (const speech::SpeechError& e) {
        std::cerr << "pbi-speech: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbi-speech: " << e.what() << '\n';
        return 1;
    }
}
