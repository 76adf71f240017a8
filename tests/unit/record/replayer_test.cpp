// The replayer with a hand-driven clock: pace by the recorded log times and the rate, as
// fast as possible, start offset with state topics delivered first (newest per key),
// topic filter, loop, pause.
#include <climits>
#include <functional>

#include <gtest/gtest.h>

#include "record/replayer.hpp"
#include "succeeded.hpp"
#include "test_util.hpp"

namespace pbi::record::test {
namespace {

class FakeClock final : public ReplayClock {
public:
    int64_t now_ns() override { return now; }
    void wait_until(int64_t t) override
    {
        if (t == INT64_MAX) {
            ASSERT_TRUE(on_block) << "waiting forever";
            on_block();
        } else if (t > now) {
            now = t;
        }
    }
    void wake() override {}
    int64_t now = 1'000'000'000;
    std::function<void()> on_block;
};

struct Seen {
    std::string topic;
    uint64_t log_time;
    int64_t at;  // clock time of publish
    std::vector<std::byte> data;
};

class VectorSink final : public ReplaySink {
public:
    explicit VectorSink(FakeClock& c) : clock(c) {}
    Status prepare(const Channel& ch, const Schema&) override
    {
        if (ch.topic == "pbi/refused") {
            return base::Error("refused");
        }
        return {};
    }
    Status publish(const Channel& ch, const Message& m) override
    {
        seen.push_back({ch.topic, m.log_time, clock.now, m.data});
        return {};
    }
    // The key is the first payload byte.
    std::string state_key(const Channel&, const Message& m) override
    {
        return std::string(1, static_cast<char>(m.data[0]));
    }
    FakeClock& clock;
    std::vector<Seen> seen;
};

// Passes everything on to a VectorSink and calls `act` once, after the `n`th message
// (to stop or pause the replayer from inside its own publish).
class ActAfter final : public ReplaySink {
public:
    ActAfter(VectorSink& inner, std::size_t n, std::function<void()> act) : inner_(inner), n_(n), act_(std::move(act)) {}
    Status prepare(const Channel& c, const Schema& s) override { return inner_.prepare(c, s); }
    Status publish(const Channel& c, const Message& m) override
    {
        Status st = inner_.publish(c, m);
        if (inner_.seen.size() == n_) {
            act_();
        }
        return st;
    }

private:
    VectorSink& inner_;
    const std::size_t n_;
    const std::function<void()> act_;
};

// pbi/events every 100 ms from t=0 .. 0.9 s; pbi/state (intent state) at 0.05, 0.15, 0.55 s
// with keys 'a','b','a'; pbi/refused at 0.
std::string make_file(const std::filesystem::path& dir)
{
    const auto path = (dir / "r.mcap").string();
    Status st;
    auto w = Writer::open(path, {}, st);
    const uint16_t s = w->add_schema("T", "omgidl", "");
    const uint16_t ev = w->add_channel(s, "pbi/events", "cdr", {{"pbi.intent", "event"}});
    const uint16_t sta = w->add_channel(s, "pbi/state", "cdr", {{"pbi.intent", "state"}});
    const uint16_t ref = w->add_channel(s, "pbi/refused", "cdr", {});
    const uint64_t t0 = 7'000'000'000;
    auto put = [&](uint16_t ch, uint64_t ms, char key) {
        std::vector<std::byte> d{static_cast<std::byte>(key), static_cast<std::byte>(ms & 0xFF)};
        EXPECT_TRUE(testing::succeeded(w->write(ch, 0, t0 + ms * 1'000'000, 0, d.data(), d.size())));
    };
    put(ref, 0, 'r');
    for (int i = 0; i < 10; ++i) {
        put(ev, 100 * i, 'e');
        if (i == 0) {
            put(sta, 50, 'a');
        } else if (i == 1) {
            put(sta, 150, 'b');
        } else if (i == 5) {
            put(sta, 550, 'a');
        }
    }
    EXPECT_TRUE(testing::succeeded(w->close()));
    return path;
}

struct Fixture {
    explicit Fixture(const std::string& name) : path(make_file(temp_dir(name)))
    {
        Status st;
        reader = Reader::open(path, st);
    }
    // Replays the file with `o` into `sink` on the fake clock; the replayer's counters.
    ReplayCounters replay(const ReplayOptions& o)
    {
        Replayer r(*reader, o, sink, clock);
        EXPECT_TRUE(r.run());
        return r.counters();
    }
    std::string path;
    std::unique_ptr<Reader> reader;
    FakeClock clock;
    VectorSink sink{clock};
};

TEST(Replayer, PacedByLogTimeAndRate)
{
    for (double rate : {1.0, 2.0, 0.5}) {
        Fixture f("pace");
        const ReplayCounters counters = f.replay({.topic_filter = {}, .rate = rate});
        const auto& seen = f.sink.seen;
        ASSERT_EQ(seen.size(), 13U);  // refused channel left out
        const int64_t start = seen[0].at;
        for (const auto& s : seen) {
            const double expect = static_cast<double>(s.log_time - seen[0].log_time) / rate;
            EXPECT_EQ(s.at - start, static_cast<int64_t>(expect)) << s.topic << " rate " << rate;
        }
        EXPECT_EQ(seen.back().at - start, static_cast<int64_t>(900'000'000 / rate));
        EXPECT_EQ(counters.by_topic.at("pbi/events"), 10U);
    }
}

TEST(Replayer, AsFastAsPossibleNeverWaits)
{
    Fixture f("fast");
    f.replay({.topic_filter = {}, .rate = 0});
    ASSERT_EQ(f.sink.seen.size(), 13U);
    for (const auto& s : f.sink.seen) {
        EXPECT_EQ(s.at, 1'000'000'000);
    }
}

TEST(Replayer, OffsetDeliversNewestStatePerKeyFirst)
{
    Fixture f("offset");
    f.replay({.topic_filter = {}, .start_offset_s = 0.6});
    const auto& sink = f.sink;
    // State: key 'a' newest at 550 ms, key 'b' at 150 ms; then events 600..900 ms.
    ASSERT_EQ(sink.seen.size(), 6U);
    EXPECT_EQ(sink.seen[0].topic, "pbi/state");
    EXPECT_EQ(static_cast<int>(sink.seen[0].data[1]), 550 & 0xFF);
    EXPECT_EQ(sink.seen[1].topic, "pbi/state");
    EXPECT_EQ(static_cast<int>(sink.seen[1].data[1]), 150);
    for (std::size_t i = 2; i < 6; ++i) {
        EXPECT_EQ(sink.seen[i].topic, "pbi/events");
        EXPECT_EQ(sink.seen[i].log_time, 7'000'000'000ULL + (600 + 100 * (i - 2)) * 1'000'000ULL);
        EXPECT_EQ(sink.seen[i].at - sink.seen[2].at, static_cast<int64_t>(100'000'000 * (i - 2)));
    }
}

TEST(Replayer, OffsetPastTheEndStillDeliversState)
{
    Fixture f("past");
    f.replay({.topic_filter = {}, .start_offset_s = 50});
    ASSERT_EQ(f.sink.seen.size(), 2U);
    EXPECT_EQ(f.sink.seen[0].topic, "pbi/state");
}

TEST(Replayer, TopicFilter)
{
    Fixture f("filter");
    f.replay({.topic_filter = [](const std::string& t) { return t == "pbi/state"; }, .rate = 0});
    EXPECT_EQ(f.sink.seen.size(), 3U);
}

TEST(Replayer, LoopUntilStopped)
{
    Fixture f("loop");
    auto& sink = f.sink;
    ReplayOptions o;
    o.rate = 0;
    o.loop = true;
    Replayer* self = nullptr;
    ActAfter stopper(sink, 30, [&] { self->stop(); });
    Replayer r(*f.reader, o, stopper, f.clock);
    self = &r;
    ASSERT_TRUE(r.run());
    EXPECT_EQ(sink.seen.size(), 30U);
    EXPECT_EQ(r.counters().loops, 2U);
}

TEST(Replayer, PauseShiftsTheRestOfTheReplay)
{
    Fixture f("pause");
    auto& sink = f.sink;
    Replayer* self = nullptr;
    f.clock.on_block = [&] {
        f.clock.now += 5'000'000'000;  // paused for 5 s
        self->resume();
    };
    ActAfter pauser(sink, 3, [&] { self->pause(); });
    Replayer r(*f.reader, {}, pauser, f.clock);
    self = &r;
    ASSERT_TRUE(r.run());
    ASSERT_EQ(sink.seen.size(), 13U);
    const int64_t start = sink.seen[0].at;
    for (std::size_t i = 0; i < sink.seen.size(); ++i) {
        const auto rel = static_cast<int64_t>(sink.seen[i].log_time - sink.seen[0].log_time);
        EXPECT_EQ(sink.seen[i].at - start, rel + (i >= 3 ? 5'000'000'000 : 0)) << i;
    }
}

}  // namespace
}  // namespace pbi::record::test
