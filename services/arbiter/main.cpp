// pbi-arbiter: prioritized, preemptive task execution (thesis 5.3). Reads its config and
// the arbitration policy tree, then runs arbitration::Arbiter over the bus until SIGINT
// or SIGTERM. Topics and behaviour: common/arbitration/include/arbitration/arbiter.hpp.
// On exit every robot with a primitive running gets a Stop.
#include <poll.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "app/config.hpp"
#include "app/log.hpp"
#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "arbitration/arbiter.hpp"
#include "bus/bus.hpp"
#include "bus_adapter.hpp"

using namespace pbi;

namespace {

struct ServiceConfig {
    arbitration::ArbiterConfig arbiter;
    std::string policy;               // policy tree file; empty: the built-in tree
    std::string log_level = "info";
    long batch_limit = 256;           // inbound samples handled between status publications
    arbiter_service::OverloadConfig overload;  // inbox lanes and the per-robot task bound
};

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The Stop lane is drained ahead of the others, so a Stop or a cancel can be handled before
// requests that arrived earlier. Those would have started before it and been dropped by it
// (both drop every task): an execute request for a robot older than a Stop or cancel
// already handled for it is refused instead, counted and answered, so the robot does not
// move after it.
class StopOrder {
public:
    void stopped(const msg::TaskRequest& r, uint64_t seq)
    {
        auto& s = newest_[r.robot_id()];
        s = std::max(s, seq);
    }
    bool overtaken(const msg::TaskRequest& r, uint64_t seq) const
    {
        const auto it = newest_.find(r.robot_id());
        return it != newest_.end() && seq < it->second;
    }

private:
    std::map<std::string, uint64_t> newest_;  // robot -> arrival number of its newest Stop handled
};

void handle(arbitration::Arbiter& a, arbiter_service::Overload& overload, StopOrder& order,
            arbiter_service::Inbound& item)
{
    const int64_t now = now_ns();
    if (auto* q = std::get_if<arbiter_service::ArrivedRequest>(&item)) {
        const msg::TaskRequest& r = q->request;
        const bool drops_all = arbiter_service::drops_every_task(r);
        if (arbiter_service::is_execute(r) && !drops_all && order.overtaken(r, q->seq)) {
            overload.refuse(r, arbiter_service::Refusal::kOvertaken);
            return;
        }
        if (drops_all) order.stopped(r, q->seq);
        if (overload.admit(r)) {
            a.on_request(r, now);
        }
    } else if (auto* s = std::get_if<msg::PrimitiveStatus>(&item)) {
        a.on_primitive_status(*s, now);
    } else if (auto* c = std::get_if<msg::RobotCapabilities>(&item)) {
        spdlog::info("capabilities robot_id={} kind={} primitives={}", c->robot_id(), c->robot_kind(), c->primitives().size());
        a.on_capabilities(*c, now);
    } else {
        a.on_program(std::get<msg::Program>(item));
    }
}

std::size_t lane(arbiter_service::Lane l) { return static_cast<std::size_t>(l); }

// The refusals of the last period as REJECT decisions on pbi/task/status (the robot's
// status as it stands, its last decision the refused request), and a summary line at
// most once a second.
void answer(arbitration::Arbiter& a, arbiter_service::Overload& overload, arbiter_service::BusOutputs& outputs,
            const arbiter_service::Inbox& inbox)
{
    const auto now = std::chrono::steady_clock::now();
    for (const auto& r : overload.take_answers(now)) {
        auto s = a.status(r.robot_id, now_ns());
        if (!s) {
            continue;  // a robot it does not know: counted and logged, no status instance of its own
        }
        s->last_outcome(msg::ARBITRATION_REJECT);
        s->last_request_id(r.request_id);
        s->last_reason(r.reason);
        outputs.status(*s);
    }
    if (overload.log_due(now)) {
        spdlog::warn("overload received={} accepted={} refused={} rate_limited={} dropped={} request_lane={} "
                     "reason=\"requests refused (over request_rate={}/s of their source, or the robot's tasks at "
                     "max_pending={}) or dropped (inbox lane full); each source is answered with a REJECT on "
                     "pbi/task/status\"",
                     overload.received(), overload.accepted(), overload.refused(), overload.rate_limited(),
                     overload.dropped(), inbox.size(lane(arbiter_service::Lane::kOrdinary)),
                     overload.config().request_rate, overload.config().max_pending);
    }
}

int run(app::ShutdownSignal& stop, arbitration::Arbiter& arbiter, arbiter_service::BusOutputs& outputs,
        arbiter_service::Overload& overload, arbiter_service::Inbox& inbox, std::size_t batch)
{
    pollfd fds[2] = {{stop.fd(), POLLIN, 0}, {inbox.fd(), POLLIN, 0}};
    int64_t next = now_ns();
    const std::size_t stops = lane(arbiter_service::Lane::kStop);
    StopOrder order;
    for (;;) {
        const int64_t wait = std::max<int64_t>(0, next - now_ns());
        const timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
        if (::ppoll(fds, 2, &ts, nullptr) < 0 && errno != EINTR) {
            throw std::system_error(errno, std::generic_category(), "ppoll");
        }
        if (fds[0].revents & POLLIN) {
            return stop.wait_for(std::chrono::nanoseconds(0));
        }
        if (fds[1].revents & POLLIN) {
            for (auto& item : inbox.drain(batch)) {
                // A Stop that arrives while a batch is handled goes before the rest of it.
                if (inbox.waiting(stops)) {
                    for (auto& s : inbox.drain_lane(stops)) {
                        handle(arbiter, overload, order, s);
                    }
                }
                handle(arbiter, overload, order, item);
            }
        }
        const int64_t now = now_ns();
        arbiter.tick(now);
        answer(arbiter, overload, outputs, inbox);
        next = arbiter.next_tick(now);
        if (overload.refused() + overload.dropped() > 0) {
            next = std::min<int64_t>(next, now + static_cast<int64_t>(overload.config().answer_period * 1e9));
        }
    }
}

}  // namespace

int main(int argc, char** argv)
{
    app::ShutdownSignal stop;
    CLI::App cli{"pbi-arbiter: prioritized, preemptive task execution; TaskRequest in, PrimitiveCommand out"};
    std::string config_path, log_level;
    cli.add_option("--config", config_path, "YAML config file (e.g. deploy/arbiter.yaml); defaults without one");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    CLI11_PARSE(cli, argc, argv);

    ServiceConfig cfg;
    std::optional<arbitration::PolicyTree> policy;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        const std::filesystem::path dir =
            config_path.empty() ? std::filesystem::path(".") : std::filesystem::absolute(config_path).parent_path();
        file.read("log_level", cfg.log_level);
        file.read("policy", cfg.policy);
        file.read("heartbeat_period", cfg.arbiter.heartbeat_period, {.min = 0.005, .max = 10});
        file.read("status_min_period", cfg.arbiter.status_min_period, {.min = 0, .max = 1});
        auto read_size = [&file](const char* key, std::size_t& v, double min, double max) {
            long n = static_cast<long>(v);
            file.read(key, n, {.min = min, .max = max});
            v = static_cast<std::size_t>(n);
        };
        read_size("status_coalesce_above", cfg.arbiter.status_coalesce_above, 0, 1000000);
        read_size("status_list_limit", cfg.arbiter.status_list_limit, 1, 100000);
        file.read("batch_limit", cfg.batch_limit, {.min = 1, .max = 1000000});
        read_size("unknown_robot_limit", cfg.arbiter.unknown_robot_limit, 0, 100000);
        // The statuses list at most status_list_limit tasks: the count admit() sees.
        read_size("max_pending", cfg.overload.max_pending, 0, static_cast<double>(cfg.arbiter.status_list_limit));
        read_size("inbox_requests", cfg.overload.request_lane, 1, 10'000'000);
        read_size("inbox_urgent", cfg.overload.stop_lane, 1, 10'000'000);
        cfg.overload.outranking_lane = cfg.overload.stop_lane;
        read_size("inbox_service", cfg.overload.service_lane, 1, 10'000'000);
        file.read("request_rate", cfg.overload.request_rate, {.min = 0, .max = 1e6});
        file.read("request_burst", cfg.overload.request_burst, {.min = 1, .max = 1e7});
        file.read("robot_request_rate", cfg.overload.robot_request_rate, {.min = 0, .max = 1e6});
        file.read("robot_request_burst", cfg.overload.robot_request_burst, {.min = 1, .max = 1e7});
        file.reject_unknown();
        if (!log_level.empty()) {
            cfg.log_level = log_level;
        }
        if (cfg.policy.empty()) {
            policy = arbitration::PolicyTree::builtin();
        } else {
            const std::filesystem::path p = dir / cfg.policy;  // an absolute policy path stays as it is
            policy = arbitration::PolicyTree::load(p.string());
        }
        app::init_logging("pbi-arbiter", cfg.log_level);
    } catch (const std::exception& e) {
        std::cerr << "pbi-arbiter: " << e.what() << '\n';
        return 2;
    }

    int code = 0;
    try {
        bus::Participant participant(bus::BusConfig::from_env("pbi-arbiter"));
        arbiter_service::BusOutputs outputs(participant);
        arbiter_service::Overload overload(cfg.overload);
        outputs.watch(overload);
        arbiter_service::Inbox inbox({cfg.overload.stop_lane, cfg.overload.outranking_lane, cfg.overload.service_lane,
                                      cfg.overload.request_lane});
        arbitration::Arbiter arbiter(cfg.arbiter, *policy, outputs);
        // A sample with a NaN or infinite field is refused here, counted and logged. A
        // request goes on its lane (Overload::classify); one that finds it full is dropped,
        // counted and answered; a robot's sample that finds its lane full is counted.
        app::Refusals refusals;
        auto push = [&inbox, &refusals](const auto& sample, const bus::SampleInfo& info) {
            using T = std::decay_t<decltype(sample)>;
            if (info.valid_data && !refusals.non_finite(msg::TypeName<T>::value, sample)) {
                inbox.push(sample, lane(arbiter_service::Lane::kService));
            }
        };
        std::atomic<uint64_t> arrivals{0};  // a request's place in arrival order
        auto requests = participant.subscriber(bus::topics::kTaskRequest, [&](const msg::TaskRequest& s,
                                                                              const bus::SampleInfo& i) {
            if (!i.valid_data) return;
            overload.note_received();
            if (refusals.non_finite(msg::TypeName<msg::TaskRequest>::value, s)) return;
            if (!overload.within_rate(s, std::chrono::steady_clock::now())) return;
            if (!inbox.push(arbiter_service::ArrivedRequest{s, ++arrivals}, lane(overload.classify(s)))) {
                overload.refuse(s, arbiter_service::Refusal::kInboxFull);
            }
        });
        auto statuses = participant.subscriber(bus::topics::kPrimitiveStatus,
                                               [&](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) { push(s, i); });
        auto caps = participant.subscriber(bus::topics::kRobotCapabilities,
                                           [&](const msg::RobotCapabilities& s, const bus::SampleInfo& i) { push(s, i); });
        auto programs = participant.subscriber(bus::topics::kProgramLibrary,
                                               [&](const msg::Program& s, const bus::SampleInfo& i) { push(s, i); });
        spdlog::info("active policy={} rules={} heartbeat_s={}", cfg.policy.empty() ? "builtin" : cfg.policy,
                     policy->rules().size(), cfg.arbiter.heartbeat_period);
        try {
            const int sig = run(stop, arbiter, outputs, overload, inbox, static_cast<std::size_t>(cfg.batch_limit));
            arbiter.shutdown("shutdown: pbi-arbiter received signal " + std::to_string(sig), now_ns());
            spdlog::info("stopped signal={}", sig);
            if (refusals.total() > 0) {
                spdlog::warn("stopped refused={} (samples with a non-finite value)", refusals.total());
            }
            const uint64_t lost_service = inbox.dropped(lane(arbiter_service::Lane::kService));
            // Requests still in the inbox at the signal: never decided (the shutdown drops every task anyway).
            const std::size_t waiting = inbox.size(lane(arbiter_service::Lane::kStop)) +
                                        inbox.size(lane(arbiter_service::Lane::kOutranking)) +
                                        inbox.size(lane(arbiter_service::Lane::kOrdinary));
            if (overload.refused() + overload.dropped() + lost_service > 0) {
                spdlog::warn("stopped overload received={} accepted={} refused={} rate_limited={} dropped={} "
                             "non_finite={} waiting={} service_dropped={} max_pending={} inbox_requests={} "
                             "request_lane_high_water={}",
                             overload.received(), overload.accepted(), overload.refused(), overload.rate_limited(),
                             overload.dropped(),
                             refusals.count(msg::TypeName<msg::TaskRequest>::value), waiting, lost_service,
                             cfg.overload.max_pending, cfg.overload.request_lane,
                             inbox.high_water(lane(arbiter_service::Lane::kOrdinary)));
            } else {
                spdlog::info("stopped overload received={} accepted={} refused=0 dropped=0", overload.received(),
                             overload.accepted());
            }
        } catch (const std::exception& e) {
            arbiter.shutdown(std::string("pbi-arbiter failed: ") + e.what(), now_ns());
            spdlog::error("failed reason=\"{}\"", e.what());
            code = 1;
        }
        outputs.flush(std::chrono::milliseconds(1000));
    } catch (const bus::ConfigError& e) {
        std::cerr << "pbi-arbiter: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbi-arbiter: " << e.what() << '\n';
        return 1;
    }
    return code;
}
