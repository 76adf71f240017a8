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

// A pulled source until it ends or the signal; the signal number, 0 at the end.
int pull(AudioSource& source, AudioSink& sink, app::ShutdownSignal& stop)
{
    for (;;) {
        const Pumped next = source.pump(sink);
        if (next.then == Pumped::Then::kEnded) {
            return 0;
        }
        if (next.then == Pumped::Then::kStopped) {
            return stop.wait_for(std::chrono::nanoseconds(0));
        }
        if (const int sig = stop.wait_for(next.wait); sig != 0) {
            return sig;
        }
    }
}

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
    try {
        if (source->fd() >= 0) {
            app::ServiceLoop loop(stop);
            loop.watch(source->fd(), [&] { source->pump(decoder); });
            sig = loop.run();
        } else {
            if (source->ends() && config_.wait_subscribers > 0 &&
                !out_.wait_for_readers(static_cast<size_t>(config_.wait_subscribers),
                                       std::chrono::milliseconds(static_cast<int64_t>(config_.wait_timeout * 1000)))) {
                spdlog::warn("no {} pbi/speech reader(s) after {} s; reading anyway", config_.wait_subscribers,
                             config_.wait_timeout);
            }
            sig = pull(*source, decoder, stop);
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
