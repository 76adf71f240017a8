#include "web/outbox.hpp"

namespace pbi::web {

void Outbox::push_state(const std::string& slot, Frame frame)
{
    if (auto it = by_slot_.find(slot); it != by_slot_.end()) {
        it->second->frame = std::move(frame);
        ++coalesced_;
        return;
    }
    entries_.push_back({slot, std::move(frame)});
    by_slot_.emplace(slot, std::prev(entries_.end()));
}

void Outbox::push_event(Frame frame)
{
    entries_.push_back({"", std::move(frame)});
    if (++events_ <= event_limit_) {
        return;
    }
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->slot.empty()) {
            entries_.erase(it);
            --events_;
            ++dropped_;
            return;
        }
    }
}

std::optional<Frame> Outbox::pop()
{
    if (entries_.empty()) {
        return std::nullopt;
    }
    Entry e = std::move(entries_.front());
    entries_.pop_front();
    if (e.slot.empty()) {
        --events_;
    } else {
        by_slot_.erase(e.slot);
    }
    return std::move(e.frame);
}

}  // namespace pbi::web
