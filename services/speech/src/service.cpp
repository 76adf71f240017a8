#include "speech_service/service.hpp"

#include <iostream>
#include <map>

#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "app/service_loop.hpp"
#include "sources.hpp"
#include "speech/stream.hpp"
#include "speech_service/audio_source.hpp"

namespace pbi::speech_service {

namespace {

// The decoder every source feeds: one StreamRecognizer per stream (they share the one
// Recognizer, so they are decoded in turn on this thread), each utterance published.
class Decoder final : public AudioSink {
public:
    Decoder(speech::Recognizer& recognizer, const speech::VadConfig& vad, SpeechWriter& out)
        : recognizer_(recognizer), vad_(vad), out_(out)
    {
    }

    void begin(const std::string& source, int64_t start_ns) override
    {
        // The clock anchor of the stream, for scripts and tests that know the audio.
        std::cout << "STREAM " << source << " start_ns=" << start_ns << std::endl;
    }

    void audio(const AudioBlock& block) override
    {
        auto it = streams_.try_emplace(block.source, recognizer_, vad_).first;
        out_.publish(it->second.push(block.samples.data(), block.samples.size(), block.stamp_ns), block.source,
                     detail::system_ns());
    }

    void end(const std::string& source) override
    {
        if (const auto it = streams_.find(source); it != streams_.end()) {
            out_.publish(it->second.finish(), source, detail::system_ns());
        }
    }

private:
    speech::Recognizer& recognizer_;
    const speech::VadConfig& vad_;
    SpeechWriter& out_;
    std::map<std::string, speech::StreamRecognizer> streams_;
};

}  // namespace

SpeechService::SpeechService(const SpeechConfig& config, speech::Recognizer& recognizer,
                             bus::Participant& participant)
    : config_(config), recognizer_(recognizer), participant_(participant), out_(participant)
{
}

int SpeechService::run(app::ShutdownSignal& stop)
{
    const std::unique_ptr<AudioSource> source = open_audio_source(config_, {stop.fd(), &participant_});
    Decoder decoder(recognizer_, config_.vad, out_);
    int sig = 0;
    app::ServiceLoop loop(stop);
    try {
        if (source->fd() >= 0) {
            loop.watch(source->fd(), [&] { source->pump(decoder); });
            sig = loop.run();
        } else {
            if (source->ends() && config_.wait_subscribers > 0 &&
                !out_.wait_for_readers(static_cast<size_t>(config_.wait_subscribers),
                                       std::chrono::milliseconds(static_cast<int64_t>(config_.wait_timeout * 1000)))) {
                spdlog::warn("no {} pbi/speech reader(s) after {} s; reading anyway", config_.wait_subscribers,
                             config_.wait_timeout);
            }
            // A pulled source: pumped on the loop's deadline until it ends (or a blocked
            // read gave up for the signal).
            sig = loop.run([&] {
                const Pumped next = source->pump(decoder);
                if (next.then != Pumped::Then::kAgain) loop.finish();
                return next.wait;
            });
        }
    } catch (const speech::SpeechError& e) {
        // A file that turns out malformed part way: as a bad file at the start, exit 2.
        throw app::ConfigError(e.what());
    }
    source->close(decoder);
    out_.flush();
    spdlog::info("{}", source->summary(sig));
    return 0;
}

}  // namespace pbi::speech_service
