#include "web/outbox.hpp"

namespace pbi::web {

void Outbox::push_state(const std::string& slot, Frame frame, bool binary)
{
    if (auto it = by_slot_.find(slot); it != by_slot_.end()) {
        bytes_ += frame->size() - it->second->out.frame->size();
        it->second->out = {std::move(frame), binary};
        ++coalesced_;
        return;
    }
    bytes_ += frame->size();
    entries_.push_back({slot, {std::move(frame), binary}});
    by_slot_.emplace(slot, std::prev(entries_.end()));
}

void Outbox::push_event(Frame frame, bool binary)
{
    bytes_ += frame->size();
    entries_.push_back({"", {std::move(frame), binary}});
    ++events_;
    while (events_ > 0 && (events_ > event_limit_ || (byte_limit_ > 0 && bytes_ > byte_limit_))) {
        drop_oldest_event();
    }
}

void Outbox::drop_oldest_event()
{
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->slot.empty()) {
            bytes_ -= it->out.frame->size();
            entries_.erase(it);
            --events_;
            ++dropped_;
            return;
        }
    }
}

std::optional<Outgoing> Outbox::pop()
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
    bytes_ -= e.out.frame->size();
    return std::move(e.out);
}

}  // namespace pbi::web
