// The HTTP and WebSocket server of a web GUI or bridge (Boost.Beast on one I/O thread):
//   GET <path>        an asset from the in-memory table ("/" is "/index.html"), else 404
//   GET <ws_path>     upgrade to a WebSocket, handed to an Endpoint: the GUI's is a Hub
//                     (every client gets the snapshot, then every update, and its text
//                     messages go to the handler); a protocol of its own (the Foxglove
//                     bridge) implements Endpoint and talks to each Connection
// Every WebSocket client has its own bounded Outbox (web/outbox.hpp): a slow client
// only loses intermediate states and old events, never delays the others, and the
// producers never wait for the network. A vanished client is found by WebSocket pings
// (Beast's suggested server timeouts) and detached.
//
// Lifetime: the hub or endpoint is borrowed and must outlive the server; one server per
// hub (stopping detaches every client of the hub). Thread-safe: start/stop from one thread.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "web/hub.hpp"

namespace pbi::web {

struct Asset {
    std::string content_type;  // e.g. "text/html; charset=utf-8"
    std::string body;
};
using Assets = std::map<std::string, Asset>;  // by URL path, e.g. "/app.js"

struct ServerConfig {
    std::string address = "127.0.0.1"; // interface to listen on: loopback only; 0.0.0.0 every one
    uint16_t port = 8080;              // 0: any free port (see Server::port)
    std::string ws_path = "/ws";
    std::size_t event_limit = 256;     // events waiting per client before the oldest drops
    std::size_t max_message = 65536;   // bytes, the largest message a browser may send
    std::string client_prefix = "gui"; // client ids are "<prefix>-<n>"
    std::size_t byte_limit = 0;        // bytes of events waiting per client; 0: count only
    std::size_t max_clients = 0;       // WebSocket clients at once (more are refused); 0: any
    std::string subprotocol;           // Sec-WebSocket-Protocol to agree (e.g. "foxglove.websocket.v1")
};

// One WebSocket client, as an Endpoint sees it. send() may be called from any thread.
class Connection {
public:
    virtual ~Connection() = default;
    virtual const std::string& id() const = 0;
    // The request target it connected with, query included ("/?token=...").
    virtual const std::string& target() const = 0;
    // Queues a frame: with a slot, it replaces a waiting frame of the same slot.
    virtual void send(const std::string& slot, Frame frame, bool binary) = 0;
    // Bytes waiting in its outbox, and frames it lost (coalesced states, dropped events).
    virtual std::size_t queued_bytes() const = 0;
    virtual std::size_t lost() const = 0;
};

// What a WebSocket path does with its clients; called on the server's I/O thread, and
// must not throw.
class Endpoint {
public:
    virtual ~Endpoint() = default;
    virtual void opened(const std::shared_ptr<Connection>& client) = 0;
    virtual void received(Connection& client, const std::string& data, bool binary) = 0;
    virtual void closed(Connection& client) = 0;
};

// Called on the server's thread with a client's message; a non-empty return is sent back
// to that client alone (as a frame, e.g. Hub::event_frame("reply", ...)). Must not throw.
using MessageHandler = std::function<std::string(const std::string& client_id, const std::string& text)>;

class Server {
public:
    // Binds and listens at once; throws std::system_error naming the address and port.
    Server(ServerConfig config, Hub& hub, Assets assets, MessageHandler handler);
    Server(ServerConfig config, Endpoint& endpoint, Assets assets);
    ~Server();  // stop()
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    // Starts the I/O thread.
    void start();
    // Closes every connection and joins the I/O thread. Idempotent.
    void stop();

    uint16_t port() const;
    // WebSocket clients connected now.
    std::size_t clients() const;
    // Upgrades refused because max_clients were connected.
    std::size_t refused_clients() const;

    class Impl;

private:
    Hub* hub_ = nullptr;                      // when constructed with one
    std::unique_ptr<Endpoint> hub_endpoint_;  // the Hub's
    std::unique_ptr<Impl> impl_;
};

}  // namespace pbi::web
