#include "foxglove/bridge.hpp"

#include <algorithm>
#include <chrono>

#include "web/access.hpp"

namespace pbi::foxglove {

namespace {

web::Frame frame(std::string s) { return std::make_shared<const std::string>(std::move(s)); }

std::string now_id()
{
    return std::to_string(
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

std::string slot_of(uint32_t subscription, const std::string& key) { return std::to_string(subscription) + '\n' + key; }

// Client channels a client may have advertised at once: what it costs stays bounded.
constexpr std::size_t kMaxClientChannels = 64;

}  // namespace

Bridge::Bridge(BridgeConfig config, BusSide& bus) : config_(std::move(config)), bus_(bus), session_id_(now_id()) {}

Bridge::~Bridge()
{
    std::lock_guard lock(bus_mutex_);
    for (const auto& t : open_) {
        bus_.close(t);
    }
}

void Bridge::offer(const std::vector<Offer>& offers)
{
    std::vector<Channel> added;
    std::vector<uint32_t> removed;
    std::vector<std::shared_ptr<web::Connection>> everyone;
    {
        std::lock_guard lock(mutex_);
        std::set<uint32_t> wanted;
        for (const Offer& o : offers) {
            auto [it, fresh] = ids_.try_emplace(o.channel.topic, next_id_);
            if (fresh) ++next_id_;
            const uint32_t id = it->second;
            wanted.insert(id);
            if (channels_.count(id) == 0) {
                Offered& c = channels_[id];
                c.offer = o;
                c.offer.channel.id = id;
                added.push_back(c.offer.channel);
            }
        }
        for (auto it = channels_.begin(); it != channels_.end();) {
            if (wanted.count(it->first) != 0) {
                ++it;
                continue;
            }
            removed.push_back(it->first);
            for (auto& [p, client] : clients_) {
                std::erase_if(client.subscriptions, [&](const auto& s) { return s.second == it->first; });
            }
            it = channels_.erase(it);
        }
        for (auto& [p, client] : clients_) everyone.push_back(client.connection);
    }
    for (auto& c : everyone) {
        if (!added.empty()) c->send("", frame(advertise(added)), false);
        if (!removed.empty()) c->send("", frame(unadvertise(removed)), false);
    }
    if (!removed.empty()) sync_bus();
}

void Bridge::deliver(const std::string& topic, const std::string& key, std::string_view payload, uint64_t receive_ns)
{
    std::vector<std::pair<std::shared_ptr<web::Connection>, uint32_t>> to;
    bool latest = true;
    {
        std::lock_guard lock(mutex_);
        const auto id = ids_.find(topic);
        if (id == ids_.end()) return;
        const auto ch = channels_.find(id->second);
        if (ch == channels_.end()) return;
        Offered& c = ch->second;
        // A replay's messages queue in order with its time messages: a newer message taking
        // an older one's place in the queue would reach a client before its time does.
        latest = c.offer.latest_per_key && !config_.time;
        if (c.offer.cached) {
            c.cache[key] = {std::string(payload), receive_ns};
        }
        for (auto& [p, client] : clients_) {
            for (const auto& [sub, channel] : client.subscriptions) {
                if (channel == id->second) to.emplace_back(client.connection, sub);
            }
        }
        messages_ += to.size();
    }
    for (auto& [connection, sub] : to) {
        connection->send(latest ? slot_of(sub, key) : std::string(), frame(message_data(sub, receive_ns, payload)), true);
    }
}

void Bridge::forget(const std::string& topic, const std::string& key)
{
    std::lock_guard lock(mutex_);
    const auto id = ids_.find(topic);
    if (id == ids_.end()) return;
    if (auto ch = channels_.find(id->second); ch != channels_.end()) ch->second.cache.erase(key);
}

void Bridge::time(uint64_t ns)
{
    const auto f = frame(foxglove::time(ns));
    std::lock_guard lock(mutex_);
    for (auto& [p, client] : clients_) client.connection->send("", f, true);
}

Bridge::Stats Bridge::stats() const
{
    std::lock_guard lock(mutex_);
    Stats s;
    s.clients = clients_.size();
    for (const auto& [p, client] : clients_) {
        s.subscriptions += client.subscriptions.size();
        s.lost += client.connection->lost();
        s.queued_bytes += client.connection->queued_bytes();
    }
    s.messages = messages_, s.errors = errors_, s.published = published_;
    return s;
}

bool Bridge::wait_for_subscription(std::chrono::nanoseconds timeout) const
{
    std::unique_lock lock(mutex_);
    return subscribed_.wait_for(lock, timeout, [&] {
        return std::any_of(clients_.begin(), clients_.end(), [](const auto& c) { return !c.second.subscriptions.empty(); });
    });
}

std::vector<Channel> Bridge::channels() const
{
    std::lock_guard lock(mutex_);
    std::vector<Channel> out;
    for (const auto& [id, c] : channels_) out.push_back(c.offer.channel);
    return out;
}

void Bridge::opened(const std::shared_ptr<web::Connection>& connection)
{
    std::vector<std::string> capabilities;
    if (!config_.publish_topics.empty()) capabilities.push_back("clientPublish");
    if (config_.time) capabilities.push_back("time");
    const bool may_publish =
        config_.access_token.empty() || web::same_token(config_.access_token, web::query_value(connection->target(), "token"));
    std::vector<Channel> all;
    {
        std::lock_guard lock(mutex_);
        clients_[connection.get()] = Client{connection, may_publish, {}, {}};
        for (const auto& [id, c] : channels_) all.push_back(c.offer.channel);
    }
    auto metadata = config_.metadata;
    if (!config_.publish_topics.empty()) {
        metadata.emplace_back("publish", may_publish ? "allowed" : "needs the access token (?token=...)");
    }
    const auto encodings = config_.publish_topics.empty() ? std::vector<std::string>{} : config_.publish_encodings;
    connection->send("", frame(server_info(config_.name, capabilities, encodings, session_id_, metadata)), false);
    connection->send("", frame(advertise(all)), false);
}

void Bridge::received(web::Connection& connection, const std::string& data, bool binary)
{
    auto op = binary ? parse_binary(data) : parse_text(data);
    if (!op) {
        error(connection, op.error().message());
        return;
    }
    std::vector<std::pair<ClientChannel, std::string>> to_publish;
    {
        std::lock_guard lock(mutex_);
        auto it = clients_.find(&connection);
        if (it == clients_.end()) return;
        handle(it->second, *op, to_publish);
    }
    sync_bus();
    for (const auto& [channel, payload] : to_publish) {
        if (auto st = bus_.publish(channel.topic, channel.encoding, payload); !st) {
            error(connection, channel.topic + ": " + st.error().message());
        } else {
            std::lock_guard lock(mutex_);
            ++published_;
        }
    }
}

void Bridge::handle(Client& client, const ClientOp& op, std::vector<std::pair<ClientChannel, std::string>>& to_publish)
{
    web::Connection& connection = *client.connection;
    // Errors are queued under the lock like any frame; error() would take it again.
    auto refuse = [&](const std::string& message) {
        ++errors_;
        connection.send("", frame(status(Level::kError, message)), false);
    };
    if (const auto* s = std::get_if<Subscribe>(&op)) {
        for (const auto& sub : s->subscriptions) {
            const auto ch = channels_.find(sub.channel_id);
            if (ch == channels_.end()) {
                refuse("subscribe: no channel " + std::to_string(sub.channel_id) + " is advertised");
            } else if (client.subscriptions.count(sub.id) != 0) {
                refuse("subscribe: subscription id " + std::to_string(sub.id) + " is in use");
            } else if (std::any_of(client.subscriptions.begin(), client.subscriptions.end(),
                                   [&](const auto& e) { return e.second == sub.channel_id; })) {
                refuse("subscribe: channel " + std::to_string(sub.channel_id) + " is subscribed already");
            } else {
                client.subscriptions[sub.id] = sub.channel_id;
                subscribed_.notify_all();
                for (const auto& [key, m] : ch->second.cache) {
                    connection.send(slot_of(sub.id, key), frame(message_data(sub.id, m.second, m.first)), true);
                    ++messages_;
                }
            }
        }
    } else if (const auto* u = std::get_if<Unsubscribe>(&op)) {
        for (uint32_t id : u->subscription_ids) {
            if (client.subscriptions.erase(id) == 0) refuse("unsubscribe: no subscription " + std::to_string(id));
        }
    } else if (const auto* a = std::get_if<ClientAdvertise>(&op)) {
        for (const auto& c : a->channels) {
            if (!client.may_publish) {
                refuse("advertise: '" + c.topic + "': publishing needs the access token (connect with ?token=...)");
            } else if (!contains(config_.publish_topics, c.topic)) {
                std::string allowed;
                for (const auto& t : config_.publish_topics) allowed += (allowed.empty() ? "" : ", ") + t;
                refuse("advertise: clients may not publish to '" + c.topic + "' (only to " +
                       (allowed.empty() ? std::string("no topic here") : allowed) + ")");
            } else if (!contains(config_.publish_encodings, c.encoding)) {
                refuse("advertise: '" + c.topic + "': encoding '" + c.encoding + "' is not json or cdr");
            } else if (client.advertised.size() >= kMaxClientChannels && client.advertised.count(c.id) == 0) {
                refuse("advertise: a client may advertise " + std::to_string(kMaxClientChannels) +
                       " channels at most; unadvertise one first");
            } else {
                client.advertised[c.id] = c;
            }
        }
    } else if (const auto* ua = std::get_if<ClientUnadvertise>(&op)) {
        for (uint32_t id : ua->channel_ids) {
            if (client.advertised.erase(id) == 0) refuse("unadvertise: no client channel " + std::to_string(id));
        }
    } else if (const auto* m = std::get_if<ClientMessage>(&op)) {
        const auto c = client.advertised.find(m->channel_id);
        if (c == client.advertised.end()) {
            refuse("message data: client channel " + std::to_string(m->channel_id) + " was not advertised");
        } else {
            to_publish.emplace_back(c->second, m->payload);
        }
    }
}

void Bridge::error(web::Connection& connection, const std::string& message)
{
    {
        std::lock_guard lock(mutex_);
        ++errors_;
    }
    connection.send("", frame(status(Level::kError, message)), false);
}

void Bridge::closed(web::Connection& connection)
{
    {
        std::lock_guard lock(mutex_);
        clients_.erase(&connection);
    }
    sync_bus();
}

void Bridge::sync_bus()
{
    std::lock_guard bus_lock(bus_mutex_);
    std::set<std::string> wanted;
    {
        std::lock_guard lock(mutex_);
        for (const auto& [p, client] : clients_) {
            for (const auto& [sub, id] : client.subscriptions) {
                const auto& sources = channels_.at(id).offer.sources;
                wanted.insert(sources.begin(), sources.end());
            }
        }
    }
    for (auto it = open_.begin(); it != open_.end();) {
        if (wanted.count(*it) == 0) {
            bus_.close(*it);
            it = open_.erase(it);
        } else {
            ++it;
        }
    }
    for (const auto& t : wanted) {
        if (open_.insert(t).second) bus_.open(t);
    }
}

}  // namespace pbi::foxglove
