#include "web/hub.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace pbi::web {

namespace {
std::string quote(const std::string& s)
{
    return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}
}  // namespace

std::string Hub::state_frame(const std::string& channel, const std::string& key, const std::string& data_json)
{
    return "{\"ch\":" + quote(channel) + ",\"key\":" + quote(key) + ",\"data\":" + data_json + "}";
}

std::string Hub::event_frame(const std::string& channel, const std::string& data_json)
{
    return "{\"ch\":" + quote(channel) + ",\"ev\":true,\"data\":" + data_json + "}";
}

void Hub::set_state(const std::string& channel, const std::string& key, const std::string& data_json)
{
    auto frame = std::make_shared<const std::string>(state_frame(channel, key, data_json));
    const std::string slot = slot_of(channel, key);
    std::lock_guard lock(mutex_);
    states_[slot] = State{data_json, frame};
    for (const auto& s : sinks_) {
        s->deliver(slot, frame);
    }
}

void Hub::clear_state(const std::string& channel, const std::string& key)
{
    const std::string slot = slot_of(channel, key);
    std::lock_guard lock(mutex_);
    if (states_.erase(slot) == 0) {
        return;
    }
    auto frame = std::make_shared<const std::string>(state_frame(channel, key, "null"));
    for (const auto& s : sinks_) {
        s->deliver(slot, frame);
    }
}

void Hub::event(const std::string& channel, const std::string& data_json)
{
    auto frame = std::make_shared<const std::string>(event_frame(channel, data_json));
    std::lock_guard lock(mutex_);
    events_.push_back(frame);
    while (events_.size() > config_.event_history) {
        events_.pop_front();
    }
    for (const auto& s : sinks_) {
        s->deliver("", frame);
    }
}

void Hub::attach(std::shared_ptr<Sink> sink, const std::string& client_id)
{
    auto hello = std::make_shared<const std::string>("{\"ch\":\"hello\",\"data\":{\"client\":" + quote(client_id) + "}}");
    std::lock_guard lock(mutex_);
    sink->deliver("", hello);
    for (const auto& [slot, st] : states_) {
        sink->deliver(slot, st.frame);
    }
    for (const auto& e : events_) {
        sink->deliver("", e);
    }
    sinks_.push_back(std::move(sink));
}

void Hub::detach(const Sink* sink)
{
    std::shared_ptr<Sink> keep;  // released after the lock, so a sink's destructor never runs under it
    std::lock_guard lock(mutex_);
    auto it = std::find_if(sinks_.begin(), sinks_.end(), [&](const auto& s) { return s.get() == sink; });
    if (it != sinks_.end()) {
        keep = std::move(*it);
        sinks_.erase(it);
    }
}

void Hub::detach_all()
{
    std::vector<std::shared_ptr<Sink>> keep;
    std::lock_guard lock(mutex_);
    keep.swap(sinks_);
}

std::size_t Hub::clients() const
{
    std::lock_guard lock(mutex_);
    return sinks_.size();
}

std::optional<std::string> Hub::state(const std::string& channel, const std::string& key) const
{
    std::lock_guard lock(mutex_);
    auto it = states_.find(slot_of(channel, key));
    if (it == states_.end()) {
        return std::nullopt;
    }
    return it->second.data;
}

std::vector<std::string> Hub::keys(const std::string& channel) const
{
    std::vector<std::string> out;
    const std::string prefix = channel + '\n';
    std::lock_guard lock(mutex_);
    for (auto it = states_.lower_bound(prefix); it != states_.end() && it->first.starts_with(prefix); ++it) {
        out.push_back(it->first.substr(prefix.size()));
    }
    return out;
}

}  // namespace pbi::web
