// pbi-bench-overload [--quick] [--seconds S] [--request-rate R] [--gesture-rate G]
// A misbehaving publisher floods pbi-arbiter with low-priority task requests (R per
// second, default 5000) and pbi-interpret with gesture events (G, default 5000; 0: as
// fast as the writer goes, which on a small machine mostly measures the CPU the flooder
// takes from everyone) for S seconds (default 60; --quick 12), while pbi-robot (4x real
// time) runs:
//   phase 1 (first half): the flood alone, plus one Goto (priority 5) that the arbiter
//     accepts; it must complete (an accepted command is not lost);
//   phase 2 (second half): every second a Turn (priority 5), then a Stop (priority 10),
//     timed from the Stop written to the first RobotState at rest (as pbi-bench-arbiter).
// Memory: VmRSS of pbi-arbiter and pbi-interpret before, at the middle and at the end of
// the flood, and 3 s after it.
//   BENCH overload_stop_p50|p99|max N us          Stop under the flood
//   BENCH overload_flood_requests_rate N req/s    task requests written
//   BENCH overload_flood_gestures_rate N ev/s     gesture events written
//   BENCH overload_accepted_goto_completed 0|1 bool
//   BENCH overload_rss_<arbiter|interpret>_<before|middle|end|after> N MiB
//   BENCH overload_arbiter_refused N count        requests the arbiter refused as overload
//                                                 (its "overload" log lines; --max-pending N,
//                                                 default 0: none refused, as deployed)
// The services' stderr is read for their counters.
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus/bus.hpp"
#include "process.hpp"
#include <pbi_idl/parameters.hpp>

using namespace pbi;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr const char* kRobot = "cye";

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
}

double rss_mib(int pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return -1;
}

msg::TaskRequest request(const std::string& id, const std::string& task, long priority, std::vector<msg::PrimitiveCall> prims)
{
    msg::TaskRequest q;
    q.robot_id(kRobot);
    q.request_id(id);
    q.action(msg::TASK_EXECUTE);
    q.task(task);
    q.priority(priority);
    q.primitives(std::move(prims));
    q.source("overload-bench");
    return q;
}

msg::PrimitiveCall call(const std::string& name, std::vector<msg::Parameter> params)
{
    msg::PrimitiveCall c;
    c.primitive(name);
    c.parameters(std::move(params));
    return c;
}

// A service whose stderr (its log) is read on a thread for counter lines.
struct Service {
    Service(const std::string& cmd, const std::string& part) : p({"/bin/sh", "-c", "exec " + cmd + " 2>&1"}, {part})
    {
        reader = std::thread([this] {
            while (auto l = p.read_line(3600s)) {
                std::lock_guard lock(m);
                log.push_back(*l);
            }
        });
    }
    ~Service() { stop(); }
    // SIGTERM, and the rest of its log (the totals it logs at exit).
    void stop()
    {
        if (stopped) return;
        stopped = true;
        p.signal(SIGTERM);
        p.wait(10s);
        if (reader.joinable()) reader.join();
    }
    bool stopped = false;
    // The largest N of `key=N` in the log lines containing `what`.
    long counter(const std::string& what, const std::string& key)
    {
        std::lock_guard lock(m);
        long n = 0;
        const std::regex re(key + "=([0-9]+)");
        for (const auto& l : log) {
            std::smatch mm;
            if (l.find(what) != std::string::npos && std::regex_search(l, mm, re)) n = std::max(n, std::stol(mm[1]));
        }
        return n;
    }
    testing::Process p;
    std::thread reader;
    std::mutex m;
    std::vector<std::string> log;
};

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"pbi-bench-overload: Stop, memory and accepted commands under a flood of requests and gestures"};
    bool quick = false;
    double seconds = 60;
    app.add_flag("--quick", quick, "a 12 s flood");
    app.add_option("--seconds", seconds, "length of the flood")->check(CLI::Range(4.0, 3600.0));
    long max_pending = 0;
    app.add_option("--max-pending", max_pending, "pbi-arbiter's max_pending (0: unbounded, as deployed)")->check(CLI::Range(0, 1000));
    double request_rate = 5000, gesture_rate = 5000;
    app.add_option("--request-rate", request_rate, "flooded task requests per second (0: as fast as the writer goes)");
    app.add_option("--gesture-rate", gesture_rate, "flooded gesture events per second (0: as fast as the writer goes)");
    CLI11_PARSE(app, argc, argv);
    if (quick) seconds = 12;

    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("pbi-bench-overload-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "b.world") << "room -5 -5 5 5\n";
    std::ofstream(dir / "robot.yaml") << "world: b.world\nlog_level: warn\ntime_scale: 4\nmap:\n  extent: [-5, -5, 5, 5]\n";
    const std::string part = testing::unique_partition();
    ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);
    const std::string bin = testing::bin_dir();
    int code = 0;
    {
        // deploy/arbiter.yaml with max_pending.
        {
            std::ifstream in(std::string(PBI_SOURCE_DIR) + "/deploy/arbiter.yaml");
            std::ofstream out(dir / "arbiter.yaml");
            for (std::string line; std::getline(in, line);) {
                if (line.rfind("policy:", 0) == 0) line = std::string("policy: ") + PBI_SOURCE_DIR + "/deploy/arbitration-policy.yaml";
                out << line << '\n';
            }
            out << "max_pending: " << max_pending << '\n';
        }
        Service arbiter(bin + "/pbi-arbiter --config " + (dir / "arbiter.yaml").string() + " --log-level warn", part);
        Service interpret(bin + "/pbi-interpret --config " + std::string(PBI_SOURCE_DIR) + "/deploy/interpret.yaml --log-level warn --library " +
                              (dir / "programs.pb").string(),
                          part);
        Service robot(bin + "/pbi-robot --config " + (dir / "robot.yaml").string(), part);
        bus::Participant p(bus::BusConfig::from_env("pbi-bench-overload"));
        auto requests = p.publisher(bus::topics::kTaskRequest);
        auto flood_requests = p.publisher(bus::topics::kTaskRequest);
        auto gestures = p.publisher(bus::topics::kGesture);
        std::mutex m;
        std::condition_variable cv;
        bool turning = false, moving = false;
        Clock::time_point rest_at{};
        uint64_t rest_count = 0;
        std::vector<std::string> completed;
        auto states = p.subscriber(bus::topics::kRobotState, [&](const msg::RobotState& s, const bus::SampleInfo&) {
            const auto t = Clock::now();
            if (s.robot_id() != kRobot) return;
            std::lock_guard lock(m);
            const bool rest = s.velocity().vx() == 0 && s.velocity().omega() == 0;
            turning = std::abs(s.velocity().omega()) > 0.2;
            moving = !rest;
            if (rest) {
                rest_at = t;
                ++rest_count;
            }
            cv.notify_all();
        });
        auto status = p.subscriber(bus::topics::kTaskStatus, [&](const msg::ArbitrationStatus& s, const bus::SampleInfo&) {
            if (s.robot_id() != kRobot) return;
            std::lock_guard lock(m);
            if (s.last_outcome() == msg::ARBITRATION_COMPLETE) completed.push_back(s.last_request_id());
            cv.notify_all();
        });
        bool ready = requests.wait_for_matched(1, 30s) && gestures.wait_for_matched(1, 30s) && states.wait_for_matched(1, 30s);
        {
            std::unique_lock lock(m);
            ready = ready && cv.wait_for(lock, 30s, [&] { return rest_count > 0; });
        }
        std::this_thread::sleep_for(3s);  // the arbiter hears the capabilities; the services settle
        if (!ready) {
            std::fprintf(stderr, "pbi-bench-overload: the services did not appear on the bus\n");
            return 1;
        }
        const double arb0 = rss_mib(arbiter.p.pid()), int0 = rss_mib(interpret.p.pid());

        std::atomic<bool> quit{false};
        std::atomic<uint64_t> n_req{0}, n_gest{0};
        std::thread flood_a([&] {
            msg::Parameter st = msg::word_parameter("state", "off");
            auto next = Clock::now();
            while (!quit) {
                flood_requests.write(request("flood-" + std::to_string(n_req++), "Vacuum", 1, {call("Vacuum", {st})}));
                if (request_rate > 0) {
                    next += std::chrono::nanoseconds(static_cast<int64_t>(1e9 / request_rate));
                    std::this_thread::sleep_until(next);
                }
            }
        });
        std::thread flood_b([&] {
            msg::GestureEvent g;
            g.user_id("flooder");
            g.symbol("PTI");
            g.score(-1);
            g.parameters({msg::point_parameter("target", 1.0, 1.0)});
            auto next = Clock::now();
            while (!quit) {
                const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
                g.event_id("g-" + std::to_string(n_gest++));
                g.start_time(now - 300'000'000);
                g.end_time(now);
                gestures.write(g);
                if (gesture_rate > 0) {
                    next += std::chrono::nanoseconds(static_cast<int64_t>(1e9 / gesture_rate));
                    std::this_thread::sleep_until(next);
                }
            }
        });
        const auto f0 = Clock::now();
        const auto half = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds / 2));
        // Phase 1: one accepted Goto must complete.
        requests.write(request("keep-goto", "Goto", 5, {call("Goto", {msg::point_parameter("position", 1.5, 0.5)})}));
        bool kept = false;
        {
            std::unique_lock lock(m);
            kept = cv.wait_until(lock, f0 + half, [&] { return std::find(completed.begin(), completed.end(), "keep-goto") != completed.end(); });
        }
        std::this_thread::sleep_until(f0 + half);
        const double arb1 = rss_mib(arbiter.p.pid()), int1 = rss_mib(interpret.p.pid());
        // Phase 2: Turn, then Stop, timed.
        std::vector<double> us;
        for (int i = 0; Clock::now() < f0 + 2 * half; ++i) {
            requests.write(request("turn-" + std::to_string(i), "Turn", 5,
                                   {call("Turn", {msg::scalar_parameter("angular_velocity", i % 2 ? 1.0 : -1.0),
                                                  msg::scalar_parameter("duration", 30)})}));
            std::unique_lock lock(m);
            if (!cv.wait_for(lock, 5s, [&] { return turning; })) {
                std::fprintf(stderr, "pbi-bench-overload: the robot did not turn under the flood (trial %d)\n", i);
                continue;
            }
            const uint64_t rests = rest_count;
            const auto t0 = Clock::now();
            requests.write(request("stop-" + std::to_string(i), "Stop", 10, {}));
            if (!cv.wait_for(lock, 10s, [&] { return rest_count > rests; })) {
                std::fprintf(stderr, "pbi-bench-overload: the robot did not stop under the flood (trial %d)\n", i);
                code = 1;
                break;
            }
            us.push_back(std::chrono::duration<double, std::micro>(rest_at - t0).count());
            lock.unlock();
            std::this_thread::sleep_for(300ms);
        }
        const double arb2 = rss_mib(arbiter.p.pid()), int2 = rss_mib(interpret.p.pid());
        quit = true;
        flood_a.join();
        flood_b.join();
        const double secs = std::chrono::duration<double>(Clock::now() - f0).count();
        std::this_thread::sleep_for(3s);
        const double arb3 = rss_mib(arbiter.p.pid()), int3 = rss_mib(interpret.p.pid());
        if (us.empty()) code = 1;
        std::printf("BENCH overload_stop_p50 %.1f us\nBENCH overload_stop_p99 %.1f us\nBENCH overload_stop_max %.1f us\n",
                    percentile(us, 0.5), percentile(us, 0.99), percentile(us, 1.0));
        std::printf("BENCH overload_stop_trials %zu count\n", us.size());
        std::printf("BENCH overload_flood_requests_rate %.0f req/s\nBENCH overload_flood_gestures_rate %.0f ev/s\n",
                    static_cast<double>(n_req) / secs, static_cast<double>(n_gest) / secs);
        std::printf("BENCH overload_accepted_goto_completed %d bool\n", kept ? 1 : 0);
        std::printf("BENCH overload_rss_arbiter_before %.1f MiB\nBENCH overload_rss_arbiter_middle %.1f MiB\n"
                    "BENCH overload_rss_arbiter_end %.1f MiB\nBENCH overload_rss_arbiter_after %.1f MiB\n",
                    arb0, arb1, arb2, arb3);
        std::printf("BENCH overload_rss_interpret_before %.1f MiB\nBENCH overload_rss_interpret_middle %.1f MiB\n"
                    "BENCH overload_rss_interpret_end %.1f MiB\nBENCH overload_rss_interpret_after %.1f MiB\n",
                    int0, int1, int2, int3);
        arbiter.stop();
        std::printf("BENCH overload_arbiter_refused %ld count\n", arbiter.counter("overload", "refused"));
        std::fflush(stdout);
        if (!kept) code = 1;
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    return code;
}
