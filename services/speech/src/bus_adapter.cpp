#include "speech_service/bus_adapter.hpp"

#include <iostream>
#include <utility>

#include <spdlog/spdlog.h>

#include "app/log.hpp"
#include "bus/topics.hpp"

namespace pbi::speech_service {

msg::SpeechEvent to_event(const speech::Utterance& u, const std::string& source_id, uint64_t seq)
{
    msg::SpeechEvent e;
    e.event_id(source_id + "-" + std::to_string(seq));
    e.source_id(source_id);
    e.start_time(u.start_ns);
    e.end_time(u.end_ns);
    std::vector<msg::RecognizedWord> words;
    for (const auto& w : u.words) {
        msg::RecognizedWord r;
        r.text(w.text);
        r.start_time(w.start_ns);
        r.end_time(w.end_ns);
        r.confidence(w.confidence);  // the word's own: its score against the phone loop
        words.push_back(std::move(r));
    }
    e.words(std::move(words));
    e.confidence(u.confidence);
    e.accepted(u.accepted);
    e.parse(u.parse);
    return e;
}

SpeechWriter::SpeechWriter(bus::Participant& participant) : pub_(participant.publisher(bus::topics::kSpeech)) {}

void SpeechWriter::publish(const std::vector<speech::Utterance>& utterances, const std::string& source_id,
                           int64_t now_ns)
{
    for (const auto& u : utterances) {
        if (!u.final) {
            spdlog::debug("partial source={} text={}", source_id, app::quoted(u.text));
            continue;
        }
        const auto e = to_event(u, source_id, seq_++);
        const auto status = pub_.write(e);
        // The keyphrase search's score, when it runs and scored (recognizer.hpp).
        const std::string keyphrase =
            u.features.keyphrase > speech::Features::kNoKeyphrase
                ? fmt::format(" keyphrase={:.1f}{}", u.features.keyphrase, u.keyphrase_heard ? " (heard)" : "")
                : "";
        spdlog::info("utterance source={} text={} parse={} confidence={:.3f} accepted={}{} delay_ms={:.0f}{}",
                     source_id, app::quoted(u.text), u.parse.empty() ? "-" : u.parse, u.confidence, u.accepted,
                     keyphrase, static_cast<double>(now_ns - u.end_ns) * 1e-6,
                     status ? "" : " write_error=" + app::quoted(status.error().message()));
        // One line per event on stdout for scripts and tests.
        std::cout << "EVENT " << e.event_id() << ' ' << (u.accepted ? "accepted" : "rejected") << ' '
                  << (u.parse.empty() ? "-" : u.parse) << ' ' << u.text << std::endl;
    }
}

void SpeechWriter::flush()
{
    if (seq_ > 0) {
        pub_.wait_for_acknowledgments(std::chrono::seconds(2));
    }
}

bool SpeechWriter::wait_for_readers(std::size_t count, std::chrono::nanoseconds timeout) const
{
    return pub_.wait_for_matched(count, timeout);
}

}  // namespace pbi::speech_service
