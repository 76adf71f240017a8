#include "topic_verbs.hpp"

#include <sys/eventfd.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <pbi_idl/json_support.hpp>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "bus/matches.hpp"
#include "topic_table.hpp"

namespace pbi::cli {

namespace {

using namespace std::chrono_literals;

std::chrono::nanoseconds seconds(double s)
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}


const TopicEntry* topic_or_error(const std::string& name, int& exit_code)
{
    const TopicEntry* t = find_topic(name);
    if (t == nullptr) {
        std::cerr << "pbi topic: unknown topic '" << name << "' (known: " << topic_names() << ")\n";
        exit_code = 2;
    }
    return t;
}

int list(const bus::BusConfig& config, double wait_s, bool all_partitions)
{
    bus::Participant bus(config);
    // Discovery has no end; listen for the given time, then report what was seen.
    bus.wait_for_endpoints([](const auto&) { return false; }, seconds(wait_s));
    struct Row {
        std::string type;
        std::set<std::string> publishers, subscribers;
    };
    std::map<std::string, Row> rows;
    for (const auto& e : bus.endpoints()) {
        if (!all_partitions && e.partition != config.partition) {
            continue;
        }
        Row& r = rows[e.topic];
        r.type = e.type_name;
        (e.kind == bus::EndpointInfo::Kind::kPublisher ? r.publishers : r.subscribers).insert(e.participant);
    }
    auto joined = [](const std::set<std::string>& s) {
        std::string out;
        for (const auto& x : s) {
            out += (out.empty() ? "" : ",") + x;
        }
        return out.empty() ? std::string("-") : out;
    };
    std::printf("%-26s %-30s %-8s %-40s %s\n", "TOPIC", "TYPE", "INTENT", "PUBLISHERS", "SUBSCRIBERS");
    for (const auto& [topic, r] : rows) {
        const TopicEntry* known = find_topic(topic);
        std::printf("%-26s %-30s %-8s %-40s %s\n", topic.c_str(), r.type.c_str(),
                    known ? std::string(bus::to_string(known->intent)).c_str() : "-", joined(r.publishers).c_str(),
                    joined(r.subscribers).c_str());
    }
    if (rows.empty()) {
        std::fprintf(stderr, "pbi topic list: nothing seen in domain %d, partition '%s' within %.1f s\n",
                     config.domain_id, config.partition.c_str(), wait_s);
    }
    return 0;
}

// Every writer-reader pair of this partition and whether it has matched on both sides, as
// the endpoints announce it; exit 1 when one has not (what that writer sends is lost to
// that reader). Pairs that announce nothing (ROS 2 nodes) are listed, not counted. The
// tool's own endpoints (on pbi/bus/matches only) are left out.
int matches(const bus::BusConfig& config, double wait_s)
{
    bus::Participant bus(config);
    bus::MatchWatch watch(bus);
    bus.wait_for_endpoints([](const auto&) { return false; }, seconds(wait_s));
    int unmatched = 0;
    std::printf("%-26s %-36s %-36s %s\n", "TOPIC", "WRITER", "READER", "MATCHED");
    for (const auto& p : watch.pairs()) {
        if (p.writer.partition != config.partition || p.writer.participant.empty() || p.reader.participant.empty()) {
            continue;
        }
        unmatched += p.matched != bus::Matched::kBoth && p.matched != bus::Matched::kUnannounced;
        std::printf("%-26s %-36s %-36s %s\n", p.writer.topic.c_str(), p.writer.participant.c_str(),
                    p.reader.participant.c_str(), bus::to_string(p.matched));
    }
    if (unmatched > 0) {
        std::fprintf(stderr, "pbi topic matches: %d pair(s) not matched on both sides within %.1f s\n", unmatched, wait_s);
    }
    return unmatched > 0 ? 1 : 0;
}

int echo(const bus::BusConfig& config, const TopicEntry& topic, long count, double timeout_s)
{
    app::ShutdownSignal shutdown;
    const int done_fd = eventfd(0, EFD_CLOEXEC);
    std::mutex out_mutex;
    long printed = 0;
    bus::Participant bus(config);
    auto reader = bus.reader(topic.name.c_str(), topic.intent, *topic.ops,
                             [&](const void* sample, const bus::SampleInfo& info) {
                                 std::lock_guard lock(out_mutex);
                                 if (count > 0 && printed >= count) {
                                     return;
                                 }
                                 if (info.valid_data) {
                                     std::cout << topic.to_json(sample).dump() << '\n';
                                 } else {
                                     std::cout << R"({"disposed":true,"writer":")" << info.writer << "\"}\n";
                                 }
                                 std::cout.flush();
                                 if (++printed == count) {
                                     const uint64_t one = 1;
                                     (void)!write(done_fd, &one, sizeof one);
                                 }
                             });
    pollfd fds[2] = {{shutdown.fd(), POLLIN, 0}, {done_fd, POLLIN, 0}};
    const int ms = timeout_s > 0 ? static_cast<int>(timeout_s * 1000) : -1;
    int rc = 0;
    do {
        rc = poll(fds, 2, ms);
    } while (rc < 0 && errno == EINTR);
    reader.reset();
    close(done_fd);
    if (rc == 0) {
        std::fprintf(stderr, "pbi topic echo: %s: %ld of %ld samples within %.1f s\n", topic.name.c_str(), printed,
                     count, timeout_s);
        return 1;
    }
    return 0;
}

int pub(const bus::BusConfig& config, const TopicEntry& topic, const std::string& fields, long count, double rate_hz,
        double wait_s, long subscribers, bool keep)
{
    nlohmann::ordered_json j;
    try {
        j = nlohmann::ordered_json::parse(fields);
    } catch (const nlohmann::ordered_json::parse_error& e) {
        std::cerr << "pbi topic pub: " << topic.name << ": fields are not JSON: byte " << e.byte << ": "
                  << fields.substr(0, 60) << '\n';
        return 2;
    } catch (const nlohmann::ordered_json::exception& e) {  // e.g. a number beyond a double
        std::cerr << "pbi topic pub: " << topic.name << ": fields are not JSON: " << e.what() << '\n';
        return 2;
    }
    bus::OwnedSample sample(*topic.ops);
    try {
        topic.from_json(j, sample.data);
    } catch (const json_support::FieldError& e) {
        std::cerr << "pbi topic pub: " << topic.name << " (" << topic.ops->type_name << "): " << e.what() << '\n';
        return 2;
    }
    // A sample without a stamp is stamped now.
    const bool stamp_now = j.is_object() && !j.contains("stamp") && topic.to_json(sample.data).contains("stamp");

    app::ShutdownSignal shutdown;
    bus::Participant bus(config);
    auto writer = bus.writer(topic.name.c_str(), topic.intent, *topic.ops);
    if (!writer->wait_for_matched(static_cast<std::size_t>(subscribers), seconds(wait_s))) {
        std::fprintf(stderr, "pbi topic pub: %s: fewer than %ld subscriber(s) within %.1f s; publishing anyway\n",
                     topic.name.c_str(), subscribers, wait_s);
    }
    const auto period = seconds(rate_hz > 0 ? 1.0 / rate_hz : 0.0);
    auto next = bus::Clock::now();
    for (long i = 0; i < count; ++i) {
        if (stamp_now) {
            auto stamped = topic.to_json(sample.data);
            stamped["stamp"] = now_ns();
            topic.from_json(stamped, sample.data);
        }
        if (auto st = writer->write(sample.data); !st) {
            std::cerr << "pbi topic pub: " << st.error().message() << '\n';
            return 1;
        }
        next += period;
        if (i + 1 < count && shutdown.wait_for(next - bus::Clock::now()) != 0) {
            return 0;
        }
    }
    if (bus::qos_for(topic.intent).reliable && !writer->wait_for_acknowledgments(5s)) {
        std::fprintf(stderr, "pbi topic pub: %s: not every subscriber acknowledged within 5 s\n", topic.name.c_str());
        return 1;
    }
    if (keep) {
        // State topics: stay, so that late joiners still get the sample.
        shutdown.wait();
    }
    return 0;
}

}  // namespace

void add_topic_verbs(CLI::App& pbi, bus::BusConfig& config, int& exit_code)
{
    // The option values live as long as the callbacks that read them.
    struct Options {
        double list_wait = 1.5;
        bool all_partitions = false;
        std::string topic;
        long echo_count = 0;
        double echo_timeout = 0;
        std::string fields;
        long pub_count = 1;
        double pub_rate = 10;
        double pub_wait = 3;
        long pub_subscribers = 1;
        bool pub_keep = false;
    };
    auto o = std::make_shared<Options>();
    auto* topic = pbi.add_subcommand("topic", "Look at and publish on the bus")->require_subcommand(1);

    auto* list_cmd = topic->add_subcommand("list", "Topics on the bus now, with type names and who publishes");
    list_cmd->add_option("--wait", o->list_wait, "Seconds to listen for discovery")->capture_default_str();
    list_cmd->add_flag("--all-partitions", o->all_partitions, "Also show endpoints of other partitions");
    list_cmd->callback([o, &config, &exit_code] { exit_code = list(config, o->list_wait, o->all_partitions); });

    auto* matches_cmd = topic->add_subcommand(
        "matches", "Every writer-reader pair and whether it has matched on both sides (exit 1 if one has not)");
    matches_cmd->add_option("--wait", o->list_wait, "Seconds to listen for discovery")->capture_default_str();
    matches_cmd->callback([o, &config, &exit_code] { exit_code = matches(config, o->list_wait); });

    auto* echo_cmd = topic->add_subcommand("echo", "Print every sample of a topic, one JSON line each");
    echo_cmd->add_option("TOPIC", o->topic, "Topic name, e.g. pbi/robot/state")->required();
    echo_cmd->add_option("-n,--count", o->echo_count, "Exit after this many samples (0: until Ctrl-C)");
    echo_cmd->add_option("--timeout", o->echo_timeout, "Give up after this many seconds, exit 1 (0: never)");
    echo_cmd->callback([o, &config, &exit_code] {
        if (const TopicEntry* t = topic_or_error(o->topic, exit_code)) {
            exit_code = echo(config, *t, o->echo_count, o->echo_timeout);
        }
    });

    auto* pub_cmd = topic->add_subcommand("pub", "Publish a sample given as JSON fields");
    pub_cmd->add_option("TOPIC", o->topic, "Topic name, e.g. pbi/task/request")->required();
    pub_cmd->add_option("FIELDS", o->fields, "The sample as JSON; fields left out keep their defaults")->required();
    pub_cmd->add_option("-n,--count", o->pub_count, "How many times to publish it")->capture_default_str();
    pub_cmd->add_option("-r,--rate", o->pub_rate, "Samples per second when count > 1")->capture_default_str();
    pub_cmd->add_option("--wait", o->pub_wait, "Seconds to wait for a subscriber first")->capture_default_str();
    pub_cmd->add_option("--subscribers", o->pub_subscribers,
                        "Wait for this many subscribers (e.g. a service and a recorder)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    pub_cmd->add_flag("--keep", o->pub_keep, "Stay until Ctrl-C so late joiners get state topics");
    pub_cmd->callback([o, &config, &exit_code] {
        if (const TopicEntry* t = topic_or_error(o->topic, exit_code)) {
            exit_code = pub(config, *t, o->fields, o->pub_count, o->pub_rate, o->pub_wait, o->pub_subscribers, o->pub_keep);
        }
    });
}

}  // namespace pbi::cli
