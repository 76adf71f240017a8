// The server against Beast's own WebSocket and HTTP clients, over loopback.
#include "web/server.hpp"

#include <utility>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pbi::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using json = nlohmann::json;
using namespace std::chrono_literals;

class Client {
public:
    explicit Client(uint16_t port, int receive_buffer = 0, const std::string& target = "/ws",
                    const std::string& subprotocol = "")
    {
        auto& sock = ws_.next_layer().socket();
        sock.open(tcp::v4());
        if (receive_buffer > 0) {
            sock.set_option(net::socket_base::receive_buffer_size(receive_buffer));
        }
        sock.connect({net::ip::make_address("127.0.0.1"), port});
        if (!subprotocol.empty()) {
            ws_.set_option(websocket::stream_base::decorator(
                [subprotocol](websocket::request_type& req) { req.set(http::field::sec_websocket_protocol, subprotocol); }));
        }
        ws_.handshake(response_, "127.0.0.1", target);
    }
    // The raw next frame and whether it was binary, or nullopt after `timeout`.
    std::optional<std::pair<std::string, bool>> read_raw(std::chrono::milliseconds timeout)
    {
        beast::flat_buffer b;
        bool done = false;
        beast::error_code ec;
        ws_.async_read(b, [&](beast::error_code e, std::size_t) { ec = e, done = true; });
        io_.restart();
        io_.run_for(timeout);
        if (!done || ec) {
            return std::nullopt;
        }
        return std::pair{beast::buffers_to_string(b.data()), ws_.got_binary()};
    }
    void send_binary(const std::string& data)
    {
        ws_.binary(true);
        ws_.write(net::buffer(data));
        ws_.text(true);
    }
    const websocket::response_type& response() const { return response_; }
    // The next frame as JSON, or nullopt after `timeout`.
    std::optional<json> read(std::chrono::milliseconds timeout)
    {
        auto raw = read_raw(timeout);
        if (!raw) {
            return std::nullopt;
        }
        return json::parse(raw->first);
    }
    // Reads until pred(frame); the frames read on the way are dropped.
    std::optional<json> until(const std::function<bool(const json&)>& pred, std::chrono::milliseconds timeout)
    {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < end) {
            auto f = read(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()));
            if (!f) {
                return std::nullopt;
            }
            if (pred(*f)) {
                return f;
            }
        }
        return std::nullopt;
    }
    void send(const std::string& text) { ws_.write(net::buffer(text)); }

private:
    net::io_context io_;
    websocket::stream<beast::tcp_stream> ws_{io_};
    websocket::response_type response_;
};

std::pair<int, std::string> get(uint16_t port, const std::string& target)
{
    net::io_context io;
    beast::tcp_stream s(io);
    s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(s, req);
    beast::flat_buffer b;
    http::response<http::string_body> res;
    http::read(s, b, res);
    return {static_cast<int>(res.result_int()), res.body()};
}

struct WebServer : ::testing::Test {
    Hub hub;
    std::unique_ptr<Server> server;
    std::vector<std::pair<std::string, std::string>> messages;
    std::mutex m;
    void SetUp() override
    {
        ServerConfig c;
        c.address = "127.0.0.1";
        c.port = 0;
        c.event_limit = 8;
        server = std::make_unique<Server>(c, hub, Assets{{"/index.html", {"text/html", "<p>hi</p>"}}},
                                          [this](const std::string& id, const std::string& text) {
                                              std::lock_guard lock(m);
                                              messages.emplace_back(id, text);
                                              return Hub::event_frame("reply", json{{"echo", text}}.dump());
                                          });
        server->start();
    }
};

TEST_F(WebServer, ServesAssetsAndRefusesUnknownPaths)
{
    EXPECT_EQ(get(server->port(), "/"), (std::pair<int, std::string>{200, "<p>hi</p>"}));
    EXPECT_EQ(get(server->port(), "/index.html?x=1").first, 200);
    EXPECT_EQ(get(server->port(), "/secret").first, 404);
}

TEST_F(WebServer, TwoClientsSeeEveryUpdateAndALateOneTheSnapshot)
{
    Client a(server->port()), b(server->port());
    auto ha = a.read(5s), hb = b.read(5s);
    ASSERT_TRUE(ha && hb);
    EXPECT_EQ((*ha)["ch"], "hello");
    EXPECT_NE((*ha)["data"]["client"], (*hb)["data"]["client"]);
    hub.set_state("robot/state", "cye", R"({"x":1.5})");
    for (Client* c : {&a, &b}) {
        auto f = c->read(5s);
        ASSERT_TRUE(f);
        EXPECT_EQ((*f)["data"]["x"], 1.5);
    }
    hub.event("speech", R"({"w":"go"})");
    Client late(server->port());
    EXPECT_EQ((*late.read(5s))["ch"], "hello");
    EXPECT_EQ((*late.read(5s))["data"]["x"], 1.5);
    EXPECT_EQ((*late.read(5s))["data"]["w"], "go");
    EXPECT_EQ(server->clients(), 3u);
}

TEST_F(WebServer, MessagesReachTheHandlerAndTheReplyOnlyTheSender)
{
    Client a(server->port()), b(server->port());
    const std::string ida = (*a.read(5s))["data"]["client"];
    b.read(5s);
    a.send(R"({"op":"goto"})");
    auto r = a.read(5s);
    ASSERT_TRUE(r);
    EXPECT_EQ((*r)["ch"], "reply");
    EXPECT_EQ((*r)["data"]["echo"], R"({"op":"goto"})");
    EXPECT_FALSE(b.read(300ms));  // nothing for b
    std::lock_guard lock(m);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].first, ida);
}

// A browser that never reads does not hold anyone up: producers never wait, and the
// reading client gets the newest state even while the other's socket is full.
TEST_F(WebServer, AStalledClientDoesNotDelayTheOthers)
{
    Client stalled(server->port(), 4096);
    Client live(server->port());
    ASSERT_TRUE(live.read(5s));
    const std::string pad(64 * 1024, 'x');
    for (int i = 0; i < 400; ++i) {
        hub.set_state("robot/state", "cye", json{{"i", i}, {"pad", pad}}.dump());
        if (i % 10 == 0) {
            hub.event("speech", json{{"e", i}}.dump());
        }
    }
    auto last = live.until([](const json& f) { return f["ch"] == "robot/state" && f["data"]["i"] == 399; }, 20s);
    EXPECT_TRUE(last) << "the live client never got the newest state";
    EXPECT_EQ(server->clients(), 2u);
}

// An endpoint of its own: it greets each client in binary, echoes what it gets as text
// with its kind, and forgets a client when it closes.
struct EchoEndpoint final : Endpoint {
    std::mutex m;
    std::vector<std::string> targets;
    std::size_t open = 0;
    void opened(const std::shared_ptr<Connection>& c) override
    {
        std::lock_guard lock(m);
        targets.push_back(c->target());
        ++open;
        clients[c.get()] = c;
        c->send("", std::make_shared<const std::string>(std::string("\x01\x00hi", 4)), true);
    }
    void received(Connection& c, const std::string& data, bool binary) override
    {
        c.send("", std::make_shared<const std::string>((binary ? "binary:" : "text:") + data), false);
    }
    void closed(Connection& c) override
    {
        std::lock_guard lock(m);
        --open;
        clients.erase(&c);
    }
    std::map<Connection*, std::shared_ptr<Connection>> clients;
};

TEST(WebServerEndpoint, AgreesTheSubprotocolSendsAndReceivesBinaryAndRefusesTheClientOverTheLimit)
{
    EchoEndpoint endpoint;
    ServerConfig c;
    c.port = 0;
    c.ws_path = "/";
    c.subprotocol = "foxglove.websocket.v1";
    c.max_clients = 1;
    Server server(c, endpoint, {});
    server.start();
    {
        Client a(server.port(), 0, "/?token=abc", "foxglove.websocket.v1");
        EXPECT_EQ(a.response()[http::field::sec_websocket_protocol], "foxglove.websocket.v1");
        auto hi = a.read_raw(5s);
        ASSERT_TRUE(hi);
        EXPECT_EQ(hi->first, std::string("\x01\x00hi", 4));
        EXPECT_TRUE(hi->second);
        a.send_binary(std::string("\x02\x00", 2));
        auto echo = a.read_raw(5s);
        ASSERT_TRUE(echo);
        EXPECT_EQ(echo->first, std::string("binary:\x02\x00", 9));
        EXPECT_FALSE(echo->second);
        EXPECT_THROW(Client(server.port(), 0, "/", "foxglove.websocket.v1"), boost::system::system_error);
        EXPECT_EQ(server.refused_clients(), 1u);
        {
            std::lock_guard lock(endpoint.m);
            EXPECT_EQ(endpoint.targets, std::vector<std::string>{"/?token=abc"});
            EXPECT_EQ(endpoint.open, 1u);
        }
        server.stop();  // the endpoint hears of the client still open
        EXPECT_EQ(endpoint.open, 0u);
    }
}

}  // namespace
}  // namespace pbi::web
