#include "record_verbs.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <system_error>
#include <thread>

#include "app/shutdown.hpp"
#include "fixture_verbs.hpp"
#include "bus/bus.hpp"
#include "foxglove/protocol.hpp"
#include "foxglove/replay.hpp"
#include "record/bus_bridge.hpp"
#include "record/mcap.hpp"
#include "record/recorder.hpp"
#include "record/replayer.hpp"
#include "record/schema.hpp"
#include "web/server.hpp"

namespace pbi::cli {

namespace {

using namespace std::chrono_literals;

struct Options {
    // record
    std::string output = "pbi.mcap";
    std::vector<std::string> topics;
    std::string regex;
    std::string compression = "zstd";
    std::size_t chunk_size = 1 << 20;
    double split_mb = 0;
    double split_s = 0;
    uint64_t max_messages = 0;
    bool progress = false;
    // info / replay
    std::string file;
    double rate = 1.0;
    bool fast = false;
    bool loop = false;
    double start = 0;
    bool paused = false;
    bool stdin_control = false;
    bool restamp = false;
    double wait_s = 3;
    long foxglove_port = -1;  // >= 0: serve the replay to Foxglove clients on this port
};

// The topic filter of --topic and --regex; !ok on a bad regex.
record::Status make_filter(const Options& o, std::function<bool(const std::string&)>& filter)
{
    std::optional<std::regex> re;
    if (!o.regex.empty()) {
        try {
            re.emplace(o.regex, std::regex::ECMAScript);
        } catch (const std::regex_error& e) {
            return base::Error("--regex '" + o.regex + "': not a regular expression: " + e.what());
        }
    }
    if (o.topics.empty() && !re) {
        filter = {};
        return {};
    }
    filter = [topics = o.topics, re](const std::string& t) {
        return std::find(topics.begin(), topics.end(), t) != topics.end() || (re && std::regex_search(t, *re));
    };
    return {};
}

void notify(int fd)
{
    const uint64_t one = 1;
    (void)!::write(fd, &one, sizeof one);
}

std::string iso_time(uint64_t ns)
{
    const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000ULL);
    std::tm tm{};
    gmtime_r(&s, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    char out[96];
    std::snprintf(out, sizeof out, "%s.%03uZ", buf, static_cast<unsigned>((ns / 1'000'000ULL) % 1000));
    return out;
}

int record_verb(const bus::BusConfig& config, const Options& o)
{
    std::function<bool(const std::string&)> filter;
    if (auto st = make_filter(o, filter); !st) {
        std::cerr << "pbi record: " << st.error().message() << '\n';
        return 2;
    }
    for (const auto& t : o.topics) {
        if (record::find_bus_topic(t) == nullptr) {
            std::string known;
            for (const auto& b : record::bus_topics()) {
                known += (known.empty() ? "" : ", ") + b.name;
            }
            std::cerr << "pbi record: --topic '" << t << "' is not a PBI topic (known: " << known << ")\n";
            return 2;
        }
    }
    std::vector<const record::BusTopic*> chosen;
    for (const auto& t : record::bus_topics()) {
        if (!filter || filter(t.name)) {
            chosen.push_back(&t);
        }
    }
    if (chosen.empty()) {
        std::cerr << "pbi record: --regex '" << o.regex << "' matches no PBI topic\n";
        return 2;
    }
    const auto compression = record::parse_compression(o.compression);
    if (!compression) {
        std::cerr << "pbi record: --compression '" << o.compression << "': expected zstd, lz4 or none\n";
        return 2;
    }
    if (o.chunk_size < 64) {
        std::cerr << "pbi record: --chunk-size " << o.chunk_size << ": at least 64 bytes\n";
        return 2;
    }
    app::ShutdownSignal shutdown;
    record::RecorderOptions ro;
    ro.output = o.output;
    ro.writer.compression = *compression;
    ro.writer.chunk_size = o.chunk_size;
    ro.split_bytes = static_cast<uint64_t>(o.split_mb * 1e6);
    ro.split_seconds = o.split_s;
    record::Status st;
    auto rec = record::Recorder::start(ro, record::pbi_idl_text(), st);
    if (!rec) {
        std::cerr << "pbi record: " << st.error().message() << '\n';
        return 1;
    }
    if (o.progress) {
        rec->on_progress([](const record::RecorderCounters& c) {
            std::printf("pbi record: chunks %llu messages %llu dropped %llu files %zu\n",
                        static_cast<unsigned long long>(c.chunks), static_cast<unsigned long long>(c.written),
                        static_cast<unsigned long long>(c.dropped), c.files.size());
            std::fflush(stdout);
        });
    }
    const int done_fd = eventfd(0, EFD_CLOEXEC);
    std::thread counter;
    {
        bus::Participant bus(config);
        record::BusRecorder bridge(bus, *rec, chosen);
        std::printf("pbi record: recording %zu topics to %s\n", chosen.size(), o.output.c_str());
        std::fflush(stdout);
        if (o.max_messages > 0) {
            counter = std::thread([&] {
                if (rec->wait_for_written(o.max_messages)) {
                    notify(done_fd);
                }
            });
        }
        pollfd fds[2] = {{shutdown.fd(), POLLIN, 0}, {done_fd, POLLIN, 0}};
        while (poll(fds, 2, -1) < 0 && errno == EINTR) {
        }
    }  // readers gone: no callback runs any more
    st = rec->stop();
    if (counter.joinable()) {
        counter.join();
    }
    ::close(done_fd);
    const auto c = rec->counters();
    std::fprintf(stderr, "pbi record: %llu messages in %zu file(s) (%s%s), %llu dropped\n",
                 static_cast<unsigned long long>(c.written), c.files.size(), c.files.front().c_str(),
                 c.files.size() > 1 ? ", ..." : "", static_cast<unsigned long long>(c.dropped));
    for (const auto& [topic, n] : c.dropped_by_topic) {
        std::fprintf(stderr, "pbi record: %s: %llu samples dropped: the disk did not keep up\n", topic.c_str(),
                     static_cast<unsigned long long>(n));
    }
    if (!st) {
        std::cerr << "pbi record: " << st.error().message() << '\n';
        return 1;
    }
    return 0;
}

int info_verb(const Options& o)
{
    record::Status st;
    auto r = record::Reader::open(o.file, st);
    if (!r) {
        std::cerr << "pbi record info: " << st.error().message() << '\n';
        return 2;
    }
    // Read every chunk once, so that damage anywhere is reported.
    const record::Status read = r->for_each_message([](const record::Message&) { return true; });
    const auto& s = r->summary();
    const auto& t = s.statistics;
    std::printf("file:      %s\n", o.file.c_str());
    std::printf("library:   %s\n", s.library.c_str());
    std::printf("indexed:   %s\n", s.has_summary ? "yes" : "no (scanned the data section)");
    std::printf("messages:  %llu\n", static_cast<unsigned long long>(t.message_count));
    std::printf("chunks:    %zu%s%s\n", s.chunks.size(), s.chunks.empty() ? "" : " ",
                s.chunks.empty() ? "" : (s.chunks[0].compression.empty() ? "(none)" : ("(" + s.chunks[0].compression + ")").c_str()));
    if (t.message_count > 0) {
        std::printf("start:     %s (%llu ns)\n", iso_time(t.message_start_time).c_str(),
                    static_cast<unsigned long long>(t.message_start_time));
        std::printf("end:       %s (%llu ns)\n", iso_time(t.message_end_time).c_str(),
                    static_cast<unsigned long long>(t.message_end_time));
    }
    const double duration = static_cast<double>(t.message_end_time - t.message_start_time) / 1e9;
    std::printf("duration:  %.3f s\n", duration);
    std::printf("%-26s %-30s %-8s %10s %10s\n", "TOPIC", "TYPE", "INTENT", "MESSAGES", "HZ");
    for (const auto& [id, ch] : s.channels) {
        const auto sc = s.schemas.find(ch.schema_id);
        const auto n = t.channel_message_counts.count(id) ? t.channel_message_counts.at(id) : 0;
        const auto intent = ch.metadata.count("pbi.intent") ? ch.metadata.at("pbi.intent") : "-";
        std::printf("%-26s %-30s %-8s %10llu %10.1f\n", ch.topic.c_str(),
                    sc != s.schemas.end() ? sc->second.name.c_str() : "?", intent.c_str(),
                    static_cast<unsigned long long>(n), duration > 0 ? static_cast<double>(n) / duration : 0.0);
    }
    for (const auto& p : s.problems) {
        std::cerr << "pbi record info: " << p << '\n';
    }
    return s.problems.empty() && read ? 0 : 1;
}

int replay_verb(const bus::BusConfig& config, const Options& o)
{
    std::function<bool(const std::string&)> filter;
    if (auto st = make_filter(o, filter); !st) {
        std::cerr << "pbi replay: " << st.error().message() << '\n';
        return 2;
    }
    if (o.rate < 0 || o.start < 0) {
        std::cerr << "pbi replay: --rate " << o.rate << " / --start " << o.start << ": must not be negative\n";
        return 2;
    }
    app::ShutdownSignal shutdown;
    record::Status st;
    auto reader = record::Reader::open(o.file, st);
    if (!reader) {
        std::cerr << "pbi replay: " << st.error().message() << '\n';
        return 2;
    }
    for (const auto& p : reader->summary().problems) {
        std::cerr << "pbi replay: " << p << '\n';
    }
    // Channels the sink refuses are reported once and left out; before the clock starts,
    // the sink's ready() (readers matched) and then `before_start` (a Foxglove client).
    struct Reporting final : public record::ReplaySink {
        record::ReplaySink& inner;
        std::function<void()> before_start;
        explicit Reporting(record::ReplaySink& s) : inner(s) {}
        record::Status prepare(const record::Channel& c, const record::Schema& s) override
        {
            auto r = inner.prepare(c, s);
            if (!r) {
                std::cerr << "pbi replay: " << r.error().message() << '\n';
            }
            return r;
        }
        record::Status publish(const record::Channel& c, const record::Message& m) override
        {
            auto r = inner.publish(c, m);
            if (!r) {
                std::cerr << "pbi replay: " << r.error().message() << '\n';
            }
            return r;
        }
        std::string state_key(const record::Channel& c, const record::Message& m) override
        {
            return inner.state_key(c, m);
        }
        void ready() override
        {
            inner.ready();
            if (before_start) before_start();
        }
    };
    std::optional<bus::Participant> bus;
    std::optional<record::BusReplaySink> bus_sink;
    std::optional<foxglove::ReplayBridge> foxglove_sink;
    std::unique_ptr<web::Server> server;
    std::atomic<bool> stopping{false};
    if (o.foxglove_port >= 0) {
        foxglove_sink.emplace();
        web::ServerConfig sc;
        sc.port = static_cast<uint16_t>(o.foxglove_port);
        sc.ws_path = "/";
        sc.client_prefix = "foxglove";
        sc.subprotocol = std::string(foxglove::kSubprotocol);
        sc.max_clients = 32;
        sc.byte_limit = 8u << 20;
        sc.event_limit = 1000;
        try {
            server = std::make_unique<web::Server>(sc, foxglove_sink->bridge(), web::Assets{});
        } catch (const std::system_error& e) {
            std::cerr << "pbi replay: " << e.what() << '\n';
            return 2;
        }
        server->start();
        std::printf("pbi replay: connect Foxglove to ws://127.0.0.1:%u/ (the replay starts at the first subscription)\n",
                    static_cast<unsigned>(server->port()));
        std::fflush(stdout);
    } else {
        bus.emplace(config);
        bus_sink.emplace(*bus, std::chrono::duration_cast<bus::Timeout>(std::chrono::duration<double>(o.wait_s)));
        if (o.restamp) {
            bus_sink->restamp(o.fast ? 0 : o.rate);
        }
    }
    Reporting reporting(bus_sink ? static_cast<record::ReplaySink&>(*bus_sink) : *foxglove_sink);
    if (foxglove_sink) {
        reporting.before_start = [&] {
            // Woken by the first subscription; Ctrl-C is looked at every 0.2 s meanwhile.
            while (!stopping && !foxglove_sink->bridge().wait_for_subscription(std::chrono::milliseconds(200))) {
            }
        };
    }
    record::SteadyReplayClock clock;
    record::ReplayOptions ro;
    ro.topic_filter = filter;
    ro.rate = o.fast ? 0 : o.rate;
    ro.loop = o.loop;
    ro.start_offset_s = o.start;
    ro.start_paused = o.paused;
    record::Replayer replayer(*reader, ro, reporting, clock);
    const int done_fd = eventfd(0, EFD_CLOEXEC);
    record::Status result;
    std::thread runner([&] {
        result = replayer.run();
        notify(done_fd);
    });
    const bool keys = o.stdin_control || isatty(STDIN_FILENO);
    if (keys) {
        std::fprintf(stderr, "pbi replay: Enter pauses and resumes\n");
    }
    pollfd fds[3] = {{shutdown.fd(), POLLIN, 0}, {done_fd, POLLIN, 0}, {keys ? STDIN_FILENO : -1, POLLIN, 0}};
    bool interrupted = false;
    for (;;) {
        const int rc = poll(fds, 3, -1);
        if (rc < 0 && errno == EINTR) {
            continue;
        }
        if (fds[0].revents != 0) {
            interrupted = true;
            stopping = true;
            replayer.stop();
            break;
        }
        if (fds[1].revents != 0) {
            break;
        }
        if (fds[2].revents != 0) {
            char buf[256];
            const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
            if (n <= 0) {
                fds[2].fd = -1;  // stdin closed: no more keys
            } else {
                replayer.toggle_pause();
                std::fprintf(stderr, "pbi replay: %s\n", replayer.paused() ? "paused" : "resumed");
            }
        }
    }
    runner.join();
    ::close(done_fd);
    if (!interrupted && bus_sink && !bus_sink->wait_for_acknowledgments(5s)) {
        std::fprintf(stderr, "pbi replay: not every subscriber acknowledged within 5 s\n");
    }
    const auto c = replayer.counters();
    std::fprintf(stderr, "pbi replay: %llu messages published on %zu topics\n",
                 static_cast<unsigned long long>(c.published), c.by_topic.size());
    if (!result) {
        std::cerr << "pbi replay: " << result.error().message() << '\n';
        return 1;
    }
    return reader->summary().problems.empty() ? 0 : 1;
}

}  // namespace

void add_record_verbs(CLI::App& pbi, bus::BusConfig& config, int& exit_code)
{
    add_fixture_verbs(pbi, exit_code);
    auto o = std::make_shared<Options>();
    auto* rec = pbi.add_subcommand("record", "Record topics into an MCAP file (Ctrl-C ends it, indexed)");
    rec->add_option("-o,--output", o->output, "File to write; split files get _001, _002, ...")->capture_default_str();
    rec->add_option("-t,--topic", o->topics, "A topic to record (repeat it); default every PBI topic");
    rec->add_option("--regex", o->regex, "Also record topics matching this ECMAScript regex");
    rec->add_option("--compression", o->compression, "zstd, lz4 or none")->capture_default_str();
    rec->add_option("--chunk-size", o->chunk_size, "Bytes of messages per chunk")->capture_default_str();
    rec->add_option("--split-size", o->split_mb, "Start a new file after this many MB (0: never)");
    rec->add_option("--split-duration", o->split_s, "Start a new file after this many seconds (0: never)");
    rec->add_option("-n,--max-messages", o->max_messages, "Stop after this many messages (0: until Ctrl-C)");
    rec->add_flag("--progress", o->progress, "Print a line after every chunk written");
    auto* info = rec->add_subcommand("info", "Topics, types, counts and duration of a recording");
    info->add_option("FILE", o->file, "An MCAP file")->required();
    info->callback([o, &exit_code] { exit_code = info_verb(*o); });
    rec->callback([o, rec, info, &config, &exit_code] {
        if (info->parsed()) {
            return;
        }
        (void)rec;
        exit_code = record_verb(config, *o);
    });

    auto* rep = pbi.add_subcommand("replay", "Publish the topics of an MCAP recording as they were recorded");
    rep->add_option("FILE", o->file, "An MCAP file written by pbi record")->required();
    rep->add_option("-t,--topic", o->topics, "Replay only this topic (repeat it)");
    rep->add_option("--regex", o->regex, "Replay only topics matching this ECMAScript regex");
    rep->add_option("-r,--rate", o->rate, "Speed factor: 2 is twice as fast")->capture_default_str();
    rep->add_flag("--fast", o->fast, "As fast as possible");
    rep->add_flag("--loop", o->loop, "Start again at the end, until Ctrl-C");
    rep->add_option("--start", o->start, "Skip this many seconds (state topics are still delivered)");
    rep->add_flag("--paused", o->paused, "Start paused (Enter resumes)");
    rep->add_flag("--stdin-control", o->stdin_control, "Enter on stdin pauses/resumes even when not a terminal");
    rep->add_flag("--restamp", o->restamp,
                  "Move the samples' time stamps to now (services that refuse stale samples)");
    rep->add_option("--wait", o->wait_s, "Seconds to wait for subscribers first")->capture_default_str();
    rep->add_option("--foxglove", o->foxglove_port,
                    "Serve the replay to Foxglove clients on this port (0: any free one) instead of the bus, with the "
                    "recording's time; it starts when a client subscribes")
        ->check(CLI::Range(0, 65535));
    rep->callback([o, &config, &exit_code] { exit_code = replay_verb(config, *o); });
}

}  // namespace pbi::cli
