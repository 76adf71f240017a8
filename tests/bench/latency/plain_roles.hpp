// The two roles of a plain vendor peer (plain_peer_<vendor>.cpp), written once.
//   --pong                    prints "ready", answers every probe until SIGTERM
//   --ping SIZE --seconds S   prints "RESULT count p50 p99 max" (round_trips.hpp)
//   --depth N                 history kept per writer and reader (default 256, PBI's events;
//                             ddsperf's ping-pong keeps 1)
// `Peer` is the vendor's participant with a writer and a listening reader:
// Peer(out_topic, in_topic, depth, on_probe), on_probe(Peer&, Probe&) called on the listener's
// thread; write(Probe&); matches(), its Matches, kept by its matched listeners. `Probe` is
// the vendor's generated type; ProbeAccess fills its payload and reads and sets its seq.
#pragma once

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <mutex>
#include <string>

#include <CLI/CLI.hpp>

#include "round_trips.hpp"

namespace pbi::bench {

// PBI_DOMAIN and PBI_PARTITION, as the PBI peers take them.
inline const char* env_or(const char* name, const char* fallback)
{
    const char* v = std::getenv(name);
    return v != nullptr && *v != '\0' ? v : fallback;
}

// A peer's two ends matched, as the vendor's matched listeners report them (set from its
// callbacks); waited on, not polled. Thread-safe.
class Matches {
public:
    void writer(int current) { set(writer_, current); }
    void reader(int current) { set(reader_, current); }
    // This writer sees a reader.
    bool wait_writer(std::chrono::seconds limit)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, limit, [&] { return writer_ > 0; });
    }
    // This writer sees a reader and this reader a writer.
    bool wait_both(std::chrono::seconds limit)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, limit, [&] { return writer_ > 0 && reader_ > 0; });
    }

private:
    void set(int& count, int current)
    {
        {
            std::lock_guard lock(m_);
            count = current;
        }
        cv_.notify_all();
    }
    std::mutex m_;
    std::condition_variable cv_;
    int writer_ = 0, reader_ = 0;  // guarded by m_
};

template <class Probe>
struct ProbeAccess {
    std::function<void(Probe&, std::size_t bytes)> fill_payload;
    std::function<uint32_t(const Probe&)> seq;
    std::function<void(Probe&, uint32_t)> set_seq;
};

template <class Peer, class Probe>
int plain_peer_main(int argc, char** argv, const std::string& program, const ProbeAccess<Probe>& access)
{
    using namespace std::chrono_literals;
    CLI::App app("A plain ping-pong on the vendor's own API, the floor of pbi-bench-latency", program);
    bool pong = false;
    std::size_t size = 0;
    double seconds = 5;
    int depth = 256;
    app.add_flag("--pong", pong, "Be the pong process");
    app.add_option("--depth", depth, "History depth of the writer and reader")->check(CLI::Range(1, 100000));
    app.add_option("--ping", size, "Be the ping process, with samples of this size");
    app.add_option("--seconds", seconds, "Seconds of ping-pong");
    CLI11_PARSE(app, argc, argv);
    if (pong) {
        // Blocked before the vendor starts its threads, so that sigwait gets the signal.
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, SIGTERM);
        sigaddset(&set, SIGINT);
        pthread_sigmask(SIG_BLOCK, &set, nullptr);
        // An answer goes out once this writer sees the ping's reader: one written before would be
        // lost (volatile), and the ping would wait for it in vain.
        Peer peer("plain/pong", "plain/ping", depth, [](Peer& self, Probe& p) {
            if (self.matches().wait_writer(20s)) self.write(p);
        });
        std::cout << "ready" << std::endl;
        int sig = 0;
        sigwait(&set, &sig);
        return 0;
    }
    if (size == 0) {
        std::cerr << program << ": --pong or --ping SIZE\n";
        return 2;
    }
    RoundTrips trips{std::chrono::duration<double>(seconds)};
    Probe probe{};  // one probe in flight: written by one thread at a time
    access.fill_payload(probe, payload_bytes(size));
    Peer peer("plain/ping", "plain/pong", depth, [&](Peer& self, Probe& answer) {
        if (auto next = trips.on_pong(access.seq(answer))) {
            access.set_seq(probe, *next);
            self.write(probe);
        }
    });
    if (!peer.matches().wait_both(20s)) {
        std::cerr << program << ": the pong did not match\n";
        return 1;
    }
    access.set_seq(probe, trips.start());
    peer.write(probe);
    if (!trips.wait(30s)) {
        std::cerr << program << ": pong stopped answering\n";
    }
    const Figures f = trips.figures();
    print_result(f);
    return f.count > 0 ? 0 : 1;
}

}  // namespace pbi::bench
