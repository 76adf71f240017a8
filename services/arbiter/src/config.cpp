#include "arbiter_service/config.hpp"

#include <exception>
#include <filesystem>

#include "app/log.hpp"

namespace pbi::arbiter_service {

ArbiterServiceConfig ArbiterServiceConfig::load(app::ConfigFile& file)
{
    ArbiterServiceConfig c;
    file.read("log_level", c.log_level);
    file.read("policy", c.policy);
    file.read("heartbeat_period", c.arbiter.heartbeat_period, {.min = 0.005, .max = 10});
    file.read("status_min_period", c.arbiter.status_min_period, {.min = 0, .max = 1});
    auto read_size = [&file](const char* key, std::size_t& v, double min, double max) {
        long n = static_cast<long>(v);
        file.read(key, n, {.min = min, .max = max});
        v = static_cast<std::size_t>(n);
    };
    read_size("status_coalesce_above", c.arbiter.status_coalesce_above, 0, 1000000);
    read_size("status_list_limit", c.arbiter.status_list_limit, 1, 100000);
    file.read("batch_limit", c.batch_limit, {.min = 1, .max = 1000000});
    read_size("unknown_robot_limit", c.arbiter.unknown_robot_limit, 0, 100000);
    // The statuses list at most status_list_limit tasks: the count admit() sees.
    read_size("max_pending", c.overload.max_pending, 0, static_cast<double>(c.arbiter.status_list_limit));
    read_size("inbox_requests", c.overload.request_lane, 1, 10'000'000);
    read_size("inbox_urgent", c.overload.stop_lane, 1, 10'000'000);
    c.overload.outranking_lane = c.overload.stop_lane;
    read_size("inbox_service", c.overload.service_lane, 1, 10'000'000);
    file.read("request_rate", c.overload.request_rate, {.min = 0, .max = 1e6});
    file.read("request_burst", c.overload.request_burst, {.min = 1, .max = 1e7});
    file.read("robot_request_rate", c.overload.robot_request_rate, {.min = 0, .max = 1e6});
    file.read("robot_request_burst", c.overload.robot_request_burst, {.min = 1, .max = 1e7});
    file.reject_unknown();
    return c;
}

ArbiterSetup configure(const std::string& config_path, const std::string& log_level)
{
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        const std::filesystem::path dir =
            config_path.empty() ? std::filesystem::path(".") : std::filesystem::absolute(config_path).parent_path();
        ArbiterServiceConfig config = ArbiterServiceConfig::load(file);
        if (!log_level.empty()) {
            config.log_level = log_level;
        }
        arbitration::PolicyTree policy = config.policy.empty()
                                             ? arbitration::PolicyTree::builtin()
                                             : arbitration::PolicyTree::load((dir / config.policy).string());
        app::init_logging("pbi-arbiter", config.log_level);
        return {std::move(config), std::move(policy)};
    } catch (const app::ConfigError&) {
        throw;
    } catch (const std::exception& e) {
        // A policy file's PolicyError (not a ConfigError): configuring failed, and the
        // message says where.
        throw app::ConfigError(e.what());
    }
}

}  // namespace pbi::arbiter_service
