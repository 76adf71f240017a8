#include "bus/config.hpp"

#include <unistd.h>

#include <array>
#include <charconv>
#include <cstdlib>

namespace pbi::bus {

namespace {
std::string host_name()
{
    std::array<char, 256> buf{};
    if (gethostname(buf.data(), buf.size() - 1) != 0) {
        return "unknown-host";
    }
    return buf.data();
}
}  // namespace

BusConfig BusConfig::from_env(const std::string& program)
{
    BusConfig c;
    if (const char* d = std::getenv("PBI_DOMAIN"); d != nullptr && *d != '\0') {
        const std::string_view s(d);
        int value = -1;
        auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (ec != std::errc() || end != s.data() + s.size()) {
            throw ConfigError("PBI_DOMAIN='" + std::string(s) + "': expected a DDS domain id, an integer 0..232");
        }
        c.domain_id = value;
    }
    if (const char* p = std::getenv("PBI_PARTITION"); p != nullptr && *p != '\0') {
        c.partition = p;
    }
    c.participant_name = program + "@" + host_name() + ":" + std::to_string(getpid());
    c.validate();
    return c;
}

void BusConfig::validate() const
{
    if (domain_id < 0 || domain_id > 232) {
        throw ConfigError("DDS domain id " + std::to_string(domain_id) + " is out of range: expected 0..232");
    }
    for (char ch : partition) {
        // DDS partitions are fnmatch patterns; PBI's are plain names.
        if (ch == '*' || ch == '?' || ch == '[' || ch == ']' || ch == '\\') {
            throw ConfigError("partition '" + partition + "': wildcard character '" + std::string(1, ch) +
                              "' is not allowed in a PBI partition");
        }
    }
}

}  // namespace pbi::bus
