// `pbi record` of a publisher process, `pbi replay` of that file into a second `pbi
// record`, each in its own process over DDS; the recorded bytes are checked against the CDR
// bytes of the samples the publisher made (msg::make_example, encoded here), and the
// replayed bytes against the recorded ones. SIGINT leaves an indexed file, SIGKILL a file
// readable up to its last chunk; `pbi record info` on a file that is not MCAP.
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "cdr_bytes.hpp"
#include "process.hpp"
#include "record/mcap.hpp"
#include "service_command.hpp"
#include "succeeded.hpp"
#include "temp_dir.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr long kCount = 40;

// topic -> messages' bytes in log-time order.
std::map<std::string, std::vector<std::vector<std::byte>>> read_topics(const fs::path& path, bool expect_intact)
{
    record::Status st;
    auto r = record::Reader::open(path, st);
    EXPECT_TRUE(r) << st.error().message();
    std::map<std::string, std::vector<std::vector<std::byte>>> out;
    if (!r) {
        return out;
    }
    if (expect_intact) {
        EXPECT_TRUE(r->summary().has_summary) << path;
        EXPECT_TRUE(r->summary().problems.empty()) << r->summary().problems.front();
    }
    EXPECT_TRUE(testing::succeeded(r->for_each_message([&](const record::Message& m) {
        const auto& ch = r->summary().channels.at(m.channel_id);
        EXPECT_EQ(r->summary().schemas.at(ch.schema_id).encoding, "omgidl");
        EXPECT_EQ(ch.message_encoding, "cdr");
        out[ch.topic].push_back(m.data);
        return true;
    }))) << path;
    return out;
}

class RecordProcesses : public ::testing::Test {
protected:
    std::vector<std::string> record_args(const fs::path& out, std::vector<std::string> more = {})
    {
        std::vector<std::string> a = {"record", "-o", out.string(), "-t", "pbi/task/request",
                                      "-t", "pbi/primitive/status", "-t", "pbi/robot/map"};
        a.insert(a.end(), more.begin(), more.end());
        return service_command("pbi", a);
    }
    void publish()
    {
        Process pub(service_command("pbi-test-record-pub", {std::to_string(kCount)}), env_);
        ASSERT_TRUE(pub.wait_for_line("published", 60s));
        ASSERT_EQ(pub.wait(20s), 0);
    }

    const std::vector<std::string> env_{unique_partition()};
    const TempDir tmp_{"record-it"};
    const fs::path& dir_ = tmp_.path();
};

TEST_F(RecordProcesses, RecordThenReplayIsByteExact)
{
    const auto a = dir_ / "a.mcap", b = dir_ / "b.mcap";
    {
        Process rec(record_args(a), env_);
        ASSERT_TRUE(rec.wait_for_line("recording 3 topics", 20s));
        publish();
        rec.signal(SIGINT);
        ASSERT_EQ(rec.wait(20s), 0);
    }
    auto got = read_topics(a, /*expect_intact=*/true);
    ASSERT_EQ(got["pbi/task/request"].size(), static_cast<std::size_t>(kCount));
    ASSERT_EQ(got["pbi/primitive/status"].size(), static_cast<std::size_t>(kCount));
    for (uint32_t i = 0; i < kCount; ++i) {
        ASSERT_EQ(got["pbi/task/request"][i], example_bytes<msg::TaskRequest>(i)) << "request " << i;
        ASSERT_EQ(got["pbi/primitive/status"][i], example_bytes<msg::PrimitiveStatus>(i)) << "status " << i;
    }
    // A state topic keeps the newest per key: the last sample always arrives (each sample
    // is its own instance here, and a reader may take several instances in key order, so
    // not necessarily last).
    const auto& maps = got["pbi/robot/map"];
    ASSERT_FALSE(maps.empty());
    EXPECT_NE(std::find(maps.begin(), maps.end(), example_bytes<msg::GridMap>(kCount - 1)), maps.end());

    {
        Process rec(record_args(b), env_);
        ASSERT_TRUE(rec.wait_for_line("recording 3 topics", 20s));
        Process rep(service_command("pbi", {"replay", a.string(), "--fast", "--wait", "20"}), env_);
        ASSERT_EQ(rep.wait(60s), 0);
        rec.signal(SIGINT);
        ASSERT_EQ(rec.wait(20s), 0);
    }
    auto again = read_topics(b, true);
    EXPECT_EQ(again["pbi/task/request"], got["pbi/task/request"]);
    EXPECT_EQ(again["pbi/primitive/status"], got["pbi/primitive/status"]);
    const auto& replayed = again["pbi/robot/map"];
    ASSERT_FALSE(replayed.empty());
    EXPECT_NE(std::find(replayed.begin(), replayed.end(), example_bytes<msg::GridMap>(kCount - 1)), replayed.end());
    for (const auto& m : replayed) {
        EXPECT_NE(std::find(maps.begin(), maps.end(), m), maps.end()) << "a replayed map that was not recorded";
    }
}

TEST_F(RecordProcesses, KilledRecorderLeavesEveryWrittenChunk)
{
    const auto a = dir_ / "a.mcap";
    Process rec(record_args(a, {"--chunk-size", "256", "--compression", "lz4", "--progress"}), env_);
    ASSERT_TRUE(rec.wait_for_line("recording 3 topics", 20s));
    publish();
    // At least one chunk went to disk (the line is printed after its write).
    const auto line = rec.wait_for_line("pbi record: chunks", 20s);
    ASSERT_TRUE(line);
    rec.signal(SIGKILL);
    ASSERT_EQ(rec.wait(20s), 128 + SIGKILL);
    const auto got = read_topics(a, /*expect_intact=*/false);
    const auto& req = got.count("pbi/task/request") ? got.at("pbi/task/request") : std::vector<std::vector<std::byte>>{};
    ASSERT_FALSE(got.empty());
    for (uint32_t i = 0; i < req.size(); ++i) {
        ASSERT_EQ(req[i], example_bytes<msg::TaskRequest>(i)) << "a prefix of what was published";
    }
    // `pbi record info` says the file is not indexed and exits 1.
    Process info(logged_command("pbi", {"record", "info", a.string()}), env_);
    bool not_indexed = false, named = false;
    while (auto l = info.read_line(10s)) {
        not_indexed = not_indexed || l->find("indexed:   no") != std::string::npos;
        named = named || l->find("no footer and closing magic") != std::string::npos;
    }
    EXPECT_TRUE(not_indexed);
    EXPECT_TRUE(named);
    EXPECT_EQ(info.wait(10s), 1);
}

TEST_F(RecordProcesses, InfoOnAFileThatIsNotMcap)
{
    const auto bad = dir_ / "notes.txt";
    std::ofstream(bad) << "not a recording\n";
    Process info(logged_command("pbi", {"record", "info", bad.string()}), env_);
    const auto l = info.read_line(10s);
    ASSERT_TRUE(l);
    EXPECT_EQ(*l, "pbi record info: " + bad.string() +
                      ": offset 0: not an MCAP file (no MCAP magic); is it a recording?");
    EXPECT_EQ(info.wait(10s), 2);
    Process rep(logged_command("pbi", {"record", "-t", "pbi/nope"}), env_);
    const auto r = rep.read_line(10s);
    ASSERT_TRUE(r);
    EXPECT_NE(r->find("--topic 'pbi/nope' is not a PBI topic"), std::string::npos) << *r;
    EXPECT_EQ(rep.wait(10s), 2);
}

}  // namespace
}  // namespace pbi::testing
