// Fast DDS and Cyclone DDS builds of PBI, in separate processes, exchange every topic
// type with every field set, both directions. This holds only while the IDL types are
// @final, the encoding XCDR1 and Fast DDS's type information off (RECIPES.md); breaking
// any of them makes data stop flowing, and this test fail.
#include <gtest/gtest.h>

#include <bus/topics.hpp>

#include "process.hpp"
#include "service_command.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

void exchange(const std::string& sender, const std::string& receiver)
{
    const std::vector<std::string> env{unique_partition()};
    Process rx(service_command("pbi-test-interop-peer-" + receiver, {"receive"}), env);
    Process tx(service_command("pbi-test-interop-peer-" + sender, {"send"}), env);
    ASSERT_EQ(rx.read_line(60s).value_or("timeout"), "ready");
    ASSERT_EQ(tx.read_line(60s).value_or("timeout"), "matched");
    tx.write("go\n");
    int ok = 0;
    std::string log;
    while (auto line = rx.read_line(90s)) {
        log += *line + "\n";
        ok += line->rfind("ok ", 0) == 0;
        EXPECT_NE(line->rfind("mismatch", 0), 0u) << *line;
    }
    EXPECT_EQ(rx.wait(30s), 0) << log;
    int topics = 0;
    bus::for_each_topic([&](const auto&) { ++topics; });
    EXPECT_EQ(ok, topics + 1) << "every topic and the benchmark type\n" << log;
    EXPECT_EQ(tx.wait_for_line("sent", 30s).value_or("no 'sent'"), "sent");
    EXPECT_EQ(tx.wait(30s), 0);
}

TEST(Interop, FastDdsPublisherToCycloneSubscriber) { exchange("fastdds", "cyclonedds"); }
TEST(Interop, CycloneDdsPublisherToFastDdsSubscriber) { exchange("cyclonedds", "fastdds"); }

}  // namespace
}  // namespace pbi::testing
