// Structured logs: one logfmt line per event on stderr,
//   ts=2026-12-13T10:00:00.123Z level=info service=pbi-robot msg="..." key=value
#pragma once

#include <string>
#include <string_view>

#include <spdlog/spdlog.h>

#include "base/status.hpp"

namespace pbi::app {

// Installs the default logger for a service. `level` is trace, debug, info, warn, error;
// throws base::ConfigError naming the value otherwise (a service exits 2 on it).
void init_logging(const std::string& service, std::string_view level = "info");

// Quotes a value for a logfmt field when it needs it.
std::string quoted(std::string_view value);

// A write on `topic` that the middleware refused (bus::Status), as one warning line;
// nothing when `s` is a success.
inline void warn_if_failed(const base::Status& s, std::string_view topic)
{
    if (!s) {
        spdlog::warn("write failed topic={} reason={}", topic, app::quoted(s.error().message()));
    }
}

}  // namespace pbi::app
