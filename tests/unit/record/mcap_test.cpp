// The MCAP writer and reader: the file layout walked byte by byte as the specification
// lays it out (https://mcap.dev/spec), both CRCs recomputed here, round trips with every
// compression, and damaged files: truncated, killed before the summary, a flipped byte.
#include <sys/resource.h>

#include <cstring>

#include <gtest/gtest.h>

#include "record/mcap.hpp"
#include "record/schema.hpp"
#include "test_util.hpp"

namespace pbi::record::test {
namespace {

TEST(Crc32, PublishedCheckValue)
{
    // The CRC-32/ISO-HDLC check value of "123456789" (the zlib / MCAP CRC).
    EXPECT_EQ(crc32("123456789", 9), 0xCBF43926U);
    EXPECT_EQ(crc32("", 0), 0U);
    // Incremental equals one shot, across the 8-byte slicing boundary.
    const std::string s = "The quick brown fox jumps over the lazy dog";
    EXPECT_EQ(crc32(s.data(), s.size()), 0x414FA339U);
    EXPECT_EQ(crc32(s.data() + 5, s.size() - 5, crc32(s.data(), 5)), 0x414FA339U);
}

TEST(Schema, IsTheIdlText)
{
    const std::string_view idl = pbi_idl_text();
    EXPECT_NE(idl.find("module pbi"), std::string_view::npos);
    EXPECT_NE(idl.find("struct RobotState"), std::string_view::npos);
    EXPECT_EQ(idl.find('\0'), std::string_view::npos);
}

// Writes `n` messages alternating over two channels, log time 1000 + 10 i.
std::filesystem::path write_file(const std::filesystem::path& dir, Compression c, uint32_t n, std::size_t chunk,
                                 bool close = true)
{
    std::string name = std::to_string(static_cast<int>(c));
    name.append(".mcap");
    const auto path = dir / name;
    Status st;
    WriterOptions o;
    o.compression = c;
    o.chunk_size = chunk;
    auto w = Writer::open(path, o, st);
    EXPECT_TRUE(st) << st.error().message();
    const uint16_t s = w->add_schema("pbi::msg::RobotState", "omgidl", "module pbi { };");
    const uint16_t a = w->add_channel(s, "pbi/a", "cdr", {{"pbi.intent", "sensor"}});
    const uint16_t b = w->add_channel(s, "pbi/b", "cdr", {});
    for (uint32_t i = 0; i < n; ++i) {
        const auto d = payload(i);
        EXPECT_TRUE(w->write(i % 2 ? b : a, i / 2, 1000 + 10 * i, 900 + 10 * i, d.data(), d.size()));
    }
    if (close) {
        EXPECT_TRUE(w->write_metadata("pbi.record", {{"dropped", "0"}}));
        EXPECT_TRUE(w->close());
    } else {
        EXPECT_TRUE(w->flush());
        w.release();  // as if killed: no summary, no footer (the fd leaks, as a dead process's would)
    }
    return path;
}

TEST(Mcap, LayoutFollowsTheSpecification)
{
    const auto dir = temp_dir("layout");
    const auto path = write_file(dir, Compression::kNone, 10, 100);
    const auto b = slurp(path);
    ASSERT_GT(b.size(), 16U);
    const unsigned char magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
    ASSERT_EQ(std::memcmp(b.data(), magic, 8), 0);
    ASSERT_EQ(std::memcmp(b.data() + b.size() - 8, magic, 8), 0);
    // Walk every record: opcode, uint64 length, content.
    std::vector<int> ops;
    std::size_t at = 8, data_end_at = 0;
    std::size_t message_index_records = 0;
    while (at < b.size() - 8) {
        const int op = b[at];
        const auto len = le<uint64_t>(b, at + 1);
        ops.push_back(op);
        if (op == 0x0F) {
            data_end_at = at;
            EXPECT_EQ(len, 4U);
            EXPECT_EQ(le<uint32_t>(b, at + 9), crc32(b.data(), at)) << "data section CRC";
        }
        if (op == 0x07) {
            ++message_index_records;
        }
        at += 9 + len;
    }
    ASSERT_EQ(at, b.size() - 8) << "records end exactly at the closing magic";
    ASSERT_GT(data_end_at, 0U);
    EXPECT_EQ(ops.front(), 0x01);  // header first
    EXPECT_EQ(ops.back(), 0x02);   // footer last
    // Header: profile "" and library "pbi-record".
    EXPECT_EQ(le<uint32_t>(b, 17), 0U);
    EXPECT_EQ(le<uint32_t>(b, 21), 10U);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 25), 10), "pbi-record");
    // Footer: summary start right after data end, summary CRC over summary + footer head.
    const std::size_t footer = b.size() - 8 - 29;
    ASSERT_EQ(b[footer], 0x02);
    const auto summary_start = le<uint64_t>(b, footer + 9);
    EXPECT_EQ(summary_start, data_end_at + 13);
    const auto summary_offset_start = le<uint64_t>(b, footer + 17);
    EXPECT_GT(summary_offset_start, summary_start);
    EXPECT_EQ(b[summary_offset_start], 0x0E);
    EXPECT_EQ(le<uint32_t>(b, footer + 25), crc32(b.data() + summary_start, footer + 25 - summary_start));
    // Chunks of ~100 bytes: each message is 9 + 22 + payload >= 47 bytes, so 2-3 per chunk,
    // and each chunk is followed by one message index per channel in it.
    const auto chunks = std::count(ops.begin(), ops.end(), 0x06);
    EXPECT_GE(chunks, 4);
    EXPECT_GE(message_index_records, static_cast<std::size_t>(chunks));
    EXPECT_EQ(std::count(ops.begin(), ops.end(), 0x08), chunks) << "one chunk index per chunk";
    EXPECT_EQ(std::count(ops.begin(), ops.end(), 0x0B), 1) << "one statistics record";
    EXPECT_EQ(std::count(ops.begin(), ops.end(), 0x03), 2) << "schema in data and in summary";
    EXPECT_EQ(std::count(ops.begin(), ops.end(), 0x04), 4) << "channels in data and in summary";
}

TEST(Mcap, MessageIndexOffsetsPointAtTheirMessages)
{
    const auto dir = temp_dir("index");
    const auto path = write_file(dir, Compression::kNone, 7, 1 << 20);  // one chunk
    const auto b = slurp(path);
    Status st;
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st) << st.error().message();
    ASSERT_EQ(r->summary().chunks.size(), 1U);
    const ChunkIndex& ci = r->summary().chunks[0];
    // Uncompressed chunk: records start after op, len, 3 x u64, u32 crc, "" , u64.
    const std::size_t records = ci.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 8;
    for (const auto& [channel, offset] : ci.message_index_offsets) {
        ASSERT_EQ(b[offset], 0x07);
        EXPECT_EQ(le<uint16_t>(b, offset + 9), channel);
        const auto n = le<uint32_t>(b, offset + 11) / 16;
        EXPECT_EQ(n, channel == 1 ? 4U : 3U);
        for (uint32_t k = 0; k < n; ++k) {
            const auto log_time = le<uint64_t>(b, offset + 15 + 16 * k);
            const auto rel = le<uint64_t>(b, offset + 15 + 16 * k + 8);
            ASSERT_EQ(b[records + rel], 0x05) << "a message record";
            EXPECT_EQ(le<uint16_t>(b, records + rel + 9), channel);
            EXPECT_EQ(le<uint64_t>(b, records + rel + 9 + 6), log_time);
        }
    }
}

// The messages of a chunk, counted from its message indexes in the file's bytes (each
// entry 16 bytes; the index's length field 11 bytes into its record).
uint64_t messages_in(const ChunkIndex& chunk, const std::vector<unsigned char>& file)
{
    uint64_t n = 0;
    for (const auto& [channel, offset] : chunk.message_index_offsets) {
        n += le<uint32_t>(file, offset + 11) / 16;
    }
    return n;
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EveryMessageBackInOrder)
{
    const auto dir = temp_dir("rt");
    const auto path = write_file(dir, GetParam(), 500, 2000);
    Status st;
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st) << st.error().message();
    const FileSummary& s = r->summary();
    EXPECT_TRUE(s.has_summary);
    EXPECT_TRUE(s.problems.empty()) << s.problems.front();
    EXPECT_EQ(s.library, "pbi-record");
    EXPECT_EQ(s.statistics.message_count, 500U);
    EXPECT_EQ(s.statistics.channel_message_counts.at(1), 250U);
    EXPECT_EQ(s.statistics.message_start_time, 1000U);
    EXPECT_EQ(s.statistics.message_end_time, 1000U + 10 * 499);
    EXPECT_EQ(s.statistics.metadata_count, 1U);
    EXPECT_EQ(s.statistics.chunk_count, s.chunks.size());
    EXPECT_GT(s.chunks.size(), 5U);
    ASSERT_EQ(s.channels.size(), 2U);
    EXPECT_EQ(s.channels.at(1).topic, "pbi/a");
    EXPECT_EQ(s.channels.at(1).metadata.at("pbi.intent"), "sensor");
    EXPECT_EQ(s.schemas.at(1).encoding, "omgidl");
    EXPECT_EQ(s.chunks[0].compression, std::string(to_string(GetParam())));
    const auto all = read_all(*r, &st);
    EXPECT_TRUE(st) << st.error().message();
    ASSERT_EQ(all.size(), 500U);
    for (uint32_t i = 0; i < all.size(); ++i) {
        EXPECT_EQ(all[i].log_time, 1000U + 10 * i);
        EXPECT_EQ(all[i].publish_time, 900U + 10 * i);
        EXPECT_EQ(all[i].channel_id, i % 2 ? 2 : 1);
        EXPECT_EQ(all[i].sequence, i / 2);
        ASSERT_EQ(all[i].data, payload(i)) << "message " << i;
    }
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4));

// Found by the mcap fuzz harness: a compressed chunk whose header claims far more
// uncompressed bytes than its data holds made the reader allocate them all (1.7 GB there).
// Now the chunk is skipped and named, and the buffer grows only with what decompresses.
// Compressed chunks only: an uncompressed one has no separate size to lie about.
class CompressedChunk : public RoundTrip {};
INSTANTIATE_TEST_SUITE_P(Compressions, CompressedChunk, ::testing::Values(Compression::kZstd, Compression::kLz4));

TEST_P(CompressedChunk, ClaimingAGigabyteIsSkippedWithoutAllocatingIt)
{
    const auto dir = temp_dir("claims");
    const auto path = write_file(dir, GetParam(), 200, 1000);
    Status st;
    const auto chunks = Reader::open(path, st)->summary().chunks;
    ASSERT_GT(chunks.size(), 2U);
    auto b = slurp(path);
    // Chunk record: opcode (1), length (8), start and end time (8 + 8), uncompressed size.
    const uint64_t size_at = chunks[1].chunk_start_offset + 1 + 8 + 16;
    const uint64_t claimed = uint64_t{1} << 30;
    std::memcpy(b.data() + size_at, &claimed, sizeof claimed);
    spit(path, b);
    // The peak RSS is measured in a child process of its own (a death test), where no
    // earlier test has raised it already.
    EXPECT_EXIT(
        {
            rusage before{};
            ::getrusage(RUSAGE_SELF, &before);
            Status child_status;
            auto child = Reader::open(path, child_status);
            (void)read_all(*child);
            rusage after{};
            ::getrusage(RUSAGE_SELF, &after);
            std::fprintf(stderr, "peak RSS grew by %ld kB\n", after.ru_maxrss - before.ru_maxrss);
            std::exit(after.ru_maxrss - before.ru_maxrss < 256 * 1024 ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "");
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st) << st.error().message();
    const auto all = read_all(*r, &st);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message().find("offset " + std::to_string(chunks[1].chunk_start_offset) + ": chunk: " +
                              std::string(to_string(GetParam())) + ": "),
              std::string::npos)
        << st.error().message();
    EXPECT_EQ(all.size(), 200U - messages_in(chunks[1], b));
}

TEST(Mcap, KilledWriterLeavesEveryFinishedChunk)
{
    const auto dir = temp_dir("killed");
    const auto path = write_file(dir, Compression::kZstd, 100, 500, /*close=*/false);
    Status st;
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st) << st.error().message();
    EXPECT_FALSE(r->summary().has_summary);
    ASSERT_FALSE(r->summary().problems.empty());
    EXPECT_NE(r->summary().problems[0].find("no footer"), std::string::npos) << r->summary().problems[0];
    EXPECT_EQ(r->summary().statistics.message_count, 100U);  // flush() wrote the last chunk
    EXPECT_EQ(read_all(*r).size(), 100U);
}

TEST(Mcap, TruncatedFileReadsUpToTheLastWholeChunk)
{
    const auto dir = temp_dir("trunc");
    const auto path = write_file(dir, Compression::kLz4, 200, 1000);
    Status st;
    auto full = Reader::open(path, st);
    ASSERT_TRUE(st);
    const auto chunks = full->summary().chunks;
    ASSERT_GT(chunks.size(), 4U);
    // Cut the file in the middle of chunk 3: chunks 0..2 remain whole.
    const ChunkIndex& cut = chunks[3];
    auto b = slurp(path);
    b.resize(cut.chunk_start_offset + cut.chunk_length / 2);
    spit(path, b);
    // Messages in chunks 0..2, counted from the intact file's indexes.
    uint64_t expected = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        expected += messages_in(chunks[i], b);
    }
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st) << st.error().message();
    const auto& problems = r->summary().problems;
    ASSERT_GE(problems.size(), 2U);
    EXPECT_NE(problems[1].find("offset " + std::to_string(cut.chunk_start_offset) + ": record 0x6"),
              std::string::npos)
        << problems[1];
    EXPECT_NE(problems[1].find("truncated"), std::string::npos) << problems[1];
    EXPECT_EQ(r->summary().statistics.message_count, expected);
    const auto all = read_all(*r, &st);
    EXPECT_TRUE(st);
    ASSERT_EQ(all.size(), expected);
    for (uint32_t i = 0; i < all.size(); ++i) {
        ASSERT_EQ(all[i].data, payload(i));
    }
}

TEST(Mcap, CorruptChunkIsSkippedAndNamed)
{
    const auto dir = temp_dir("corrupt");
    const auto path = write_file(dir, Compression::kNone, 200, 1000);
    Status st;
    auto full = Reader::open(path, st);
    const auto chunks = full->summary().chunks;
    ASSERT_GT(chunks.size(), 3U);
    // Flip a byte of a message payload in chunk 1 (the end of its records).
    auto b = slurp(path);
    const uint64_t flip = chunks[1].chunk_start_offset + chunks[1].chunk_length - 3;
    b[flip] ^= 0x40;
    spit(path, b);
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st);
    EXPECT_TRUE(r->summary().has_summary);  // the summary itself is intact
    const auto all = read_all(*r, &st);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message().find("offset " + std::to_string(chunks[1].chunk_start_offset) + ": chunk: CRC mismatch"),
              std::string::npos)
        << st.error().message();
    EXPECT_EQ(all.size(), 200U - messages_in(chunks[1], b));
}

TEST(Mcap, CorruptSummaryFallsBackToTheDataSection)
{
    const auto dir = temp_dir("badsummary");
    const auto path = write_file(dir, Compression::kZstd, 50, 400);
    auto b = slurp(path);
    const std::size_t footer = b.size() - 8 - 29;
    const auto summary_start = le<uint64_t>(b, footer + 9);
    b[summary_start + 20] ^= 0x01;
    spit(path, b);
    Status st;
    auto r = Reader::open(path, st);
    ASSERT_TRUE(st);
    EXPECT_FALSE(r->summary().has_summary);
    ASSERT_FALSE(r->summary().problems.empty());
    EXPECT_NE(r->summary().problems[0].find("summary CRC mismatch"), std::string::npos) << r->summary().problems[0];
    EXPECT_EQ(read_all(*r).size(), 50U);
}

TEST(Mcap, NotAnMcapFile)
{
    const auto dir = temp_dir("notmcap");
    spit(dir / "x.mcap", {'h', 'e', 'l', 'l', 'o'});
    Status st;
    EXPECT_EQ(Reader::open(dir / "x.mcap", st), nullptr);
    EXPECT_EQ(st.error().message(), (dir / "x.mcap").string() + ": offset 0: not an MCAP file (no MCAP magic); is it a recording?");
    EXPECT_EQ(Reader::open(dir / "missing.mcap", st), nullptr);
    EXPECT_NE(st.error().message().find("cannot open: No such file"), std::string::npos) << st.error().message();
}

TEST(Mcap, UnknownChannelIsRefused)
{
    const auto dir = temp_dir("unknown");
    Status st;
    auto w = Writer::open(dir / "u.mcap", {}, st);
    const char d[1] = {0};
    const Status bad = w->write(3, 0, 0, 0, d, 1);
    EXPECT_FALSE(bad);
    EXPECT_NE(bad.error().message().find("unknown channel 3"), std::string::npos);
}

}  // namespace
}  // namespace pbi::record::test
