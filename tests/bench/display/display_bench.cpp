// pbi-bench-display [--quick] [--clients N]
// RobotState samples go through DisplayCore (JSON, hub, per-client outboxes) and the
// Beast server to N WebSocket clients (Beast's client, all in one thread of this
// process, over loopback); each client parses every frame and takes the delay from the
// sample's stamp (written just before the core gets it) to its arrival.
//   BENCH display_delay_p50_20 / display_delay_p99_20 N ms   at the robot's 50 Hz
//   BENCH display_update_rate_20 N Hz    flood: states offered as fast as the core takes
//                                         them; distinct states each client receives per s
//                                         (the rest are coalesced: drop-to-latest)
//   BENCH display_delay_p99_20_flood N ms   the delay under that flood
//   BENCH display_ghost_coverage_ms N ms    a suggestion's ghost: Goto + a 2 m x 2 m
//                                           AreaCoverage + GoHome simulated (empty map)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <utility>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "display_service/core.hpp"
#include "display_service/ghost.hpp"
#include <pbi_idl/parameters.hpp>
#include "web/server.hpp"

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace pbi;

namespace {

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct NoOutputs : display_service::Outputs {
    void task(const msg::TaskRequest&) override {}
    void program(const msg::ProgramCommand&) override {}
    void response(const msg::SuggestionResponse&) override {}
};

class Client {
public:
    Client(net::io_context& io, uint16_t port) : ws_(io)
    {
        ws_.next_layer().connect({net::ip::make_address("127.0.0.1"), port});
        ws_.handshake("127.0.0.1", "/ws");
    }
    void start() { read(); }
    std::atomic<bool> recording{false};
    std::vector<double> delays_ms;  // client thread only, read after it stops
    long updates = 0;
    int64_t last_stamp = 0;

private:
    void read()
    {
        ws_.async_read(buf_, [this](beast::error_code ec, std::size_t) {
            if (ec) {
                return;
            }
            const int64_t t = now_ns();
            auto j = nlohmann::json::parse(beast::buffers_to_string(buf_.data()), nullptr, false);
            buf_.consume(buf_.size());
            if (recording && j.is_object() && j.value("ch", "") == "robot/state") {
                const int64_t stamp = j["data"]["stamp"].get<int64_t>();
                if (stamp != last_stamp) {
                    last_stamp = stamp;
                    ++updates;
                    delays_ms.push_back(static_cast<double>(t - stamp) * 1e-6);
                }
            }
            read();
        });
    }
    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buf_;
};

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) {
        return 0;
    }
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct Result {
    double rate_hz;  // mean distinct updates per client per second
    std::vector<double> delays;
};

// Offers states for `seconds`, at `rate_hz` (0: as fast as the core takes them).
Result run(display_service::DisplayCore& core, std::vector<std::unique_ptr<Client>>& clients, double seconds, double rate_hz)
{
    for (auto& c : clients) {
        c->delays_ms.clear();
        c->updates = 0;
        c->recording = true;
    }
    msg::RobotState s;
    s.robot_id("cye");
    s.active_primitive("Goto");
    s.battery(0.9);
    const auto t0 = std::chrono::steady_clock::now();
    const auto end = t0 + std::chrono::duration<double>(seconds);
    long i = 0;
    for (auto next = t0; std::chrono::steady_clock::now() < end; ++i) {
        if (rate_hz > 0) {
            next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1 / rate_hz));
            std::this_thread::sleep_until(next);
        }
        s.pose().x(0.001 * static_cast<double>(i));
        s.pose().theta(0.01 * static_cast<double>(i % 600));
        s.velocity().vx(0.3);
        s.stamp(now_ns());
        core.on_robot_state(s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the last frames land
    Result r{0, {}};
    for (auto& c : clients) {
        c->recording = false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (auto& c : clients) {
        r.rate_hz += static_cast<double>(c->updates) / seconds / static_cast<double>(clients.size());
        r.delays.insert(r.delays.end(), c->delays_ms.begin(), c->delays_ms.end());
    }
    std::printf("  offered %ld states in %.1f s (%.0f Hz); each client received %.0f Hz; delay p50 %.2f ms p99 %.2f ms\n", i,
                seconds, static_cast<double>(i) / seconds, r.rate_hz, percentile(r.delays, 0.5), percentile(r.delays, 0.99));
    return r;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App cli{"pbi-bench-display: robot state through pbi-display's core and server to N WebSocket clients"};
    bool quick = false;
    int n = 20;
    cli.add_flag("--quick", quick, "a short run (seconds)");
    cli.add_option("--clients", n, "WebSocket clients")->check(CLI::Range(1, 1000));
    CLI11_PARSE(cli, argc, argv);
    const double seconds = quick ? 1.5 : 8;

    // The ghost of a typical program remainder, on the worker thread in pbi-display.
    const auto g0 = std::chrono::steady_clock::now();
    msg::Pose2 start;
    const auto ghost = display_service::simulate_ghost(
        nullptr, start,
        {msg::primitive_call("Goto", {msg::point_parameter("position", 1.0, 1.0)}),
         msg::primitive_call("AreaCoverage", {msg::point_parameter("p0", 1.0, 1.0), msg::point_parameter("p1", 3.0, 3.0)}),
         msg::primitive_call("GoHome")},
        {.max_time = 600});
    const double ghost_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - g0).count();
    std::printf("ghost: %zu steps, %.0f s simulated, complete %d, %.1f ms\n", ghost.steps.size(), ghost.duration,
                ghost.complete ? 1 : 0, ghost_ms);

    web::Hub hub;
    NoOutputs out;
    display_service::DisplayConfig cfg;
    cfg.max_state_rate_hz = 0;  // every sample, so that the figures are the pipeline's own
    display_service::DisplayCore core(cfg, hub, out, now_ns, "bench");
    web::ServerConfig sc;
    sc.address = "127.0.0.1";
    sc.port = 0;
    web::Server server(sc, hub, {}, [](const std::string&, const std::string&) { return std::string(); });
    server.start();

    net::io_context io;
    std::vector<std::unique_ptr<Client>> clients;
    for (int i = 0; i < n; ++i) {
        clients.push_back(std::make_unique<Client>(io, server.port()));
        clients.back()->start();
    }
    auto guard = net::make_work_guard(io);
    std::thread client_thread([&] { io.run(); });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (hub.clients() < static_cast<std::size_t>(n)) {
        if (std::chrono::steady_clock::now() > deadline) {
            std::fprintf(stderr, "pbi-bench-display: only %zu of %d clients attached after 20 s\n", hub.clients(), n);
            guard.reset();
            io.stop();
            client_thread.join();
            return 1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::printf("pbi-bench-display: %d WebSocket clients, %s\n", n, quick ? "quick" : "full");
    std::printf("robot rate (50 Hz):\n");
    const Result robot = run(core, clients, seconds, 50);
    std::printf("flood:\n");
    const Result flood = run(core, clients, seconds, 0);

    server.stop();
    guard.reset();
    io.stop();
    client_thread.join();
    const std::string suffix = "_" + std::to_string(n);
    std::printf("BENCH display_delay_p50%s %.3f ms\n", suffix.c_str(), percentile(robot.delays, 0.5));
    std::printf("BENCH display_delay_p99%s %.3f ms\n", suffix.c_str(), percentile(robot.delays, 0.99));
    std::printf("BENCH display_update_rate%s %.0f Hz\n", suffix.c_str(), flood.rate_hz);
    std::printf("BENCH display_delay_p99%s_flood %.3f ms\n", suffix.c_str(), percentile(flood.delays, 0.99));
    std::printf("BENCH display_ghost_coverage_ms %.1f ms\n", ghost_ms);
    return 0;
}
