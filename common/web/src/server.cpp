#include "web/server.hpp"

#include <atomic>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it
#include <mutex>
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
    Impl(ServerConfig c, Hub& h, Assets a, MessageHandler m)
        : config(std::move(c)), hub(h), assets(std::move(a)), handler(std::move(m)), acceptor(io)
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
    const ServerConfig config;
    Hub& hub;
    const Assets assets;
    const MessageHandler handler;
    net::io_context io{1};
    tcp::acceptor acceptor;
    std::thread thread;
    bool running = false;
};

namespace {

class WsSession : public Sink, public std::enable_shared_from_this<WsSession> {
public:
    WsSession(tcp::socket socket, Server::Impl& srv)
        : ws_(std::move(socket)), srv_(srv), outbox_(srv.config.event_limit),
          id_(srv.config.client_prefix + "-" + std::to_string(srv.next_id++))
    {
    }

    void run(http::request<http::string_body> req)
    {
        ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
        ws_.read_message_max(srv_.config.max_message);
        ws_.text(true);
        ws_.async_accept(req, [self = shared_from_this()](error_code ec) {
            if (ec) {
                return;
            }
            ++self->srv_.connected;
            self->counted_ = true;
            self->srv_.hub.attach(self, self->id_);
            self->read();
        });
    }

    ~WsSession() override
    {
        if (counted_) {
            --srv_.connected;
        }
    }

    void deliver(const std::string& slot, Frame frame) override
    {
        std::lock_guard lock(mutex_);
        if (closed_) {
            return;
        }
        if (slot.empty()) {
            outbox_.push_event(std::move(frame));
        } else {
            outbox_.push_state(slot, std::move(frame));
        }
        if (!writing_) {
            writing_ = true;
            net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
        }
    }

private:
    void write_next()
    {
        {
            std::lock_guard lock(mutex_);
            auto f = outbox_.pop();
            if (!f || closed_) {
                writing_ = false;
                return;
            }
            current_ = std::move(*f);
        }
        ws_.async_write(net::buffer(*current_), [self = shared_from_this()](error_code ec, std::size_t) {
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
            std::string text = beast::buffers_to_string(self->buffer_.data());
            self->buffer_.consume(self->buffer_.size());
            std::string reply = self->srv_.handler(self->id_, text);
            if (!reply.empty()) {
                self->deliver("", std::make_shared<const std::string>(std::move(reply)));
            }
            self->read();
        });
    }

    void close()
    {
        {
            std::lock_guard lock(mutex_);
            if (closed_) {
                return;
            }
            closed_ = true;
        }
        srv_.hub.detach(this);
    }

    websocket::stream<beast::tcp_stream> ws_;
    Server::Impl& srv_;
    beast::flat_buffer buffer_;
    std::mutex mutex_;
    Outbox outbox_;        // guarded by mutex_
    bool writing_ = false; // guarded by mutex_: a write_next chain is under way
    bool closed_ = false;  // guarded by mutex_
    Frame current_;        // the frame being written (I/O thread only)
    const std::string id_;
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
        std::string target(req_.target());
        if (auto q = target.find('?'); q != std::string::npos) {
            target.resize(q);
        }
        if (websocket::is_upgrade(req_) && target == srv_.config.ws_path) {
            stream_.expires_never();
            std::make_shared<WsSession>(stream_.release_socket(), srv_)->run(std::move(req_));
            return;
        }
        if (target == "/") {
            target = "/index.html";
        }
        auto res = std::make_shared<http::response<http::string_body>>();
        res->version(req_.version());
        res->keep_alive(req_.keep_alive());
        res->set(http::field::server, "pbi-web");
        const auto it = srv_.assets.find(target);
        if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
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
    : impl_(std::make_unique<Impl>(std::move(config), hub, std::move(assets), std::move(handler)))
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
    impl_->hub.detach_all();
}

uint16_t Server::port() const
{
    return impl_->acceptor.local_endpoint().port();
}

std::size_t Server::clients() const
{
    return impl_->connected.load();
}

}  // namespace pbi::web
