#include "web/server.hpp"

#include <atomic>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it
#include <map>
#include <mutex>
#include <string_view>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace pbi::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using error_code = boost::system::error_code;

class Server::Impl {
public:
    Impl(ServerConfig c, Endpoint& e, Assets a) : config(std::move(c)), endpoint(e), assets(std::move(a)), acceptor(io)
    {
        error_code ec;
        const auto addr = net::ip::make_address(config.address, ec);
        if (ec) {
            throw std::system_error(ec, "web server: bad listen address '" + config.address + "'");
        }
        const tcp::endpoint ep(addr, config.port);
        acceptor.open(ep.protocol());
        acceptor.set_option(net::socket_base::reuse_address(true));
        acceptor.bind(ep, ec);
        if (ec) {
            throw std::system_error(ec, "web server: cannot listen on " + config.address + ":" + std::to_string(config.port));
        }
        acceptor.listen(net::socket_base::max_listen_connections);
    }

    void accept();

    std::atomic<uint64_t> next_id{1};
    std::atomic<std::size_t> connected{0};  // declared before io: sessions die with io's handlers
    std::atomic<std::size_t> refused{0};
    const ServerConfig config;
    Endpoint& endpoint;
    const Assets assets;
    net::io_context io{1};
    tcp::acceptor acceptor;
    std::thread thread;
    bool running = false;
    std::mutex sessions_mutex;
    std::map<Connection*, std::weak_ptr<Connection>> sessions;  // open WebSockets, guarded by sessions_mutex
};

namespace {

// The GUI's endpoint: every client is a Sink of the hub, its messages go to the handler.
class HubEndpoint final : public Endpoint {
public:
    HubEndpoint(Hub& hub, MessageHandler handler) : hub_(hub), handler_(std::move(handler)) {}

    void opened(const std::shared_ptr<Connection>& client) override
    {
        auto sink = std::make_shared<ConnectionSink>(client);
        {
            std::lock_guard lock(mutex_);
            sinks_[client.get()] = sink;
        }
        hub_.attach(sink, client->id());
    }
    void received(Connection& client, const std::string& data, bool) override
    {
        std::string reply = handler_(client.id(), data);
        if (!reply.empty()) {
            client.send("", std::make_shared<const std::string>(std::move(reply)), false);
        }
    }
    void closed(Connection& client) override
    {
        std::shared_ptr<Sink> sink;
        {
            std::lock_guard lock(mutex_);
            auto it = sinks_.find(&client);
            if (it == sinks_.end()) return;
            sink = std::move(it->second);
            sinks_.erase(it);
        }
        hub_.detach(sink.get());
    }

private:
    struct ConnectionSink final : Sink {
        explicit ConnectionSink(std::shared_ptr<Connection> c) : client(std::move(c)) {}
        void deliver(const std::string& slot, Frame frame) override { client->send(slot, std::move(frame), false); }
        std::shared_ptr<Connection> client;
    };
    Hub& hub_;
    const MessageHandler handler_;
    std::mutex mutex_;
    std::map<const Connection*, std::shared_ptr<Sink>> sinks_;  // guarded by mutex_
};

// True when a Sec-WebSocket-Protocol list ("a, b") offers `wanted`.
bool offers(std::string_view list, std::string_view wanted)
{
    while (!list.empty()) {
        const auto comma = list.find(',');
        std::string_view item = list.substr(0, comma);
        while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
        while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
        if (item == wanted) return true;
        if (comma == std::string_view::npos) break;
        list.remove_prefix(comma + 1);
    }
    return false;
}

class WsSession : public Connection, public std::enable_shared_from_this<WsSession> {
public:
    WsSession(tcp::socket socket, Server::Impl& srv, std::string target)
        : ws_(std::move(socket)), srv_(srv), outbox_(srv.config.event_limit, srv.config.byte_limit),
          id_(srv.config.client_prefix + "-" + std::to_string(srv.next_id++)), target_(std::move(target))
    {
    }

    void run(http::request<http::string_body> req)
    {
        ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
        const std::string& protocol = srv_.config.subprotocol;
        if (!protocol.empty() && offers(std::string(req[http::field::sec_websocket_protocol]), protocol)) {
            ws_.set_option(websocket::stream_base::decorator(
                [protocol](websocket::response_type& res) { res.set(http::field::sec_websocket_protocol, protocol); }));
        }
        ws_.read_message_max(srv_.config.max_message);
        ws_.text(true);
        ws_.async_accept(req, [self = shared_from_this()](error_code ec) {
            if (ec) {
                return;
            }
            ++self->srv_.connected;
            self->counted_ = true;
            {
                std::lock_guard lock(self->srv_.sessions_mutex);
                self->srv_.sessions[self.get()] = self;
            }
            self->srv_.endpoint.opened(self);
            self->read();
        });
    }

    ~WsSession() override
    {
        if (counted_) {
            --srv_.connected;
        }
    }

    const std::string& id() const override { return id_; }
    const std::string& target() const override { return target_; }

    void send(const std::string& slot, Frame frame, bool binary) override
    {
        std::lock_guard lock(mutex_);
        if (closed_) {
            return;
        }
        if (slot.empty()) {
            outbox_.push_event(std::move(frame), binary);
        } else {
            outbox_.push_state(slot, std::move(frame), binary);
        }
        if (!writing_) {
            writing_ = true;
            net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
        }
    }

    std::size_t queued_bytes() const override
    {
        std::lock_guard lock(mutex_);
        return outbox_.bytes();
    }
    std::size_t lost() const override
    {
        std::lock_guard lock(mutex_);
        return outbox_.coalesced() + outbox_.dropped();
    }

private:
    void write_next()
    {
        {
            std::lock_guard lock(mutex_);
            auto out = outbox_.pop();
            if (!out || closed_) {
                writing_ = false;
                return;
            }
            current_ = std::move(*out);
        }
        ws_.binary(current_.binary);
        ws_.async_write(net::buffer(*current_.frame), [self = shared_from_this()](error_code ec, std::size_t) {
            if (ec) {
                self->close();
                return;
            }
            self->write_next();
        });
    }

    void read()
    {
        ws_.async_read(buffer_, [self = shared_from_this()](error_code ec, std::size_t) {
            if (ec) {
                self->close();
                return;
            }
            const std::string data = beast::buffers_to_string(self->buffer_.data());
            self->buffer_.consume(self->buffer_.size());
            self->srv_.endpoint.received(*self, data, self->ws_.got_binary());
            self->read();
        });
    }

public:
    // Tells the endpoint once; also called by Server::stop for the sessions still open.
    void close()
    {
        {
            std::lock_guard lock(mutex_);
            if (closed_) {
                return;
            }
            closed_ = true;
        }
        {
            std::lock_guard lock(srv_.sessions_mutex);
            srv_.sessions.erase(this);
        }
        srv_.endpoint.closed(*this);
    }

private:
    websocket::stream<beast::tcp_stream> ws_;
    Server::Impl& srv_;
    beast::flat_buffer buffer_;
    mutable std::mutex mutex_;
    Outbox outbox_;        // guarded by mutex_
    bool writing_ = false; // guarded by mutex_: a write_next chain is under way
    bool closed_ = false;  // guarded by mutex_
    Outgoing current_;     // the frame being written (I/O thread only)
    const std::string id_;
    const std::string target_;
    bool counted_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(tcp::socket socket, Server::Impl& srv) : stream_(std::move(socket)), srv_(srv) {}

    void read()
    {
        req_ = {};
        stream_.expires_after(std::chrono::seconds(30));
        http::async_read(stream_, buffer_, req_, [self = shared_from_this()](error_code ec, std::size_t) {
            self->on_read(ec);
        });
    }

private:
    void on_read(error_code ec)
    {
        if (ec) {
            if (ec == http::error::end_of_stream) {
                stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
            }
            return;
        }
        const std::string full_target(req_.target());
        std::string target = full_target.substr(0, full_target.find('?'));
        if (websocket::is_upgrade(req_) && target == srv_.config.ws_path) {
            if (srv_.config.max_clients == 0 || srv_.connected.load() < srv_.config.max_clients) {
                stream_.expires_never();
                std::make_shared<WsSession>(stream_.release_socket(), srv_, full_target)->run(std::move(req_));
                return;
            }
            ++srv_.refused;
        }
        if (target == "/") {
            target = "/index.html";
        }
        auto res = std::make_shared<http::response<http::string_body>>();
        res->version(req_.version());
        res->keep_alive(req_.keep_alive());
        res->set(http::field::server, "pbi-web");
        const auto it = srv_.assets.find(target);
        if (websocket::is_upgrade(req_) && target == srv_.config.ws_path) {
            res->result(http::status::service_unavailable);
            res->set(http::field::content_type, "text/plain");
            res->body() = "too many clients: " + std::to_string(srv_.config.max_clients) + " are connected\n";
        } else if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
            res->result(http::status::method_not_allowed);
            res->set(http::field::content_type, "text/plain");
            res->body() = "only GET\n";
        } else if (it == srv_.assets.end()) {
            res->result(http::status::not_found);
            res->set(http::field::content_type, "text/plain");
            res->body() = "not found: " + target + "\n";
        } else {
            res->result(http::status::ok);
            res->set(http::field::content_type, it->second.content_type);
            res->set(http::field::cache_control, "no-cache");
            if (req_.method() == http::verb::get) {
                res->body() = it->second.body;
            }
        }
        res->prepare_payload();
        http::async_write(stream_, *res, [self = shared_from_this(), res](error_code wec, std::size_t) {
            if (wec) {
                return;
            }
            if (res->need_eof()) {
                error_code sec;
                self->stream_.socket().shutdown(tcp::socket::shutdown_send, sec);
                return;
            }
            self->read();
        });
    }

    beast::tcp_stream stream_;
    Server::Impl& srv_;
    beast::flat_buffer buffer_;
    http::request<http::string_body> req_;
};

}  // namespace

void Server::Impl::accept()
{
    acceptor.async_accept(net::make_strand(io), [this](error_code ec, tcp::socket socket) {
        if (ec == net::error::operation_aborted) {
            return;
        }
        if (!ec) {
            error_code nec;
            socket.set_option(tcp::no_delay(true), nec);
            std::make_shared<HttpSession>(std::move(socket), *this)->read();
        }
        accept();
    });
}

Server::Server(ServerConfig config, Hub& hub, Assets assets, MessageHandler handler)
    : hub_(&hub), hub_endpoint_(std::make_unique<HubEndpoint>(hub, std::move(handler))),
      impl_(std::make_unique<Impl>(std::move(config), *hub_endpoint_, std::move(assets)))
{
}

Server::Server(ServerConfig config, Endpoint& endpoint, Assets assets)
    : impl_(std::make_unique<Impl>(std::move(config), endpoint, std::move(assets)))
{
}

Server::~Server()
{
    stop();
}

void Server::start()
{
    if (impl_->running) {
        return;
    }
    impl_->running = true;
    impl_->accept();
    impl_->thread = std::thread([this] { impl_->io.run(); });
}

void Server::stop()
{
    if (!impl_->running) {
        return;
    }
    impl_->running = false;
    impl_->io.stop();
    impl_->thread.join();
    // The endpoint lets go of every session before the I/O context they live on goes.
    std::vector<std::shared_ptr<Connection>> open;
    {
        std::lock_guard lock(impl_->sessions_mutex);
        for (auto& [p, w] : impl_->sessions) {
            if (auto c = w.lock()) open.push_back(std::move(c));
        }
    }
    for (auto& c : open) {
        static_cast<WsSession&>(*c).close();
    }
    if (hub_ != nullptr) {
        hub_->detach_all();
    }
}

uint16_t Server::port() const
{
    return impl_->acceptor.local_endpoint().port();
}

std::size_t Server::clients() const
{
    return impl_->connected.load();
}

std::size_t Server::refused_clients() const
{
    return impl_->refused.load();
}

}  // namespace pbi::web
