// The HTTP and WebSocket server of a web GUI (Boost.Beast on one I/O thread):
//   GET <path>        an asset from the in-memory table ("/" is "/index.html"), else 404
//   GET <ws_path>     upgrade to a WebSocket: the client is attached to the hub, gets the
//                     snapshot, then every update; its text messages go to the handler
// Every WebSocket client has its own bounded Outbox (web/outbox.hpp): a slow browser
// only loses intermediate states and old events, never delays the others, and the
// producers never wait for the network. A vanished browser is found by WebSocket pings
// (Beast's suggested server timeouts) and detached.
//
// Lifetime: the hub is borrowed and must outlive the server; one server per hub
// (stopping detaches every client of the hub). Thread-safe: start/stop from one thread.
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
};

// Called on the server's thread with a client's message; a non-empty return is sent back
// to that client alone (as a frame, e.g. Hub::event_frame("reply", ...)). Must not throw.
using MessageHandler = std::function<std::string(const std::string& client_id, const std::string& text)>;

class Server {
public:
    // Binds and listens at once; throws std::system_error naming the address and port.
    Server(ServerConfig config, Hub& hub, Assets assets, MessageHandler handler);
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

    class Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace pbi::web
