#include "display_service/service.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <system_error>

#include <spdlog/spdlog.h>

#include "app/service_loop.hpp"

namespace pbi::display_service {

namespace {

int64_t wall_clock_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name()
{
    char buf[256] = {};
    return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string("localhost");
}

// Jobs the loop runs per wake before it looks at the signal again.
constexpr std::size_t kJobsPerWake = 100;

}  // namespace

DisplayService::DisplayService(const DisplayConfig& config, bus::Participant& participant, web::Assets assets,
                               DisplayCore::Clock now)
    : config_(config), participant_(participant), outputs_(participant),
      hub_({.event_history = config.event_history}),
      core_(config, hub_, outputs_, now ? std::move(now) : wall_clock_ns,
            "pbi-display@" + host_name() + ":" + std::to_string(::getpid()))
{
    try {
        server_ = std::make_unique<web::Server>(config_.server, hub_, std::move(assets),
                                                [this](const std::string& client, const std::string& text) {
                                                    return on_client_message(client, text);
                                                });
    } catch (const std::system_error& e) {
        throw app::ConfigError(e.what());  // the address and port, as the server names them
    }
}

std::string DisplayService::on_client_message(const std::string& client, const std::string& text)
{
    const uint64_t before = core_.refused();
    std::string reply = core_.on_client_message(client, text);
    const uint64_t after = core_.refused();
    // The first refusals, then every 100th (a flood stays quiet).
    if (after != before && (after <= 10 || after % 100 == 0)) {
        spdlog::warn("refused client={} refused={} unauthorised={} reply={:.200}", client, after,
                     core_.refused_unauthorised(), reply);
    }
    return reply;
}

int DisplayService::run(app::ShutdownSignal& stop)
{
    {
        JobQueue jobs, ghost_jobs(64);
        Worker ghosts(ghost_jobs);
        BusInputs inputs(participant_, core_, jobs, ghost_jobs);
        app::ServiceLoop loop(stop);
        loop.watch(jobs.fd(), [&jobs] { jobs.run(kJobsPerWake); });
        server_->start();
        const std::string& address = config_.server.address;
        const std::string shown = address == "0.0.0.0" || address == "::" ? "localhost" : address;
        std::cout << "pbi-display: open http://" << shown << ":" << server_->port() << "/" << std::endl;
        spdlog::info("active url=http://{}:{}/ address={} partition={} control={}", shown, server_->port(), address,
                     participant_.config().partition, config_.access_token.empty() ? "anyone" : "token");
        if (!config_.access_token.empty()) {
            std::cout << "pbi-display: control needs the access token: open http://" << shown << ":" << server_->port()
                      << "/?token=<token>" << std::endl;
        }
        const int sig = loop.run();
        spdlog::info("stopping signal={} clients={} refused={} unauthorised={}", sig, server_->clients(), core_.refused(),
                     core_.refused_unauthorised());
        server_->stop();
    }
    outputs_.flush(std::chrono::milliseconds(500));
    return 0;
}

}  // namespace pbi::display_service
