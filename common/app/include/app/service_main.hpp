// The end of every service's main, so that each exits the same way:
//
//   return app::run_service("pbi-arbiter", [&] {
//       const auto config = arbiter_service::ArbiterConfig::load(flags);   // ConfigError: exit 2
//       ...build the service on a bus::Participant and run it...            // returns 0
//   });
//
// What `body` throws becomes one line on stderr, "pbi-arbiter: <what>", and the exit code:
// base::ConfigError (a config file, a flag, PBI_DOMAIN) 2, anything else 1.
#pragma once

#include <functional>
#include <string_view>

namespace pbi::app {

int run_service(std::string_view name, const std::function<int()>& body);

}  // namespace pbi::app
