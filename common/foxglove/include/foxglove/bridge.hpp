// A Foxglove WebSocket server of topics (foxglove/protocol.hpp), as a web::Endpoint: it
// advertises the channels on offer, opens a channel's bus topics while some client is
// subscribed to it, hands each message to every subscriber as binary message data, and
// takes client publishes onto the allowed topics from clients that hold the access token.
// It knows nothing of DDS: the bus side is a BusSide (the service's readers and writer).
//
// Bounded: each client has its own web::Outbox, so a slow client gets the newest message
// per channel and key of a state or stream channel and a bounded queue of events; the
// server caps clients and queued bytes. A replay (time) queues every message in order
// with its time messages, bounded like events. A malformed client message gets a status error
// and the connection goes on.
//
// Thread-safe: offer() from the service's thread, deliver() from middleware threads, the
// Endpoint calls from the server's I/O thread. BusSide calls are made without the
// bridge's lock held and one at a time.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.hpp"
#include "foxglove/protocol.hpp"
#include "web/server.hpp"

namespace pbi::foxglove {

// A channel the bridge can offer (its id is the bridge's to give).
struct Offer {
    Channel channel;
    bool latest_per_key = true;         // a slow client gets the newest per key; false: events queue
    bool cached = false;                // the newest per key is kept and sent to a new subscriber
    std::vector<std::string> sources;   // bus topics it needs open while someone is subscribed
};

// What the bridge asks of the bus.
class BusSide {
public:
    virtual ~BusSide() = default;
    // Starts delivering the topic's samples (Bridge::deliver); stops.
    virtual void open(const std::string& bus_topic) = 0;
    virtual void close(const std::string& bus_topic) = 0;
    // A client's message for an allowed topic, in the encoding it advertised.
    virtual base::Status publish(const std::string& topic, const std::string& encoding, const std::string& payload) = 0;
};

struct BridgeConfig {
    std::string name = "pbi-foxglove";
    std::string access_token;                                  // empty: any client may publish
    std::vector<std::string> publish_topics{"pbi/task/request"};  // what clients may publish to
    std::vector<std::string> publish_encodings{"json", "cdr"};
    std::vector<std::pair<std::string, std::string>> metadata;  // in serverInfo
    bool time = false;                                          // the server sends time (a replay)
};

class Bridge final : public web::Endpoint {
public:
    Bridge(BridgeConfig config, BusSide& bus);
    ~Bridge() override;

    // The channels on offer now: new ones are advertised to every client, vanished ones
    // unadvertised (their subscriptions end). A channel keeps its id for its topic.
    void offer(const std::vector<Offer>& offers);
    // A message of the channel whose topic is `topic`, to every subscriber. `key` tells
    // instances of a keyed topic apart (empty for one).
    void deliver(const std::string& topic, const std::string& key, std::string_view payload, uint64_t receive_ns);
    // A disposed instance: no longer sent to new subscribers.
    void forget(const std::string& topic, const std::string& key);
    // The server's time, to every client (a replay's clock).
    void time(uint64_t ns);

    struct Stats {
        std::size_t clients = 0;
        std::size_t subscriptions = 0;
        uint64_t messages = 0;      // message data frames queued to clients
        uint64_t lost = 0;          // frames clients lost (replaced by newer, or dropped)
        uint64_t errors = 0;        // status errors sent to clients
        uint64_t published = 0;     // client messages written to the bus
        std::size_t queued_bytes = 0;
    };
    Stats stats() const;
    // True once some client is subscribed to something; false at the timeout.
    bool wait_for_subscription(std::chrono::nanoseconds timeout) const;
    // The channels advertised now.
    std::vector<Channel> channels() const;

    void opened(const std::shared_ptr<web::Connection>& client) override;
    void received(web::Connection& client, const std::string& data, bool binary) override;
    void closed(web::Connection& client) override;

private:
    struct Client {
        std::shared_ptr<web::Connection> connection;
        bool may_publish = false;
        std::map<uint32_t, uint32_t> subscriptions;       // subscription id -> channel id
        std::map<uint32_t, ClientChannel> advertised;     // client channel id -> channel
    };
    struct Offered {
        Offer offer;
        std::map<std::string, std::pair<std::string, uint64_t>> cache;  // key -> payload, receive time
    };
    void handle(Client& client, const ClientOp& op, std::vector<std::pair<ClientChannel, std::string>>& to_publish);
    void error(web::Connection& client, const std::string& message);
    void sync_bus();

    const BridgeConfig config_;
    BusSide& bus_;
    const std::string session_id_;
    mutable std::mutex mutex_;
    mutable std::condition_variable subscribed_;       // notified with mutex_ at each subscription
    std::map<uint32_t, Offered> channels_;             // guarded by mutex_, advertised now, by id
    std::map<std::string, uint32_t> ids_;              // guarded by mutex_, topic -> id, kept when unadvertised
    uint32_t next_id_ = 1;                             // guarded by mutex_
    std::map<const web::Connection*, Client> clients_; // guarded by mutex_
    uint64_t messages_ = 0, errors_ = 0, published_ = 0;  // guarded by mutex_
    std::mutex bus_mutex_;                             // one BusSide call at a time
    std::set<std::string> open_;                       // guarded by bus_mutex_: topics opened
};

}  // namespace pbi::foxglove
