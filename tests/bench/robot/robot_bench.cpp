// pbi-bench-robot [--quick]
//   BENCH robot_sim_steps_per_s N steps/s      executor + simulation steps (coverage runs)
//   BENCH robot_sim_realtime_factor N x        the same at 50 Hz control (target >= 100)
//   BENCH robot_plan_p50 N ms                  A* across the lab map with obstacles found
//   BENCH robot_goto_success N %               Goto over seeded random layouts
//   BENCH robot_stop_status_p50|p99 N us       Stop written -> its SUCCEEDED status read,
//                                              to a pbi-robot process over DDS
#include <signal.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>

#include <CLI/CLI.hpp>

#include "bus/bus.hpp"
#include "must.hpp"
#include "process.hpp"
#include "robot/mobile_executor.hpp"
#include "robot/planner.hpp"
#include "scratch.hpp"
#include "test_util.hpp"
#include <pbi_idl/parameters.hpp>

using namespace pbi;
using namespace pbi::robot;
using Clock = std::chrono::steady_clock;

namespace {

// The robot unit tests' helpers (tests/unit/robot/test_util.hpp).
using test::call;
using test::params_for;
using test::point;
using test::scalar;
using test::terminal;

// Steps until `id` ends; returns the steps taken.
long run(Executor& ex, const std::string& id, const msg::PrimitiveCall& c, long max_steps, msg::PrimitiveState* end)
{
    ex.submit(id, c);
    for (long n = 1; n <= max_steps; ++n) {
        for (const auto& u : ex.step(0.02)) {
            if (u.command_id == id && terminal(u.state)) {
                if (end) {
                    *end = u.state;
                }
                return n;
            }
        }
    }
    return max_steps;
}

double percentile(std::vector<double> v, double q)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

void bench_sim(int runs)
{
    long steps = 0;
    double seconds = 0;
    for (int i = 0; i < runs; ++i) {
        const World w = random_world(1000 + i, {.boxes = 4});
        auto ex = make_simulated_executor(w, {}, params_for(w));
        const auto t0 = Clock::now();
        steps += run(*ex, "c", call("AreaCoverage", {point("p0", 0.5, -2.0), point("p1", 5.0, 2.0)}), 200000, nullptr);
        seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    const double rate = static_cast<double>(steps) / seconds;
    std::printf("BENCH robot_sim_steps_per_s %.0f steps/s\n", rate);
    std::printf("BENCH robot_sim_realtime_factor %.0f x\n", rate / 50);
}

void bench_plan(int trials)
{
    const World w = random_world(77, {.boxes = 6});
    auto ex = make_simulated_executor(w, {}, params_for(w));
    run(*ex, "c", call("AreaCoverage", {point("p0", 0.0, -2.0), point("p1", 5.0, 2.0)}), 200000, nullptr);
    std::vector<double> ms;
    for (int i = 0; i < trials; ++i) {
        const auto t0 = Clock::now();
        auto path = plan_path(ex->map(), {0, -2.0}, {5.2, 2.2}, {});
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!path) {
            std::fprintf(stderr, "plan: %s\n", path.error().message().c_str());
        }
    }
    std::printf("BENCH robot_plan_p50 %.3f ms\n", percentile(ms, 0.5));
}

void bench_goto(int layouts)
{
    int ok = 0;
    for (int s = 0; s < layouts; ++s) {
        const World w = random_world(5000 + s, {.boxes = 5});
        std::mt19937_64 rng(s);
        std::uniform_real_distribution<double> ux(3.0, 5.5), uy(-2.5, 2.5);
        Vec2 g;
        do {
            g = {ux(rng), uy(rng)};
        } while (w.clearance(g) < 0.4);
        SimulatedRobot* sim = nullptr;
        SimParams sp;
        sp.odometry.seed = s + 1;
        auto ex = make_simulated_executor(w, sp, params_for(w), &sim);
        msg::PrimitiveState end = msg::PRIMITIVE_RUNNING;
        run(*ex, "g", call("Goto", {point("position", g.x, g.y)}), 12000, &end);
        ok += end == msg::PRIMITIVE_SUCCEEDED && distance(sim->true_pose().position(), g) < 0.2 ? 1 : 0;
    }
    std::printf("BENCH robot_goto_success %.1f %%\n", 100.0 * ok / layouts);
}

int bench_stop(int trials)
{
    const testing::Scratch scratch("bench-robot");
    scratch.write("b.world", "room -5 -5 5 5\n");
    testing::Process robot(
        {testing::bin_dir() + "/pbi-robot", "--config", scratch.write("b.yaml", "world: b.world\nlog_level: warn\ndeadman_timeout: 5\n")},
        scratch.env());
    int code = 0;
    {
        bus::Participant p(bus::BusConfig::from_env("pbi-bench-robot"));
        auto cmd = p.publisher(bus::topics::kPrimitiveCommand);
        std::mutex m;
        std::condition_variable cv;
        std::string done;  // guarded by m
        Clock::time_point got;
        auto st = p.subscriber(bus::topics::kPrimitiveStatus, [&](const msg::PrimitiveStatus& s, const bus::SampleInfo&) {
            if (s.primitive() == "Stop" && s.state() == msg::PRIMITIVE_SUCCEEDED) {
                const auto t = Clock::now();
                std::lock_guard lock(m);
                done = s.command_id();
                got = t;
                cv.notify_all();
            }
        });
        if (!cmd.wait_for_matched(1, std::chrono::seconds(20)) || !st.wait_for_matched(1, std::chrono::seconds(20))) {
            std::fprintf(stderr, "pbi-bench-robot: pbi-robot did not appear on the bus\n");
            code = 1;
        }
        std::vector<double> us;
        const int warmup = 5;  // the first samples pay for the reliable handshake
        for (int i = 0; i < trials + warmup && code == 0; ++i) {
            msg::PrimitiveCommand c;
            c.robot_id("cye");
            c.command_id("move-" + std::to_string(i));
            c.call(call("Turn", {scalar("angular_velocity", i % 2 ? 0.5 : -0.5)}));
            testing::must(cmd.write(c), "pbi-bench-robot");
            c.command_id("stop-" + std::to_string(i));
            c.call(call("Stop"));
            std::unique_lock lock(m);
            const auto t0 = Clock::now();
            testing::must(cmd.write(c), "pbi-bench-robot");
            if (!cv.wait_for(lock, std::chrono::seconds(5), [&] { return done == c.command_id(); })) {
                std::fprintf(stderr, "pbi-bench-robot: no status for %s\n", c.command_id().c_str());
                code = 1;
                break;
            }
            if (i < warmup) {
                continue;
            }
            us.push_back(std::chrono::duration<double, std::micro>(got - t0).count());
            if (std::getenv("PBI_BENCH_ROBOT_TRACE")) {
                std::fprintf(stderr, "stop %d %.1f us\n", i, us.back());
            }
        }
        if (code == 0) {
            std::printf("BENCH robot_stop_status_p50 %.1f us\nBENCH robot_stop_status_p99 %.1f us\n", percentile(us, 0.5),
                        percentile(us, 0.99));
        }
    }
    robot.signal(SIGTERM);
    robot.wait(std::chrono::seconds(10));
    return code;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"pbi-bench-robot: simulation speed, planning, Goto success, Stop round trip"};
    bool quick = false;
    app.add_flag("--quick", quick, "a few seconds instead of the full run");
    CLI11_PARSE(app, argc, argv);
    bench_sim(quick ? 3 : 20);
    bench_plan(quick ? 20 : 200);
    bench_goto(quick ? 20 : 200);
    return bench_stop(quick ? 50 : 1000);
}
