#include "app/log.hpp"

#include "base/error.hpp"

#include <spdlog/sinks/stdout_sinks.h>

namespace pbi::app {

void init_logging(const std::string& service, std::string_view level)
{
    const auto lvl = spdlog::level::from_str(std::string(level));
    if (lvl == spdlog::level::off && level != "off") {
        throw base::ConfigError("log level '" + std::string(level) +
                               "': expected trace, debug, info, warn, error or off");
    }
    auto logger = spdlog::stderr_logger_mt(service);
    logger->set_pattern("ts=%Y-%m-%dT%H:%M:%S.%eZ level=%l service=%n %v", spdlog::pattern_time_type::utc);
    logger->set_level(lvl);
    spdlog::set_default_logger(logger);
}

std::string quoted(std::string_view value)
{
    if (!value.empty() && value.find_first_of(" \"=\t\n") == std::string_view::npos) {
        return std::string(value);
    }
    std::string q = "\"";
    for (char c : value) {
        if (c == '"' || c == '\\') {
            q += '\\';
        }
        q += c == '\n' ? ' ' : c;
    }
    return q + "\"";
}

}  // namespace pbi::app
