// pbi/audio: AudioChunks from microphones on other hosts (a browser's, pbi-user's). The
// middleware thread checks each chunk at the entry gate and queues it; pump() converts the
// queued chunks to 16 kHz mono on the service's thread. One decoder, so one microphone is
// decoded: the first heard; the others' chunks are passed over, each with a warning.
#include <map>
#include <optional>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>
#include <spdlog/spdlog.h>

#include "app/config.hpp"
#include "app/entry_gate.hpp"
#include "app/inbox.hpp"
#include "app/log.hpp"
#include "app/refusals.hpp"
#include "bus/bus.hpp"
#include "sources.hpp"
#include "speech_service/entry_gate.hpp"

namespace pbi::speech_service::detail {

namespace {

class TopicSource final : public AudioSource {
public:
    TopicSource(const SpeechConfig& config, bus::Participant& participant)
        : source_id_(config.source_id),
          converter_(config.resample),
          // The entry gate, on the middleware's thread: an absurd chunk is refused where it
          // enters, counted per field (kind "pbi::msg::AudioChunk.<field>", the first of each
          // field logged, then every 1000th); the service goes on.
          sub_(participant.subscriber(bus::topics::kAudio,
                                      app::EntryGate<msg::AudioChunk, app::Inbox<msg::AudioChunk>>(
                                          msg::TypeName<msg::AudioChunk>::value, refusals_, inbox_)
                                          .plausible(absurd_chunk)
                                          .counted_per_field()))
    {
    }

    int fd() const override { return inbox_.fd(); }
    bool ends() const override { return false; }

    Pumped pump(AudioSink& sink) override
    {
        for (const auto& c : inbox_.drain()) {
            std::string error;
            int64_t stamp = 0;
            if (!converter_.convert(c, samples_, stamp, error)) {
                if (refused_[c.source_id()] != error) {
                    spdlog::error("refused reason={}", app::quoted(error));
                    refused_[c.source_id()] = error;
                }
                continue;
            }
            if (!microphone_) {
                microphone_ = c.source_id();
                stream_ = source_id_.empty() ? c.source_id() : source_id_;
                spdlog::info("audio source={} first_seq={}", c.source_id(), c.seq());
            } else if (*microphone_ != c.source_id()) {
                spdlog::warn("ignoring second microphone source={} (one decoder)", c.source_id());
                continue;
            }
            sink.audio({stream_, samples_, stamp});
        }
        return {};
    }

    void close(AudioSink& sink) override
    {
        if (microphone_) {
            sink.end(stream_);
        }
    }

    std::string summary(int signal) const override
    {
        return fmt::format("stopped signal={} refused={}", signal, refusals_.total());
    }

private:
    const std::string source_id_;  // the config's, "" for the chunks' own
    app::Inbox<msg::AudioChunk> inbox_;
    app::Refusals refusals_;
    ChunkConverter converter_;
    std::vector<int16_t> samples_;                 // the chunk being delivered, 16 kHz mono
    std::map<std::string, std::string> refused_;   // the last conversion error per microphone
    std::optional<std::string> microphone_;        // the one decoded (its AudioChunk.source_id)
    std::string stream_;                           // its stream's name
    bus::Subscriber<msg::AudioChunk> sub_;         // last: its callback uses the members above
};

}  // namespace

std::unique_ptr<AudioSource> open_topic(const SpeechConfig& config, const std::string&, const SourceContext& context)
{
    if (context.participant == nullptr) {
        throw app::ConfigError("input 'topic': pbi/audio needs the bus");
    }
    return std::make_unique<TopicSource>(config, *context.participant);
}

}  // namespace pbi::speech_service::detail
