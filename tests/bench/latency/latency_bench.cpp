// pbi-bench-latency: round-trip latency of the bus between two processes (ping-pong),
// 64 B and 4 KiB samples, on each DDS vendor and across them (a Fast DDS ping answered
// by a Cyclone DDS pong), and in the same run two floors: the same ping-pong written on
// each vendor's own API (pbi-latency-plain-<vendor>, plain_peer_<vendor>.cpp) and
// Cyclone DDS's own `ddsperf ping/pong`, with the ratios of the medians.
//
//   pbi-bench-latency [--quick] [--seconds S] [--no-ddsperf]
//
// The ping and pong processes are pbi-latency-peer-<vendor> (this source built on each
// vendor's bus) in build/bin. Figures (last lines):
//   BENCH latency_<pair>_<size>_{p50,p99,max} us   pair: fastdds, cyclonedds, fastdds_to_cyclonedds,
//                                                  plain_fastdds, plain_cyclonedds
//   BENCH ddsperf_<size>_{p50,p99,max} us
//   BENCH latency_<vendor>_<size>_p50_ratio_vs_plain x
//   BENCH latency_[plain_]<vendor>_<size>_p50_ratio_vs_ddsperf x
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "must.hpp"
#include "pair_run.hpp"
#include "process.hpp"
#include "round_trips.hpp"

using namespace pbi;
using namespace std::chrono_literals;

namespace {

constexpr bus::Topic<msg::LatencyProbe> kPing{"pbi/bench/ping", bus::Intent::kEvent};  // reliable, as ddsperf ping/pong is
constexpr bus::Topic<msg::LatencyProbe> kPong{"pbi/bench/pong", bus::Intent::kEvent};  // reliable, as ddsperf ping/pong is

using bench::Figures;

int run_pong()
{
    app::ShutdownSignal stop;
    bus::Participant p(bus::BusConfig::from_env("pbi-bench-latency-pong"));
    auto out = p.publisher(kPong);
    auto in = p.subscriber(kPing, [&](const msg::LatencyProbe& s, const bus::SampleInfo&) { testing::must(out.write(s), "pbi-latency-pong"); });
    std::cout << "ready" << std::endl;
    stop.wait();
    return 0;
}

Figures ping(bus::Participant& p, std::size_t size, std::chrono::duration<double> duration)
{
    bench::RoundTrips trips(duration);
    bus::Publisher<msg::LatencyProbe> out = p.publisher(kPing);
    msg::LatencyProbe probe;  // written by one thread at a time: one probe is in flight
    probe.payload(std::vector<uint8_t>(bench::payload_bytes(size), 0xab));
    auto in = p.subscriber(kPong, [&](const msg::LatencyProbe& s, const bus::SampleInfo&) {
        if (auto next = trips.on_pong(s.seq())) {
            probe.seq(*next);
            testing::must(out.write(probe), "pbi-bench-latency");
        }
    });
    if (!out.wait_for_matched(1, 20s) || !in.wait_for_matched(1, 20s)) {
        std::cerr << "pbi-bench-latency: the pong process did not match\n";
        return {};
    }
    probe.seq(trips.start());
    testing::must(out.write(probe), "pbi-bench-latency");
    // A lost sample is re-sent by the reliable protocol; a silent pong ends the run.
    if (!trips.wait(30s)) {
        std::cerr << "pbi-bench-latency: pong stopped answering\n";
    }
    return trips.figures();
}

// ddsperf prints, once a second, "... size N mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N".
// Its percentiles are per second; they are combined weighted by count, skipping the
// first second (warm-up).
Figures ddsperf(std::size_t size, int domain, double seconds)
{
    const std::string d = std::to_string(domain);
    // One report per second; the first is dropped, so run a second longer.
    const int ping_s = static_cast<int>(std::ceil(seconds)) + 2;
    testing::Process pong({"/usr/bin/ddsperf", "-i", d, "-D", std::to_string(ping_s + 2), "pong"});
    testing::Process pinger({"/usr/bin/ddsperf", "-i", d, "-D", std::to_string(ping_s), "ping", "size",
                             std::to_string(size)});
    Figures f;
    double w50 = 0, w99 = 0, weight = 0;
    int lines = 0;
    while (auto line = pinger.read_line(std::chrono::milliseconds(static_cast<int>(seconds * 1000) + 20000))) {
        auto pos = line->find(" size ");
        if (pos == std::string::npos || line->find("50%") == std::string::npos) {
            continue;
        }
        if (lines++ == 0) {
            continue;
        }
        std::istringstream in(line->substr(pos));
        std::string word;
        double p50 = 0, p99 = 0, mx = 0, cnt = 0;
        while (in >> word) {
            auto value = [&] {
                std::string v;
                in >> v;
                return std::stod(v);  // "14.9us" -> 14.9
            };
            if (word == "50%") p50 = value();
            else if (word == "99%") p99 = value();
            else if (word == "max") mx = value();
            else if (word == "cnt") cnt = value();
        }
        w50 += p50 * cnt;
        w99 += p99 * cnt;
        weight += cnt;
        f.max = std::max(f.max, mx);
    }
    pinger.wait(5s);
    pong.signal(SIGTERM);
    pong.wait(5s);
    if (weight > 0) {
        f.p50 = w50 / weight;
        f.p99 = w99 / weight;
        f.count = static_cast<std::size_t>(weight);
    }
    return f;
}

// --ping: measure against a running pong and print "RESULT <count> <p50> <p99> <max>".
int run_ping(std::size_t size, double seconds)
{
    bus::Participant p(bus::BusConfig::from_env("pbi-latency-ping"));
    const Figures f = ping(p, size, std::chrono::duration<double>(seconds));
    bench::print_result(f);
    return f.count > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("Round-trip latency of the PBI bus between two processes, against ddsperf", "pbi-bench-latency");
    bool quick = false;
    bool pong_role = false;
    bool no_ddsperf = false;
    std::size_t ping_size = 0;
    double seconds = 5;
    app.add_flag("--quick", quick, "One second per measurement");
    app.add_option("--seconds", seconds, "Seconds of ping-pong per measurement")->capture_default_str();
    app.add_flag("--no-ddsperf", no_ddsperf, "Skip the ddsperf yardstick");
    app.add_flag("--pong", pong_role, "Internal: be the pong process");
    app.add_option("--ping", ping_size, "Internal: be the ping process with samples of this size");
    CLI11_PARSE(app, argc, argv);
    if (pong_role) {
        return run_pong();
    }
    if (ping_size > 0) {
        return run_ping(ping_size, seconds);
    }
    if (quick) {
        seconds = 1;
    }

    const std::string partition = "bench-" + std::to_string(getpid());
    setenv("PBI_PARTITION", partition.c_str(), 1);
    const bus::BusConfig config = bus::BusConfig::from_env("pbi-bench-latency");
    const std::string bin = testing::bin_dir();
    struct Pair {
        std::string name, ping, pong;  // the figures' name, the ping and pong programs in bin
    };
    auto built = [&](const std::string& program) { return access((bin + "/" + program).c_str(), X_OK) == 0; };
    std::vector<Pair> pairs;
    std::vector<std::string> vendors;
    for (const std::string v : {"fastdds", "cyclonedds"}) {
        if (built("pbi-latency-peer-" + v)) {
            vendors.push_back(v);
            pairs.push_back({v, "pbi-latency-peer-" + v, "pbi-latency-peer-" + v});
            // The floor under it, measured next to it.
            if (built("pbi-latency-plain-" + v)) {
                pairs.push_back({"plain_" + v, "pbi-latency-plain-" + v, "pbi-latency-plain-" + v});
            }
        }
    }
    if (vendors.size() == 2) {
        pairs.push_back({"fastdds_to_cyclonedds", "pbi-latency-peer-fastdds", "pbi-latency-peer-cyclonedds"});
    }
    if (pairs.empty()) {
        std::cerr << "pbi-bench-latency: no pbi-latency-peer-<vendor> in " << bin << '\n';
        return 1;
    }
    const bool have_ddsperf = !no_ddsperf && access("/usr/bin/ddsperf", X_OK) == 0;
    const std::vector<std::pair<std::string, std::size_t>> sizes{{"64B", 64}, {"4KiB", 4096}};
    std::vector<std::string> figures;
    std::map<std::string, double> p50;  // "<pair>_<size>" -> p50
    bool ok = true;
    // A measurement that made no round trip has no figure: it is named as failed instead,
    // and the bench exits 1.
    auto record = [&](const std::string& prefix, const Figures& f) {
        if (f.count == 0) {
            std::printf("# %s: FAILED, no round trip measured\n", prefix.c_str());
            std::fflush(stdout);
            ok = false;
            return;
        }
        char line[256];
        for (auto [what, value] : {std::pair{"p50", f.p50}, std::pair{"p99", f.p99}, std::pair{"max", f.max}}) {
            std::snprintf(line, sizeof line, "BENCH %s_%s %.1f us", prefix.c_str(), what, value);
            figures.push_back(line);
        }
        std::printf("# %s: %zu round trips, p50 %.1f us, p99 %.1f us, max %.1f us\n", prefix.c_str(), f.count, f.p50,
                    f.p99, f.max);
        std::fflush(stdout);
    };
    for (const auto& pair : pairs) {
        for (const auto& [label, size] : sizes) {
            const Figures f = bench::measure_pair(bin, pair.ping, pair.pong, size, seconds);
            record("latency_" + pair.name + "_" + label, f);
            if (f.count > 0) {
                p50[pair.name + "_" + label] = f.p50;
            }
        }
    }
    // What PBI's bus adds to the vendor's own round trip.
    auto ratio = [&](const std::string& of, const std::string& to, const std::string& name) {
        if (p50.contains(of) && p50.contains(to)) {
            char line[256];
            std::snprintf(line, sizeof line, "BENCH %s %.2f x", name.c_str(), p50[of] / p50[to]);
            figures.push_back(line);
        }
    };
    for (const auto& v : vendors) {
        for (const auto& [label, size] : sizes) {
            ratio(v + "_" + label, "plain_" + v + "_" + label, "latency_" + v + "_" + label + "_p50_ratio_vs_plain");
        }
    }
    if (have_ddsperf) {
        // Its own domain, so that its discovery traffic never meets PBI's.
        const int domain = (config.domain_id + 117) % 233;
        for (const auto& [label, size] : sizes) {
            const Figures f = ddsperf(size, domain, seconds);
            record("ddsperf_" + label, f);
            if (f.count > 0) {
                p50["ddsperf_" + label] = f.p50;
            }
            for (const auto& v : vendors) {
                ratio(v + "_" + label, "ddsperf_" + label, "latency_" + v + "_" + label + "_p50_ratio_vs_ddsperf");
                ratio("plain_" + v + "_" + label, "ddsperf_" + label,
                      "latency_plain_" + v + "_" + label + "_p50_ratio_vs_ddsperf");
            }
        }
    } else {
        std::printf("# ddsperf not run (%s)\n", no_ddsperf ? "--no-ddsperf" : "/usr/bin/ddsperf not installed");
    }
    for (const auto& f : figures) {
        std::puts(f.c_str());
    }
    return ok ? 0 : 1;
}
