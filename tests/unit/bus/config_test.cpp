#include <cstdlib>

#include <gtest/gtest.h>

#include "bus/config.hpp"

namespace pbi::bus {
namespace {

std::string from_env_error(const char* domain)
{
    setenv("PBI_DOMAIN", domain, 1);
    try {
        BusConfig::from_env("t");
    } catch (const ConfigError& e) {
        unsetenv("PBI_DOMAIN");
        return e.what();
    }
    unsetenv("PBI_DOMAIN");
    return "no error";
}

TEST(BusConfig, ReadsDomainAndPartitionFromTheEnvironment)
{
    setenv("PBI_DOMAIN", "42", 1);
    setenv("PBI_PARTITION", "lab-3", 1);
    const BusConfig c = BusConfig::from_env("pbi-robot");
    unsetenv("PBI_DOMAIN");
    unsetenv("PBI_PARTITION");
    EXPECT_EQ(c.domain_id, 42);
    EXPECT_EQ(c.partition, "lab-3");
    EXPECT_EQ(c.participant_name.rfind("pbi-robot@", 0), 0u) << c.participant_name;
}

TEST(BusConfig, MalformedSettingsAreNamedWithTheirValue)
{
    EXPECT_EQ(from_env_error("7x"), "PBI_DOMAIN='7x': expected a DDS domain id, an integer 0..232");
    EXPECT_EQ(from_env_error("233"), "DDS domain id 233 is out of range: expected 0..232");
    BusConfig c;
    c.partition = "lab*";
    try {
        c.validate();
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "partition 'lab*': wildcard character '*' is not allowed in a PBI partition");
    }
}

}  // namespace
}  // namespace pbi::bus
