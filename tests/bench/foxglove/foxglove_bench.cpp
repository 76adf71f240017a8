// pbi-bench-foxglove [--quick] [--seconds S]
// Robot states at 50 Hz, written here with their stamp set just before the write, go
// over the bus to pbi-foxglove (its own process) and on to N WebSocket clients of the
// Foxglove protocol (Beast, one thread of this process, over loopback) subscribed to
// every channel the bridge offers (the raw topic and the derived scene and transforms).
// Each client decodes the robot state's CDR and takes the delay from the stamp to its
// arrival. The baseline, in the same run: `pbi topic echo pbi/robot/state`, the delay
// to each JSON line it prints.
//   BENCH foxglove_delay_p50_<N> / foxglove_delay_p99_<N>   ms, N = 1, 5, 20 clients
//   BENCH foxglove_cpu_<N>                                   % of one core, pbi-foxglove
//   BENCH foxglove_clients_served_<N>                        clients that got the stream
//   BENCH echo_delay_p50 / echo_delay_p99                    ms, pbi topic echo
//   BENCH foxglove_delay_p99_20_ratio_vs_echo                x
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bus/bus.hpp"
#include "foxglove/protocol.hpp"
#include "must.hpp"
#include "process.hpp"

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using json = nlohmann::json;
using namespace pbi;
using namespace std::chrono_literals;

namespace {

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Notified when a client gets its first robot state (readiness of a phase).
std::mutex served_mutex;
std::condition_variable served_cv;

// A Foxglove client: subscribes to every advertised channel; times the robot states.
class Client {
public:
    Client(net::io_context& io, uint16_t port) : ws_(io)
    {
        ws_.next_layer().connect({net::ip::make_address("127.0.0.1"), port});
        ws_.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
            req.set(http::field::sec_websocket_protocol, std::string(foxglove::kSubprotocol));
        }));
        ws_.handshake("127.0.0.1", "/");
        read();
    }
    std::atomic<bool> recording{false};
    std::atomic<long> states{0};  // robot states received, recording or not
    std::vector<double> delays_ms;  // client thread only; read after recording stops

private:
    void read()
    {
        ws_.async_read(buf_, [this](beast::error_code ec, std::size_t) {
            if (ec) return;
            const int64_t t = now_ns();
            const std::string data = beast::buffers_to_string(buf_.data());
            buf_.consume(buf_.size());
            if (ws_.got_binary()) {
                on_binary(data, t);
            } else {
                on_text(data);
            }
            read();
        });
    }
    void on_text(const std::string& text)
    {
        const json j = json::parse(text, nullptr, false);
        if (!j.is_object() || j.value("op", "") != "advertise") return;
        json subs = json::array();
        for (const auto& c : j["channels"]) {
            const uint32_t id = next_sub_++;
            subs.push_back({{"id", id}, {"channelId", c["id"]}});
            if (c["topic"] == bus::topics::kRobotState.name) state_sub_ = id;
        }
        out_.push_back(json{{"op", "subscribe"}, {"subscriptions", subs}}.dump());
        if (out_.size() == 1) write();
    }
    void on_binary(const std::string& data, int64_t t)
    {
        if (data.size() < 13 || data[0] != 1) return;
        uint32_t sub = 0;
        for (int i = 0; i < 4; ++i) sub |= static_cast<uint32_t>(static_cast<unsigned char>(data[1 + i])) << (8 * i);
        if (sub != state_sub_) return;
        if (!bus::decode(bus::type_ops<msg::RobotState>(), &state_, data.data() + 13, data.size() - 13)) return;
        if (states++ == 0) {
            std::lock_guard lock(served_mutex);
            served_cv.notify_all();
        }
        if (recording) delays_ms.push_back(static_cast<double>(t - state_.stamp()) * 1e-6);
    }
    void write()
    {
        ws_.text(true);
        ws_.async_write(net::buffer(out_.front()), [this](beast::error_code ec, std::size_t) {
            if (ec) return;
            out_.erase(out_.begin());
            if (!out_.empty()) write();
        });
    }
    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buf_;
    std::vector<std::string> out_;
    uint32_t next_sub_ = 1;
    uint32_t state_sub_ = 0;
    msg::RobotState state_;
};

int failed(const char* why)
{
    std::fprintf(stderr, "pbi-bench-foxglove: %s\n", why);
    return 1;
}

// CPU seconds (user + system) a process has used.
double cpu_seconds(int pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream fields(s.substr(s.rfind(')') + 2));
    std::string f;
    double utime = 0, stime = 0;
    for (int i = 3; fields >> f; ++i) {
        if (i == 14) utime = std::stod(f);
        if (i == 15) {
            stime = std::stod(f);
            break;
        }
    }
    return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App cli{"pbi-bench-foxglove: robot states through pbi-foxglove to 1, 5 and 20 Foxglove clients"};
    bool quick = false;
    double seconds = 10;
    cli.add_flag("--quick", quick, "a short run (3 s per phase)");
    cli.add_option("--seconds", seconds, "seconds per phase")->check(CLI::Range(1.0, 600.0));
    CLI11_PARSE(cli, argc, argv);
    if (quick) seconds = 3;

    const std::string partition = testing::unique_partition();
    ::setenv("PBI_PARTITION", partition.substr(partition.find('=') + 1).c_str(), 1);
    const std::vector<std::string> env{partition};
    bus::Participant participant(bus::BusConfig::from_env("pbi-bench-foxglove"));
    auto states = participant.publisher(bus::topics::kRobotState);

    testing::Process bridge({testing::bin_dir() + "/pbi-foxglove", "--port", "0", "--log-level", "warn"}, env);
    const auto url = bridge.wait_for_line("ws://", 30s);
    if (!url) return failed("pbi-foxglove printed no URL");
    const uint16_t port = static_cast<uint16_t>(std::stoi(url->substr(url->rfind(':') + 1)));

    // The robot: 50 Hz with a fresh stamp on every sample.
    std::atomic<bool> running{true};
    std::thread robot([&] {
        msg::RobotState s;
        s.robot_id("bench");
        s.active_primitive("Goto");
        auto next = std::chrono::steady_clock::now();
        for (long i = 0; running; ++i) {
            next += 20ms;
            std::this_thread::sleep_until(next);
            s.pose().x(0.001 * static_cast<double>(i));
            s.stamp(now_ns());
            testing::must(states.write(s), "pbi-bench-foxglove");
        }
    });

    std::printf("pbi-bench-foxglove: %s, %.0f s per phase, robot states at 50 Hz\n", quick ? "quick" : "full", seconds);
    // The baseline: pbi topic echo's JSON lines.
    std::vector<double> echo_ms;
    {
        testing::Process echo({testing::bin_dir() + "/pbi", "topic", "echo", "pbi/robot/state"}, env);
        if (!echo.read_line(30s)) return failed("pbi topic echo printed nothing in 30 s");
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end) {
            auto line = echo.read_line(2s);
            if (!line) break;
            const int64_t t = now_ns();
            echo_ms.push_back(static_cast<double>(t - json::parse(*line)["stamp"].get<int64_t>()) * 1e-6);
        }
    }
    std::printf("  pbi topic echo: %zu states, delay p50 %.2f ms p99 %.2f ms\n", echo_ms.size(), percentile(echo_ms, 0.5),
                percentile(echo_ms, 0.99));

    std::map<int, std::pair<double, double>> figures;  // clients -> p50, p99
    std::map<int, double> cpu;
    std::map<int, long> served;
    for (int n : {1, 5, 20}) {
        net::io_context io;
        std::vector<std::unique_ptr<Client>> clients;
        for (int i = 0; i < n; ++i) clients.push_back(std::make_unique<Client>(io, port));
        auto guard = net::make_work_guard(io);
        std::thread client_thread([&] { io.run(); });
        // Readiness: every client gets the stream before the phase counts.
        const auto ready_by = std::chrono::steady_clock::now() + 20s;
        auto all_served = [&] {
            return std::all_of(clients.begin(), clients.end(), [](const auto& c) { return c->states > 0; });
        };
        {
            std::unique_lock lock(served_mutex);
            served_cv.wait_until(lock, ready_by, all_served);
        }
        for (auto& c : clients) c->recording = true;
        const double cpu0 = cpu_seconds(bridge.pid());
        const auto t0 = std::chrono::steady_clock::now();
        std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
        for (auto& c : clients) c->recording = false;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cpu[n] = 100 * (cpu_seconds(bridge.pid()) - cpu0) / wall;
        guard.reset();
        io.stop();
        client_thread.join();
        std::vector<double> all;
        served[n] = 0;
        for (auto& c : clients) {
            served[n] += c->delays_ms.empty() ? 0 : 1;
            all.insert(all.end(), c->delays_ms.begin(), c->delays_ms.end());
        }
        figures[n] = {percentile(all, 0.5), percentile(all, 0.99)};
        std::printf("  %2d clients: %zu states received, delay p50 %.2f ms p99 %.2f ms, pbi-foxglove %.1f %% of a core\n", n,
                    all.size(), figures[n].first, figures[n].second, cpu[n]);
    }
    running = false;
    robot.join();

    bool ok = !echo_ms.empty();
    for (int n : {1, 5, 20}) {
        if (served[n] == 0) {
            std::printf("# foxglove_delay_%d: FAILED, no client got a robot state\n", n);
            ok = false;
            continue;
        }
        std::printf("BENCH foxglove_delay_p50_%d %.3f ms\n", n, figures[n].first);
        std::printf("BENCH foxglove_delay_p99_%d %.3f ms\n", n, figures[n].second);
        std::printf("BENCH foxglove_cpu_%d %.1f %%\n", n, cpu[n]);
        std::printf("BENCH foxglove_clients_served_%d %ld count\n", n, served[n]);
    }
    if (!echo_ms.empty()) {
        std::printf("BENCH echo_delay_p50 %.3f ms\n", percentile(echo_ms, 0.5));
        std::printf("BENCH echo_delay_p99 %.3f ms\n", percentile(echo_ms, 0.99));
        if (served[20] > 0) {
            std::printf("BENCH foxglove_delay_p99_20_ratio_vs_echo %.2f x\n", figures[20].second / percentile(echo_ms, 0.99));
        }
    } else {
        std::printf("# echo_delay: FAILED, pbi topic echo printed no state\n");
    }
    return ok ? 0 : 1;
}
