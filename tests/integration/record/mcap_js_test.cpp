// Checked by a reader nobody here wrote: files written by the recorder (real PBI samples,
// the IDL schema, each compression) are read by @mcap/core in Node (tests/integration/
// record/js/check.js, installed with `npm ci` when node_modules is missing), which checks
// every message's topic, schema, sequence, times and bytes, and the CRCs. A file with a
// corrupted chunk must make it fail, so the check can fail.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cdr_bytes.hpp"
#include "process.hpp"
#include "record/recorder.hpp"
#include "record/schema.hpp"
#include "temp_dir.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string hex(const std::vector<std::byte>& b)
{
    static const char* d = "0123456789abcdef";
    std::string s;
    for (auto x : b) {
        s += d[static_cast<unsigned>(x) >> 4];
        s += d[static_cast<unsigned>(x) & 15];
    }
    return s;
}

// Writes 150 messages on three topics; returns the expected JSON for check.js.
nlohmann::json write_recording(const fs::path& path, record::Compression c)
{
    record::RecorderOptions o;
    o.output = path.string();
    o.writer.compression = c;
    o.writer.chunk_size = 4096;
    record::Status st;
    auto rec = record::Recorder::start(o, record::pbi_idl_text(), st);
    EXPECT_TRUE(rec) << st.error().message();
    const auto req = rec->add_topic({"pbi/task/request", "pbi::msg::TaskRequest", "command"});
    const auto map = rec->add_topic({"pbi/robot/map", "pbi::msg::GridMap", "state"});
    const auto glove = rec->add_topic({"pbi/glove", "pbi::msg::GloveSample", "sensor"});
    nlohmann::json expected = nlohmann::json::array();
    std::map<std::size_t, uint32_t> seq;
    for (uint32_t i = 0; i < 150; ++i) {
        const std::size_t t = i % 3 == 0 ? req : i % 3 == 1 ? map : glove;
        auto data = t == req ? example_bytes<msg::TaskRequest>(i) : t == map ? example_bytes<msg::GridMap>(i)
                                                                        : example_bytes<msg::GloveSample>(i);
        const uint64_t log = 1'700'000'000'000'000'000ULL + 16'666'667ULL * i;
        expected.push_back({{"topic", t == req ? "pbi/task/request" : t == map ? "pbi/robot/map" : "pbi/glove"},
                            {"schema", t == req   ? "pbi::msg::TaskRequest"
                                       : t == map ? "pbi::msg::GridMap"
                                                  : "pbi::msg::GloveSample"},
                            {"sequence", seq[t]++},
                            {"log_time", std::to_string(log)},
                            {"publish_time", std::to_string(log - 1000)},
                            {"data", hex(data)}});
        EXPECT_TRUE(rec->push(t, log, log - 1000, std::move(data)));
    }
    EXPECT_TRUE(rec->stop());
    return expected;
}

// Runs check.js; returns its output lines and sets `rc`.
std::vector<std::string> run_check(const fs::path& file, const fs::path& expected, int& rc)
{
    const std::string js = PBI_RECORD_JS_DIR;
    Process p({"/bin/sh", "-c",
               "cd \"$0\" && { [ -d node_modules/@mcap/core ] || npm ci --silent --no-audit --no-fund >&2; } && "
               "node check.js \"$1\" \"$2\" 2>&1",
               js, file.string(), expected.string()});
    std::vector<std::string> lines;
    while (auto l = p.read_line(180s)) {
        lines.push_back(*l);
    }
    rc = p.wait(30s).value_or(-1);
    return lines;
}

std::string joined(const std::vector<std::string>& v)
{
    std::string s;
    for (const auto& x : v) {
        s += x + "\n";
    }
    return s;
}

class McapCore : public ::testing::TestWithParam<record::Compression> {};

TEST_P(McapCore, ReadsEveryMessageOfOurFiles)
{
    const TempDir tmp("record-js");
    const fs::path& dir = tmp.path();
    const auto file = dir / ("rec_" + std::string(record::to_string(GetParam())) + ".mcap");
    const auto exp = dir / ("rec_" + std::string(record::to_string(GetParam())) + ".json");
    std::ofstream(exp) << write_recording(file, GetParam()).dump();
    int rc = -1;
    const auto out = run_check(file, exp, rc);
    EXPECT_EQ(rc, 0) << joined(out);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.back(), "mcap-check OK 150 messages") << joined(out);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapCore,
                         ::testing::Values(record::Compression::kNone, record::Compression::kZstd,
                                           record::Compression::kLz4));

TEST(McapCoreCheck, FailsOnACorruptChunk)
{
    const TempDir tmp("record-js");
    const auto file = tmp.path() / "bad.mcap";
    const auto exp = tmp.path() / "bad.json";
    std::ofstream(exp) << write_recording(file, record::Compression::kNone).dump();
    record::Status st;
    auto r = record::Reader::open(file.string(), st);
    ASSERT_TRUE(r);
    const auto chunk = r->summary().chunks.at(1);
    r.reset();
    {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(chunk.chunk_start_offset + chunk.chunk_length - 5));
        f.put('\x5a');
    }
    int rc = -1;
    const auto out = run_check(file, exp, rc);
    EXPECT_EQ(rc, 1) << joined(out);
    EXPECT_NE(joined(out).find("mcap-check:"), std::string::npos) << joined(out);
}

}  // namespace
}  // namespace pbi::testing
