// pbi-bench-arbiter [--quick] [--trials N] [--flood-rate R]
//   BENCH arbiter_stop_idle_p50|p99 N us      Stop TaskRequest written -> pbi-robot's
//                                             status that the Stop succeeded (wheels
//                                             commanded zero) read back,
//                                             through pbi-arbiter to pbi-robot (three
//                                             processes), the robot turning before
//   BENCH arbiter_stop_flood_p50|p99 N us     the same while another thread publishes
//                                             low-priority TaskRequests at R per second
//   BENCH arbiter_flood_rate N req/s          the flood rate achieved
// Each trial: a Turn task (priority 5) is requested and the robot seen turning; then
// the Stop (priority 10) is written and the clock runs until its success arrives (the
// robot then brakes to rest, which the trial waits for but does not time: stop_trial.hpp).
// Targets: p99 <= 2 ms idle, <= 5 ms flooded.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus/bus.hpp"
#include "messages.hpp"
#include "process.hpp"
#include "scratch.hpp"
#include "stop_trial.hpp"

using namespace pbi;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr const char* kRobot = "bench";

msg::TaskRequest request(const std::string& id, const std::string& task, int priority, std::vector<msg::PrimitiveCall> prims)
{
    return testing::task_request(id, task).robot(kRobot).priority(priority).primitives(prims).source("bench");
}

int run(int trials, double flood_rate)
{
    const testing::Scratch scratch("bench-arbiter");
    scratch.write("b.world", "room -5 -5 5 5\n");
    testing::Process arbiter(
        {testing::bin_dir() + "/pbi-arbiter", "--config", scratch.write("arbiter.yaml", "log_level: warn\nheartbeat_period: 0.2\n")},
        scratch.env());
    testing::Process robot({testing::bin_dir() + "/pbi-robot", "--config",
                            scratch.write("robot.yaml", "world: b.world\nlog_level: warn\ntime_scale: 4\n"), "--robot-id", kRobot},
                           scratch.env());
    int code = 0;
    {
        bus::Participant p(bus::BusConfig::from_env("pbi-bench-arbiter"));
        auto requests = p.publisher(bus::topics::kTaskRequest);
        bench::RobotMotion motion(p, kRobot);
        auto status = p.subscriber(bus::topics::kTaskStatus);
        bool ready = requests.wait_for_matched(1, 20s) && motion.wait_for_matched(20s);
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
                // Another publisher: its own source (pbi-arbiter's rate is per source).
                testing::must(requests.write(testing::task_request("low-" + std::to_string(n++), "Vacuum")
                                                 .robot(kRobot)
                                                 .priority(1)
                                                 .primitives({msg::primitive_call("Vacuum", {msg::word_parameter("state", "off")})})
                                                 .source("bench-flood")),
                              "pbi-bench-arbiter");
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
                const std::string tag = std::to_string(i) + (flood_on ? "f" : "i");
                const bench::StopTrial t = motion.stop_trial(requests, request("turn-" + tag, "Turn", 5, {bench::turn_call(i % 2 ? 1.0 : -1.0)}),
                                                             request("stop-" + tag, "Stop", 10, {}), 10s);
                if (t.outcome != bench::StopTrial::kStopped) {
                    std::fprintf(stderr, "pbi-bench-arbiter: the robot did not %s (trial %d)\n",
                                 t.outcome == bench::StopTrial::kNoTurn ? "turn" : "stop", i);
                    code = 1;
                    break;
                }
                if (i >= warmup) {
                    us.push_back(t.us);
                }
            }
            const double secs = std::chrono::duration<double>(Clock::now() - f0).count();
            if (code == 0) {
                const char* mode = flood_on ? "flood" : "idle";
                std::printf("BENCH arbiter_stop_%s_p50 %.1f us\nBENCH arbiter_stop_%s_p99 %.1f us\n", mode,
                            bench::percentile(us, 0.5), mode, bench::percentile(us, 0.99));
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
