// One side of a two-process bus test; bus_processes_test.cpp starts two of these.
//   pbi-test-bus-peer state-writer | state-reader | command-writer N | command-reader N
//                     | sensor-writer N | sensor-reader | idle
// Prints progress lines the test waits for; exits 0 when its side of the check held.
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include <pbi_idl/pbi_reflect.hpp>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"

using namespace pbi;
using namespace std::chrono_literals;

namespace {

int state_writer(bus::Participant& p, app::ShutdownSignal& stop)
{
    auto w = p.publisher(bus::topics::kRobotCapabilities);
    for (const char* robot : {"r1", "r2"}) {
        for (uint32_t revision = 0; revision < 3; ++revision) {
            auto caps = msg::make_example<msg::RobotCapabilities>(100 + revision);
            caps.robot_id(robot);
            if (!w.write(caps)) {
                return 1;
            }
        }
    }
    std::cout << "written" << std::endl;
    stop.wait();
    return 0;
}

int state_reader(bus::Participant& p)
{
    auto r = p.subscriber(bus::topics::kRobotCapabilities);
    int got = 0;
    while (got < 2) {
        auto s = r.wait_for_sample(20s);
        if (!s) {
            std::cerr << "state-reader: got " << got << " of 2 robots\n";
            return 1;
        }
        auto expected = msg::make_example<msg::RobotCapabilities>(102);
        expected.robot_id(s->robot_id());
        std::cout << "state " << s->robot_id() << (*s == expected ? " newest" : " stale") << std::endl;
        ++got;
    }
    return r.wait_for_sample(300ms) ? 1 : 0;  // nothing older may follow
}

int command_writer(bus::Participant& p, uint32_t n)
{
    auto w = p.publisher(bus::topics::kPrimitiveCommand);
    if (!w.wait_for_matched(1, 20s)) {
        std::cerr << "command-writer: no reader\n";
        return 1;
    }
    auto cmd = msg::make_example<msg::PrimitiveCommand>(9);
    for (uint32_t i = 0; i < n; ++i) {
        cmd.command_id(std::to_string(i));
        if (auto st = w.write(cmd); !st) {
            std::cerr << "command-writer: " << st.error().message() << '\n';
            return 1;
        }
    }
    if (!w.wait_for_acknowledgments(30s)) {
        std::cerr << "command-writer: not acknowledged\n";
        return 1;
    }
    std::cout << "done" << std::endl;
    return 0;
}

int command_reader(bus::Participant& p, uint32_t n)
{
    std::mutex m;
    std::condition_variable cv;
    uint32_t next = 0;
    bool order_ok = true;
    auto r = p.subscriber(bus::topics::kPrimitiveCommand, [&](const msg::PrimitiveCommand& c, const bus::SampleInfo&) {
        std::lock_guard lock(m);
        order_ok = order_ok && c.command_id() == std::to_string(next);
        ++next;
        cv.notify_all();
    });
    std::cout << "ready" << std::endl;
    std::unique_lock lock(m);
    cv.wait_for(lock, 60s, [&] { return next >= n; });
    std::cout << "received " << next << (order_ok ? " in order" : " out of order") << std::endl;
    return next == n && order_ok ? 0 : 1;
}

constexpr uint32_t kSensorTail = 8;

int sensor_writer(bus::Participant& p, uint32_t n, app::ShutdownSignal& stop)
{
    auto w = p.publisher(bus::topics::kGlove);
    if (!w.wait_for_matched(1, 20s)) {
        return 1;
    }
    auto g = msg::make_example<msg::GloveSample>(1);
    // A fast stream (5 kHz, 80 times the glove's rate) but not a burst: best effort on
    // loopback drops what overflows a socket buffer, which is not what is tested here.
    auto next = std::chrono::steady_clock::now();
    for (uint32_t i = 1; i <= n; ++i) {
        g.seq(i);
        if (auto st = w.write(g); !st) {
            std::cerr << "sensor-writer: " << st.error().message() << '\n';
            return 1;
        }
        next += 200us;
        std::this_thread::sleep_until(next);
    }
    // A slow tail, seq n+1..n+8 at 50 ms: the end of the fast stream may overflow a starved
    // reader's socket buffer (best effort drops it, as promised: a soak run on Cyclone lost
    // the last 17 beside two CPU hogs); the tail arrives after the buffer has drained.
    for (uint32_t i = n + 1; i <= n + kSensorTail; ++i) {
        std::this_thread::sleep_for(50ms);
        g.seq(i);
        if (auto st = w.write(g); !st) {
            std::cerr << "sensor-writer: " << st.error().message() << '\n';
            return 1;
        }
    }
    std::cout << "done" << std::endl;
    stop.wait();
    return 0;
}

int sensor_reader(bus::Participant& p)
{
    auto r = p.subscriber(bus::topics::kGlove);  // pull mode: the reader is slow on purpose
    if (!r.wait_for_matched(1, 20s)) {
        return 1;
    }
    std::cout << "ready" << std::endl;
    std::string line;
    std::getline(std::cin, line);  // "go": the writer has written everything
    auto first = r.wait_for_sample(10s);
    if (!first) {
        return 1;
    }
    auto rest = r.take_all();
    const uint32_t last = rest.empty() ? first->seq() : rest.back().seq();
    std::cout << "kept " << 1 + rest.size() << " last " << last << std::endl;
    return 0;
}

int idle(bus::Participant& p, app::ShutdownSignal& stop)
{
    auto w = p.publisher(bus::topics::kRobotState);
    auto r = p.subscriber(bus::topics::kRobotState);
    std::cout << "ready" << std::endl;
    stop.wait();
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    const std::string mode = argc > 1 ? argv[1] : "";
    const uint32_t n = argc > 2 ? static_cast<uint32_t>(std::stoul(argv[2])) : 0;
    bus::Participant p(bus::BusConfig::from_env("pbi-test-bus-peer"));
    if (mode == "state-writer") return state_writer(p, stop);
    if (mode == "state-reader") return state_reader(p);
    if (mode == "command-writer") return command_writer(p, n);
    if (mode == "command-reader") return command_reader(p, n);
    if (mode == "sensor-writer") return sensor_writer(p, n, stop);
    if (mode == "sensor-reader") return sensor_reader(p);
    if (mode == "idle") return idle(p, stop);
    std::cerr << "pbi-test-bus-peer: unknown mode '" << mode << "'\n";
    return 2;
}
