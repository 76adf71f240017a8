// pbi-arbiter: prioritized, preemptive task execution (thesis 5.3). Reads its config and
// the arbitration policy tree, then runs arbitration::Arbiter over the bus until SIGINT
// or SIGTERM. Topics and behaviour: common/arbitration/include/arbitration/arbiter.hpp.
// On exit every robot with a primitive running gets a Stop.
#include <poll.h>

#include <chrono>
#include <filesystem>
#include <iostream>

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
    long max_pending = 0;             // suspended + queued tasks per robot beyond which requests
                                      // that would only queue are refused (BusOutputs::admit); 0: never
};

int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void handle(arbitration::Arbiter& a, arbiter_service::BusOutputs& outputs, std::size_t max_pending,
            arbiter_service::Inbound& item)
{
    const int64_t now = now_ns();
    if (auto* q = std::get_if<msg::TaskRequest>(&item)) {
        if (outputs.admit(*q, max_pending)) {
            a.on_request(*q, now);
        }
    } else if (auto* s = std::get_if<msg::PrimitiveStatus>(&item)) {
        a.on_primitive_status(*s, now);
    } else if (auto* c = std::get_if<msg::RobotCapabilities>(&item)) {
        spdlog::info("capabilities robot_id={} kind={} primitives={}", c->robot_id(), c->robot_kind(), c->primitives().size());
        a.on_capabilities(*c);
    } else {
        a.on_program(std::get<msg::Program>(item));
    }
}

int run(app::ShutdownSignal& stop, arbitration::Arbiter& arbiter, arbiter_service::BusOutputs& outputs,
        arbiter_service::Inbox& inbox, std::size_t batch, std::size_t max_pending)
{
    pollfd fds[2] = {{stop.fd(), POLLIN, 0}, {inbox.fd(), POLLIN, 0}};
    int64_t next = now_ns();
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
                handle(arbiter, outputs, max_pending, item);
            }
        }
        const int64_t now = now_ns();
        arbiter.tick(now);
        next = arbiter.next_tick(now);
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
        long coalesce = static_cast<long>(cfg.arbiter.status_coalesce_above);
        file.read("status_coalesce_above", coalesce, {.min = 0, .max = 1000000});
        cfg.arbiter.status_coalesce_above = static_cast<std::size_t>(coalesce);
        long limit = static_cast<long>(cfg.arbiter.status_list_limit);
        file.read("status_list_limit", limit, {.min = 1, .max = 100000});
        cfg.arbiter.status_list_limit = static_cast<std::size_t>(limit);
        file.read("batch_limit", cfg.batch_limit, {.min = 1, .max = 1000000});
        // The statuses list at most status_list_limit tasks: the count admit() sees.
        file.read("max_pending", cfg.max_pending, {.min = 0, .max = static_cast<double>(cfg.arbiter.status_list_limit)});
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
        arbiter_service::Inbox inbox;
        arbitration::Arbiter arbiter(cfg.arbiter, *policy, outputs);
        // A sample with a NaN or infinite field is refused here, counted and logged.
        app::Refusals refusals;
        auto push = [&inbox, &refusals](const auto& sample, const bus::SampleInfo& info) {
            using T = std::decay_t<decltype(sample)>;
            if (info.valid_data && !refusals.non_finite(msg::TypeName<T>::value, sample)) {
                inbox.push(sample);
            }
        };
        auto requests = participant.subscriber(bus::topics::kTaskRequest,
                                               [&](const msg::TaskRequest& s, const bus::SampleInfo& i) { push(s, i); });
        auto statuses = participant.subscriber(bus::topics::kPrimitiveStatus,
                                               [&](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) { push(s, i); });
        auto caps = participant.subscriber(bus::topics::kRobotCapabilities,
                                           [&](const msg::RobotCapabilities& s, const bus::SampleInfo& i) { push(s, i); });
        auto programs = participant.subscriber(bus::topics::kProgramLibrary,
                                               [&](const msg::Program& s, const bus::SampleInfo& i) { push(s, i); });
        spdlog::info("active policy={} rules={} heartbeat_s={}", cfg.policy.empty() ? "builtin" : cfg.policy,
                     policy->rules().size(), cfg.arbiter.heartbeat_period);
        try {
            const int sig = run(stop, arbiter, outputs, inbox, static_cast<std::size_t>(cfg.batch_limit),
                                static_cast<std::size_t>(cfg.max_pending));
            arbiter.shutdown("shutdown: pbi-arbiter received signal " + std::to_string(sig), now_ns());
            spdlog::info("stopped signal={}", sig);
            if (refusals.total() > 0) {
                spdlog::warn("stopped refused={} (samples with a non-finite value)", refusals.total());
            }
            if (outputs.refused() > 0) {
                spdlog::warn("stopped overload refused={} (requests that would have queued behind max_pending={})",
                             outputs.refused(), cfg.max_pending);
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
