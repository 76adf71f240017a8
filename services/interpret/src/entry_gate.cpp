#include "interpret_service/entry_gate.hpp"

namespace pbi::interpret_service {

std::optional<std::string> absurd(const msg::SpeechEvent& e)
{
    if (e.end_time() < e.start_time()) {
        return "end_time " + std::to_string(e.end_time()) + " before start_time " + std::to_string(e.start_time());
    }
    if (e.confidence() < 0 || e.confidence() > 1) {
        return "confidence " + std::to_string(e.confidence()) + " outside [0, 1]";
    }
    for (std::size_t i = 0; i < e.words().size(); ++i) {
        const auto& w = e.words()[i];
        const std::string at = "words[" + std::to_string(i) + "]";
        if (w.end_time() < w.start_time()) {
            return at + ".end_time " + std::to_string(w.end_time()) + " before its start_time " + std::to_string(w.start_time());
        }
        if (w.start_time() < e.start_time() - kWordSlack || w.end_time() > e.end_time() + kWordSlack) {
            return at + " times [" + std::to_string(w.start_time()) + ", " + std::to_string(w.end_time()) +
                   "] far outside the utterance [" + std::to_string(e.start_time()) + ", " + std::to_string(e.end_time()) + "]";
        }
        if (w.confidence() < 0 || w.confidence() > 1) {
            return at + ".confidence " + std::to_string(w.confidence()) + " outside [0, 1]";
        }
    }
    return std::nullopt;
}

StopInputs StopInputs::of(const interpretation::Semantics& semantics)
{
    StopInputs s;
    for (const auto& rule : semantics.rules()) {
        if (rule.task != "Stop") continue;
        if (rule.parse) s.parses.insert(*rule.parse);
        if (rule.gesture && !rule.gesture->symbol.empty()) s.gestures.insert(rule.gesture->symbol);
    }
    return s;
}

bool GestureLane::push(const msg::GestureEvent& e, std::size_t /*lane*/)
{
    if (!gate_.admit(e.user_id(), GestureGate::Clock::now())) {
        return false;
    }
    if (waiting_.fetch_add(1, std::memory_order_relaxed) >= gate_.config().lane) {
        waiting_.fetch_sub(1, std::memory_order_relaxed);
        gate_.lane_full();
        return false;
    }
    inbox_.push(e, stops_.stops(e) ? kStopLane : kOrdinaryLane);
    return true;
}

}  // namespace pbi::interpret_service
