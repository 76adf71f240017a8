// pbi-bench-overload [--quick] [--seconds S] [--request-rate R] [--gesture-rate G] [--max-pending N] [--source-rate L]
// A misbehaving publisher floods pbi-arbiter with low-priority task requests (R per
// second, default 5000) and pbi-interpret with gesture events (G, default 5000; 0: as
// fast as the writer goes, which on a small machine mostly measures the CPU the flooder
// takes from everyone) for S seconds (default 60; --quick 12), while pbi-robot (4x real
// time) runs. The services run with deploy/arbiter.yaml and deploy/interpret.yaml as they
// are (their overload bounds on), unless --max-pending or --source-rate (pbi-arbiter's
// request_rate; 0 takes the per-source limit off, leaving the lanes and DDS's bounds) is given.
//   phase 0 (before the flood): Turn (priority 5), then Stop (priority 10), timed from
//     the Stop written to the robot's status that it succeeded (as pbi-bench-arbiter): the bound;
//   phase 1 (first half of the flood): one Goto (priority 5) that the arbiter accepts; it
//     must complete (an accepted command is not lost);
//   phase 2 (second half): the same Turn and Stop trials as phase 0, under the flood.
// Memory: VmRSS of pbi-arbiter and pbi-interpret before, at the middle and at the end of
// the flood, and 3 s after it. Counts from the services' exit lines (stderr).
//   BENCH overload_idle_stop_p50|p99|max N us     Stop without the flood
//   BENCH overload_stop_p50|p99|max N us          Stop under the flood
//   BENCH overload_stop_p50_ratio|p99_ratio N x   flood / no flood
//   BENCH overload_flood_requests_rate N req/s    task requests written
//   BENCH overload_flood_gestures_rate N ev/s     gesture events written
//   BENCH overload_accepted_goto_completed 0|1 bool
//   BENCH overload_rss_<arbiter|interpret>_<before|middle|end|after> N MiB
//   BENCH overload_arbiter_<received|accepted|refused|dropped> N count   requests at pbi-arbiter
//   BENCH overload_requests_unaccounted N count   written - (accepted + refused + dropped)
//   BENCH overload_interpret_gestures_<received|dropped> N count
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <thread>

#include <CLI/CLI.hpp>

#include "bus/bus.hpp"
#include "flood.hpp"
#include "messages.hpp"
#include "process.hpp"
#include "scratch.hpp"
#include "stop_trial.hpp"
#include <pbi_idl/parameters.hpp>

using namespace pbi;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr const char* kRobot = "cye";

double rss_mib(int pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return -1;
}

msg::TaskRequest request(const std::string& id, const std::string& task, int priority, std::vector<msg::PrimitiveCall> prims)
{
    return testing::task_request(id, task).robot(kRobot).priority(priority).primitives(prims).source("overload-bench");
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
    long max_pending = -1;
    app.add_option("--max-pending", max_pending, "pbi-arbiter's max_pending (0: unbounded; default: as deployed)")
        ->check(CLI::Range(0, 1000));
    double source_rate = -1;
    app.add_option("--source-rate", source_rate, "pbi-arbiter's request_rate per source (0: no limit; default: as deployed)")
        ->check(CLI::Range(0.0, 1e6));
    double request_rate = 5000, gesture_rate = 5000;
    app.add_option("--request-rate", request_rate, "flooded task requests per second (0: as fast as the writer goes)");
    app.add_option("--gesture-rate", gesture_rate, "flooded gesture events per second (0: as fast as the writer goes)");
    std::string logs;
    app.add_option("--logs", logs, "write the services' logs to LOGS.<service>.log at the end");
    CLI11_PARSE(app, argc, argv);
    if (quick) seconds = 12;

    const testing::Scratch scratch("bench-overload");
    const std::filesystem::path dir = scratch.dir();
    scratch.write("b.world", "room -5 -5 5 5\n");
    scratch.write("robot.yaml", "world: b.world\nlog_level: warn\ntime_scale: 4\nmap:\n  extent: [-5, -5, 5, 5]\n");
    const std::string part = scratch.env().front();
    const std::string bin = testing::bin_dir();
    int code = 0;
    {
        // deploy/arbiter.yaml (with --max-pending's and --source-rate's values).
        {
            std::ifstream in(std::string(PBI_SOURCE_DIR) + "/deploy/arbiter.yaml");
            std::ofstream out(dir / "arbiter.yaml");
            for (std::string line; std::getline(in, line);) {
                if (line.rfind("policy:", 0) == 0) line = std::string("policy: ") + PBI_SOURCE_DIR + "/deploy/arbitration-policy.yaml";
                if (max_pending >= 0 && line.rfind("max_pending:", 0) == 0) continue;
                if (source_rate >= 0 && line.rfind("request_rate:", 0) == 0) continue;
                out << line << '\n';
            }
            if (max_pending >= 0) out << "max_pending: " << max_pending << '\n';
            if (source_rate >= 0) out << "request_rate: " << source_rate << '\n';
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
        bench::RobotMotion motion(p, kRobot);
        std::mutex m;
        std::condition_variable cv;
        std::vector<std::string> completed;
        // The kept Goto: seen among the robot's tasks, then gone with the robot at its
        // target (coalesced statuses may never show its COMPLETE as the last decision).
        constexpr double kGoalX = 1.5, kGoalY = 0.5;
        bool goto_seen = false, goto_arrived = false;
        bool robot_known = false;  // a status for the robot: the arbiter has its capabilities
        auto status = p.subscriber(bus::topics::kTaskStatus, [&](const msg::ArbitrationStatus& s, const bus::SampleInfo&) {
            if (s.robot_id() != kRobot) return;
            std::lock_guard lock(m);
            robot_known = true;
            if (s.last_outcome() == msg::ARBITRATION_COMPLETE) completed.push_back(s.last_request_id());
            bool listed = false;
            for (const auto* list : {&s.running(), &s.suspended(), &s.queued()}) {
                for (const auto& t : *list) listed = listed || t.request_id() == "keep-goto";
            }
            if (listed) {
                goto_seen = true;
            } else if (goto_seen && !goto_arrived) {
                const msg::Pose2 pose = motion.pose();
                goto_arrived = std::hypot(pose.x() - kGoalX, pose.y() - kGoalY) < 0.25;
                goto_seen = false;
            }
            cv.notify_all();
        });
        bool ready = requests.wait_for_matched(1, 30s) && gestures.wait_for_matched(1, 30s) && motion.wait_for_matched(30s);
        ready = ready && motion.wait_at_rest(30s);
        {
            std::unique_lock lock(m);
            ready = ready && cv.wait_for(lock, 30s, [&] { return robot_known; });
        }
        // Proof that requests reach the arbiter's reader (our writer's match does not say that
        // the reader has matched it): one untimed Turn, then Stop, that stops the robot.
        long trial_requests = 0;  // written by the trials, for the accounting at the end
        for (int i = 0; ready && i < 10; ++i) {
            const bench::StopTrial t = motion.stop_trial(
                requests, request("warm-turn-" + std::to_string(i), "Turn", 5, {bench::turn_call(1.0)}),
                request("warm-stop-" + std::to_string(i), "Stop", 10, {}), 5s);
            trial_requests += t.outcome == bench::StopTrial::kNoTurn ? 1 : 2;
            if (t.outcome == bench::StopTrial::kStopped) break;
            ready = i < 9;
        }
        if (!ready) {
            std::fprintf(stderr, "pbi-bench-overload: the services did not appear on the bus\n");
            return 1;
        }
        // Turn, then Stop, timed, until `until`; each trial's id gets `tag`.
        auto stop_trials = [&](const std::string& tag, Clock::time_point until, int at_most) {
            std::vector<double> us;
            for (int i = 0; Clock::now() < until && i < at_most; ++i) {
                const bench::StopTrial t =
                    motion.stop_trial(requests, request("turn-" + tag + std::to_string(i), "Turn", 5, {bench::turn_call(i % 2 ? 1.0 : -1.0)}),
                                      request("stop-" + tag + std::to_string(i), "Stop", 10, {}), 5s);
                trial_requests += t.outcome == bench::StopTrial::kNoTurn ? 1 : 2;
                if (t.outcome == bench::StopTrial::kNoTurn) {
                    std::fprintf(stderr, "pbi-bench-overload: the robot did not turn (%s trial %d)\n", tag.c_str(), i);
                    continue;
                }
                if (t.outcome == bench::StopTrial::kNoStop) {
                    std::fprintf(stderr, "pbi-bench-overload: the robot did not stop (%s trial %d)\n", tag.c_str(), i);
                    code = 1;
                    break;
                }
                us.push_back(t.us);
                std::this_thread::sleep_for(300ms);
            }
            return us;
        };
        // Phase 0: the bound, without the flood.
        const std::vector<double> idle_us = stop_trials("idle-", Clock::now() + std::chrono::seconds(quick ? 8 : 30), quick ? 8 : 30);
        const double arb0 = rss_mib(arbiter.p.pid()), int0 = rss_mib(interpret.p.pid());

        bench::Flood flood(flood_requests, gestures, kRobot, request_rate, gesture_rate);
        const auto f0 = Clock::now();
        const auto half = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds / 2));
        // Phase 1: one accepted Goto must complete.
        testing::must(requests.write(request("keep-goto", "Goto", 5, {msg::primitive_call("Goto", {msg::point_parameter("position", kGoalX, kGoalY)})})),
                      "pbi-bench-overload");
        bool kept = false;
        {
            std::unique_lock lock(m);
            kept = cv.wait_until(lock, f0 + half, [&] {
                return goto_arrived || std::find(completed.begin(), completed.end(), "keep-goto") != completed.end();
            });
        }
        std::this_thread::sleep_until(f0 + half);
        const double arb1 = rss_mib(arbiter.p.pid()), int1 = rss_mib(interpret.p.pid());
        // Phase 2: Turn, then Stop, timed, under the flood.
        const std::vector<double> us = stop_trials("", f0 + 2 * half, 1 << 30);
        const double arb2 = rss_mib(arbiter.p.pid()), int2 = rss_mib(interpret.p.pid());
        flood.stop();
        const double secs = std::chrono::duration<double>(Clock::now() - f0).count();
        std::this_thread::sleep_for(3s);
        const double arb3 = rss_mib(arbiter.p.pid()), int3 = rss_mib(interpret.p.pid());
        if (us.empty() || idle_us.empty()) code = 1;
        auto print_stop = [](const char* name, const std::vector<double>& v) {
            std::printf("BENCH %s_p50 %.1f us\nBENCH %s_p99 %.1f us\nBENCH %s_max %.1f us\nBENCH %s_trials %zu count\n", name,
                        bench::percentile(v, 0.5), name, bench::percentile(v, 0.99), name, bench::percentile(v, 1.0), name, v.size());
        };
        print_stop("overload_idle_stop", idle_us);
        print_stop("overload_stop", us);
        const auto ratio = [&](double q) {
            const double idle = bench::percentile(idle_us, q);
            return idle > 0 ? bench::percentile(us, q) / idle : 0.0;
        };
        std::printf("BENCH overload_stop_p50_ratio %.2f x\nBENCH overload_stop_p99_ratio %.2f x\n", ratio(0.5), ratio(0.99));
        std::printf("BENCH overload_flood_requests_rate %.0f req/s\nBENCH overload_flood_gestures_rate %.0f ev/s\n",
                    static_cast<double>(flood.requests()) / secs, static_cast<double>(flood.gestures()) / secs);
        std::printf("BENCH overload_accepted_goto_completed %d bool\n", kept ? 1 : 0);
        std::printf("BENCH overload_rss_arbiter_before %.1f MiB\nBENCH overload_rss_arbiter_middle %.1f MiB\n"
                    "BENCH overload_rss_arbiter_end %.1f MiB\nBENCH overload_rss_arbiter_after %.1f MiB\n",
                    arb0, arb1, arb2, arb3);
        std::printf("BENCH overload_rss_interpret_before %.1f MiB\nBENCH overload_rss_interpret_middle %.1f MiB\n"
                    "BENCH overload_rss_interpret_end %.1f MiB\nBENCH overload_rss_interpret_after %.1f MiB\n",
                    int0, int1, int2, int3);
        arbiter.stop();
        interpret.stop();
        const long received = arbiter.counter("stopped overload", "received");
        const long accepted = arbiter.counter("stopped overload", "accepted");
        const long refused = arbiter.counter("stopped overload", "refused");
        const long dropped = arbiter.counter("stopped overload", "dropped");
        std::printf("BENCH overload_arbiter_received %ld count\nBENCH overload_arbiter_accepted %ld count\n"
                    "BENCH overload_arbiter_refused %ld count\nBENCH overload_arbiter_dropped %ld count\n",
                    received, accepted, refused, dropped);
        // Every request this process wrote (the flood, the Goto, the trials) is accounted for.
        const long written = static_cast<long>(flood.requests()) + 1 + trial_requests;
        std::printf("BENCH overload_requests_written %ld count\nBENCH overload_requests_unaccounted %ld count\n", written,
                    written - (accepted + refused + dropped));
        std::printf("BENCH overload_interpret_gestures_received %ld count\nBENCH overload_interpret_gestures_dropped %ld count\n",
                    interpret.counter("stopped overload", "gestures_received"),
                    interpret.counter("stopped overload", "gestures_dropped"));
        std::fflush(stdout);
        if (!logs.empty()) {
            for (auto [name, svc] : {std::pair<const char*, Service*>{"arbiter", &arbiter}, {"interpret", &interpret}}) {
                std::ofstream out(logs + "." + name + ".log");
                std::lock_guard lock(svc->m);
                for (const auto& l : svc->log) out << l << '\n';
            }
        }
        if (!kept) code = 1;
    }
    return code;
}
