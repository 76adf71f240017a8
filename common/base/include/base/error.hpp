// The errors of every PBI library.
//
// Configuring (a service's YAML, an environment variable, a policy file) throws ConfigError:
// one line naming the file, line, key or variable and the value. It is the one type a main
// catches to exit with 2.
#pragma once

#include <stdexcept>

namespace pbi::base {

class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace pbi::base
