// Where a participant lives on the network. Parallel runs (tests, two labs on one
// LAN) are kept apart by domain id and partition, never by timing.
#pragma once

#include <string>

#include "base/error.hpp"

namespace pbi::bus {

// Thrown while configuring only; the message is one line naming the setting and value.
using base::ConfigError;

struct BusConfig {
    int domain_id = 0;              // DDS domain, 0..232; env PBI_DOMAIN
    std::string partition = "pbi";  // every PBI reader and writer joins it; env PBI_PARTITION
    std::string participant_name;   // shown by `pbi topic list`; "<program>@<host>:<pid>"
    std::string user_data;          // the participant's USER_DATA, e.g. ROS 2's "enclave=/;" ("": none)

    // Reads PBI_DOMAIN and PBI_PARTITION over the defaults above. Throws ConfigError
    // naming the variable and its value when one is malformed.
    static BusConfig from_env(const std::string& program);

    // Throws ConfigError when a field is out of range.
    void validate() const;
};

}  // namespace pbi::bus
