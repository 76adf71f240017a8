// pbi-bench-arbiter [--quick] [--trials N] [--flood-rate R]
//   BENCH arbiter_stop_idle_p50|p99 N us      Stop TaskRequest written -> the first
//                                             RobotState at zero velocity read back,
//                                             through pbi-arbiter to pbi-robot (three
//                                             processes), the robot turning before
//   BENCH arbiter_stop_flood_p50|p99 N us     the same while another thread publishes
//                                             low-priority TaskRequests at R per second
//   BENCH arbiter_flood_rate N req/s          the flood rate achieved
// Each trial: a Turn task (priority 5) is requested and the robot seen turning; then
// the Stop (priority 10) is written and the clock runs until a state at rest arrives.
// Targets (issue 9): p99 <= 2 ms idle, <= 5 ms flooded.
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
#include <thread>

#include <CLI/CLI.hpp>

#include "bus/bus.hpp"
#include "process.hpp"

using namespace pbi;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr const char* kRobot = "bench";

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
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
    q.source("bench");
    return q;
}

msg::PrimitiveCall turn(double w)
{
    msg::PrimitiveCall c;
    c.primitive("Turn");
    msg::Parameter a, d;
    a.name("angular_velocity");
    a.kind(msg::PARAMETER_SCALAR);
    a.values({w});
    d.name("duration");
    d.kind(msg::PARAMETER_SCALAR);
    d.values({30});
    c.parameters({a, d});
    return c;
}

struct Watch {
    std::mutex m;
    std::condition_variable cv;
    bool turning = false;  // guarded by m
    Clock::time_point rest_at{};  // guarded by m: arrival of the newest state at rest
    uint64_t rest_count = 0;  // guarded by m
};

int run(int trials, double flood_rate)
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("pbi-bench-arbiter-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "b.world") << "room -5 -5 5 5\n";
    std::ofstream(dir / "robot.yaml") << "world: b.world\nlog_level: warn\ntime_scale: 4\n";
    std::ofstream(dir / "arbiter.yaml") << "log_level: warn\nheartbeat_period: 0.2\n";
    const std::string part = testing::unique_partition();
    ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);
    testing::Process arbiter({testing::bin_dir() + "/pbi-arbiter", "--config", (dir / "arbiter.yaml").string()}, {part});
    testing::Process robot({testing::bin_dir() + "/pbi-robot", "--config", (dir / "robot.yaml").string(), "--robot-id", kRobot},
                           {part});
    int code = 0;
    {
        bus::Participant p(bus::BusConfig::from_env("pbi-bench-arbiter"));
        auto requests = p.publisher(bus::topics::kTaskRequest);
        Watch w;
        auto states = p.subscriber(bus::topics::kRobotState, [&](const msg::RobotState& s, const bus::SampleInfo&) {
            const auto t = Clock::now();
            if (s.robot_id() != kRobot) return;
            std::lock_guard lock(w.m);
            const bool rest = s.velocity().vx() == 0 && s.velocity().omega() == 0;
            w.turning = std::abs(s.velocity().omega()) > 0.2;
            if (rest) {
                w.rest_at = t;
                ++w.rest_count;
            }
            w.cv.notify_all();
        });
        auto status = p.subscriber(bus::topics::kTaskStatus);
        bool ready = requests.wait_for_matched(1, 20s) && states.wait_for_matched(1, 20s);
        // The arbiter knows the robot once it publishes a status for it.
        for (auto deadline = Clock::now() + 20s; ready;) {
            auto s = status.wait_for_sample(1s);
            if (s && s->robot_id() == kRobot) break;
            if (Clock::now() > deadline) ready = false;
        }
        if (!ready) {
            std::fprintf(stderr, "pbi-bench-arbiter: pbi-arbiter or pbi-robot did not appear on the bus\n");
            code = 1;
        }
        std::atomic<bool> flooding{false}, quit{false};
        std::atomic<uint64_t> flooded{0};
        std::thread flood([&] {
            uint64_t n = 0;
            auto next = Clock::now();
            while (!quit) {
                if (!flooding) {
                    std::this_thread::sleep_for(1ms);  // a pacing loop, not a wait for data
                    next = Clock::now();
                    continue;
                }
                msg::PrimitiveCall vac;
                vac.primitive("Vacuum");
                msg::Parameter st;
                st.name("state");
                st.kind(msg::PARAMETER_WORD);
                st.word("off");
                vac.parameters({st});
                // Another publisher: its own source (pbi-arbiter's rate is per source).
                auto q = request("low-" + std::to_string(n++), "Vacuum", 1, {vac});
                q.source("bench-flood");
                requests.write(q);
                flooded++;
                next += std::chrono::nanoseconds(static_cast<int64_t>(1e9 / flood_rate));
                std::this_thread::sleep_until(next);
            }
        });
        for (const bool flood_on : {false, true}) {
            if (code) break;
            flooding = flood_on;
            const auto f0 = Clock::now();
            const uint64_t n0 = flooded;
            std::vector<double> us;
            const int warmup = 5;
            for (int i = 0; i < trials + warmup && code == 0; ++i) {
                requests.write(request("turn-" + std::to_string(i) + (flood_on ? "f" : "i"), "Turn", 5, {turn(i % 2 ? 1.0 : -1.0)}));
                std::unique_lock lock(w.m);
                if (!w.cv.wait_for(lock, 10s, [&] { return w.turning; })) {
                    std::fprintf(stderr, "pbi-bench-arbiter: the robot did not turn (trial %d)\n", i);
                    code = 1;
                    break;
                }
                const uint64_t rests = w.rest_count;
                const auto t0 = Clock::now();
                requests.write(request("stop-" + std::to_string(i) + (flood_on ? "f" : "i"), "Stop", 10, {}));
                if (!w.cv.wait_for(lock, 10s, [&] { return w.rest_count > rests; })) {
                    std::fprintf(stderr, "pbi-bench-arbiter: the robot did not stop (trial %d)\n", i);
                    code = 1;
                    break;
                }
                if (i >= warmup) {
                    us.push_back(std::chrono::duration<double, std::micro>(w.rest_at - t0).count());
                }
            }
            const double secs = std::chrono::duration<double>(Clock::now() - f0).count();
            if (code == 0) {
                const char* mode = flood_on ? "flood" : "idle";
                std::printf("BENCH arbiter_stop_%s_p50 %.1f us\nBENCH arbiter_stop_%s_p99 %.1f us\n", mode,
                            percentile(us, 0.5), mode, percentile(us, 0.99));
                if (flood_on) {
                    std::printf("BENCH arbiter_flood_rate %.0f req/s\n", static_cast<double>(flooded - n0) / secs);
                }
                std::fflush(stdout);
            }
        }
        quit = true;
        flood.join();
    }
    arbiter.signal(SIGTERM);
    arbiter.wait(10s);
    robot.signal(SIGTERM);
    robot.wait(10s);
    std::error_code ec;
    fs::remove_all(dir, ec);
    return code;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"pbi-bench-arbiter: Stop latency through pbi-arbiter to pbi-robot, idle and flooded"};
    bool quick = false;
    int trials = 1000;
    double rate = 1000;
    app.add_flag("--quick", quick, "50 trials per mode instead of 1000");
    app.add_option("--trials", trials, "trials per mode");
    app.add_option("--flood-rate", rate, "low-priority requests per second during the flooded run")->check(CLI::Range(1.0, 1e6));
    CLI11_PARSE(app, argc, argv);
    return run(quick ? 50 : trials, rate);
}
