// The recorder without a bus: what is pushed is what is in the files, split by size or by
// log time into numbered files, and a full queue is counted, not silent.
#include <gtest/gtest.h>

#include "record/recorder.hpp"
#include "succeeded.hpp"
#include "test_util.hpp"

namespace pbi::record::test {
namespace {

TEST(Recorder, SplitFileNames)
{
    EXPECT_EQ(split_file_name("run.mcap", 0), "run.mcap");
    EXPECT_EQ(split_file_name("a.b/run.mcap", 3), "a.b/run_003.mcap");
    EXPECT_EQ(split_file_name("a.b/run", 12), "a.b/run_012");
}

std::vector<Message> read_files(const std::vector<std::string>& files, std::vector<std::string>* topics = nullptr)
{
    std::vector<Message> all;
    for (const auto& f : files) {
        Status st;
        auto r = Reader::open(f, st);
        EXPECT_TRUE(st) << st.error().message();
        EXPECT_TRUE(r->summary().has_summary) << f;
        EXPECT_TRUE(r->summary().problems.empty()) << f;
        EXPECT_TRUE(testing::succeeded(r->for_each_message([&](const Message& m) {
            if (topics) {
                topics->push_back(r->summary().channels.at(m.channel_id).topic);
            }
            all.push_back(m);
            return true;
        }))) << f;
    }
    return all;
}

TEST(Recorder, WritesEveryPushedMessageWithSchemaAndIntent)
{
    const auto dir = temp_dir("recorder");
    RecorderOptions o;
    o.output = dir / "run.mcap";
    Status st;
    auto rec = Recorder::start(o, "module pbi {};", st);
    ASSERT_TRUE(st) << st.error().message();
    const auto a = rec->add_topic({"pbi/robot/state", "pbi::msg::RobotState", "sensor"});
    const auto b = rec->add_topic({"pbi/robot/map", "pbi::msg::GridMap", "state"});
    for (uint32_t i = 0; i < 300; ++i) {
        EXPECT_TRUE(rec->push(i % 3 ? a : b, 5000 + i, 4000 + i, payload(i)));
    }
    ASSERT_TRUE(rec->stop());
    const auto c = rec->counters();
    EXPECT_EQ(c.received, 300U);
    EXPECT_EQ(c.written, 300U);
    EXPECT_EQ(c.dropped, 0U);
    ASSERT_EQ(c.files.size(), 1U);
    std::vector<std::string> topics;
    const auto all = read_files(c.files, &topics);
    ASSERT_EQ(all.size(), 300U);
    for (uint32_t i = 0; i < 300; ++i) {
        EXPECT_EQ(all[i].data, payload(i));
        EXPECT_EQ(all[i].log_time, 5000U + i);
        EXPECT_EQ(all[i].publish_time, 4000U + i);
        EXPECT_EQ(topics[i], i % 3 ? "pbi/robot/state" : "pbi/robot/map");
    }
    Status rs;
    auto r = Reader::open(c.files[0], rs);
    const auto& s = r->summary();
    ASSERT_EQ(s.schemas.size(), 2U);
    EXPECT_EQ(s.schemas.at(s.channels.at(1).schema_id).data, "module pbi {};");
    EXPECT_EQ(s.channels.at(2).metadata.at("pbi.intent"), "sensor");
    EXPECT_EQ(s.statistics.metadata_count, 1U);
}

TEST(Recorder, SplitsBySize)
{
    const auto dir = temp_dir("split-size");
    RecorderOptions o;
    o.output = dir / "run.mcap";
    o.writer.chunk_size = 512;
    o.split_bytes = 2000;
    Status st;
    auto rec = Recorder::start(o, "x", st);
    const auto a = rec->add_topic({"pbi/glove", "pbi::msg::GloveSample", "sensor"});
    for (uint32_t i = 0; i < 400; ++i) {
        rec->push(a, i, i, payload(i));
    }
    ASSERT_TRUE(rec->stop());
    const auto c = rec->counters();
    EXPECT_GT(c.files.size(), 3U);
    EXPECT_EQ(c.files[1], (dir / "run_001.mcap").string());
    const auto all = read_files(c.files);
    ASSERT_EQ(all.size(), 400U);
    for (uint32_t i = 0; i < 400; ++i) {
        EXPECT_EQ(all[i].data, payload(i));
    }
}

TEST(Recorder, SplitsByLogTime)
{
    const auto dir = temp_dir("split-time");
    RecorderOptions o;
    o.output = dir / "run.mcap";
    o.split_seconds = 1.0;
    Status st;
    auto rec = Recorder::start(o, "x", st);
    const auto a = rec->add_topic({"pbi/glove", "pbi::msg::GloveSample", "sensor"});
    // 10 messages 0.25 s apart: 0..0.75 s, 1.0..1.75 s, 2.0..2.25 s.
    for (uint32_t i = 0; i < 10; ++i) {
        rec->push(a, 250'000'000ULL * i, 0, payload(i));
    }
    ASSERT_TRUE(rec->stop());
    const auto c = rec->counters();
    ASSERT_EQ(c.files.size(), 3U);
    std::vector<std::size_t> counts;
    for (const auto& f : c.files) {
        counts.push_back(read_files({f}).size());
    }
    EXPECT_EQ(counts, (std::vector<std::size_t>{4, 4, 2}));
}

TEST(Recorder, FullQueueIsCountedPerTopic)
{
    const auto dir = temp_dir("drop");
    RecorderOptions o;
    o.output = dir / "run.mcap";
    o.queue_bytes = 10;  // smaller than any payload: every push is refused
    Status st;
    auto rec = Recorder::start(o, "x", st);
    const auto a = rec->add_topic({"pbi/glove", "pbi::msg::GloveSample", "sensor"});
    for (uint32_t i = 0; i < 5; ++i) {
        EXPECT_FALSE(rec->push(a, i, i, payload(i)));
    }
    ASSERT_TRUE(rec->stop());
    const auto c = rec->counters();
    EXPECT_EQ(c.dropped, 5U);
    EXPECT_EQ(c.dropped_by_topic.at("pbi/glove"), 5U);
    EXPECT_EQ(c.written, 0U);
}

TEST(Recorder, UnwritableOutputIsOneLine)
{
    RecorderOptions o;
    o.output = "/nonexistent-dir/run.mcap";
    Status st;
    EXPECT_EQ(Recorder::start(o, "x", st), nullptr);
    EXPECT_EQ(st.error().message(), "/nonexistent-dir/run.mcap: cannot create: No such file or directory");
}

}  // namespace
}  // namespace pbi::record::test
