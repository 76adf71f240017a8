// Two participants in one process, one test per QoS intent.
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "bus/bus.hpp"
#include "process.hpp"

namespace pbi::bus {
namespace {

using namespace std::chrono_literals;

BusConfig test_config(const std::string& name)
{
    BusConfig c = BusConfig::from_env(name);
    c.partition = testing::unique_partition().substr(std::string("PBI_PARTITION=").size());
    return c;
}

// Counts callbacks; tests wait on it with a deadline.
class Counter {
public:
    void add()
    {
        std::lock_guard lock(m_);
        ++n_;
        cv_.notify_all();
    }
    bool wait_for(int n, Timeout timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return n_ >= n; });
    }
    int get()
    {
        std::lock_guard lock(m_);
        return n_;
    }

private:
    std::mutex m_;
    std::condition_variable cv_;
    int n_ = 0;
};

class BusTest : public ::testing::Test {
protected:
    BusConfig config_ = test_config("bus_test");
    Participant a_{config_};
    Participant b_{config_};
};

TEST_F(BusTest, StateReachesALateJoinerOncePerKey)
{
    auto pub = a_.publisher(topics::kRobotCapabilities);
    for (const char* robot : {"r1", "r2"}) {
        for (int revision = 0; revision < 3; ++revision) {
            auto caps = msg::make_example<msg::RobotCapabilities>(10 + revision);
            caps.robot_id(robot);
            ASSERT_TRUE(pub.write(caps));
        }
    }
    // The reader is created after every write: transient-local delivers the newest per key.
    auto sub = b_.subscriber(topics::kRobotCapabilities);
    ASSERT_TRUE(sub.wait_for_matched(1, 10s));
    std::map<std::string, msg::RobotCapabilities> got;
    while (got.size() < 2) {
        auto s = sub.wait_for_sample(10s);
        ASSERT_TRUE(s.has_value()) << "late joiner got " << got.size() << " of 2 robots";
        got[s->robot_id()] = *s;
    }
    auto expected = msg::make_example<msg::RobotCapabilities>(12);
    expected.robot_id("r1");
    EXPECT_EQ(got["r1"], expected);
    EXPECT_FALSE(sub.wait_for_sample(200ms).has_value()) << "older revisions must not be replayed";
}

// Writes `burst` PrimitiveCommands from a to b as fast as the writer goes; b's callback
// sleeps 2 ms on each of the first `slow` samples. Every one must arrive, in order.
void expect_burst_arrives_in_order(Participant& a, Participant& b, uint32_t burst, std::size_t slow)
{
    std::mutex m;
    std::vector<uint32_t> seen;
    Counter count;
    auto sub = b.subscriber(topics::kPrimitiveCommand, [&](const msg::PrimitiveCommand& c, const SampleInfo&) {
        std::size_t n;
        {
            std::lock_guard lock(m);
            seen.push_back(static_cast<uint32_t>(std::stoul(c.command_id())));
            n = seen.size();
        }
        if (n <= slow) std::this_thread::sleep_for(2ms);  // a reader busy while the burst arrives
        count.add();
    });
    auto pub = a.publisher(topics::kPrimitiveCommand);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    msg::PrimitiveCommand cmd = msg::make_example<msg::PrimitiveCommand>(1);
    for (uint32_t i = 0; i < burst; ++i) {
        cmd.command_id(std::to_string(i));
        ASSERT_TRUE(pub.write(cmd)) << "write " << i;
    }
    EXPECT_TRUE(count.wait_for(static_cast<int>(burst), 60s)) << count.get();
    std::lock_guard lock(m);
    ASSERT_EQ(seen.size(), burst);
    for (uint32_t i = 0; i < burst; ++i) {
        ASSERT_EQ(seen[i], i) << "out of order or lost at " << i;
    }
}

TEST_F(BusTest, CommandBurstOfTenThousandIsNeverDropped) { expect_burst_arrives_in_order(a_, b_, 10000, 0); }

// Past the reader's backlog (Qos::reader_backlog, 4096 per key for commands) the reader
// stops acknowledging and the writer keeps the rest: a slow reader still gets every one.
TEST_F(BusTest, CommandBurstPastTheReaderBacklogReachesASlowReaderInOrder)
{
    expect_burst_arrives_in_order(a_, b_, 3 * 4096, 200);
}

TEST_F(BusTest, SensorStreamKeepsOnlyTheNewestForASlowReader)
{
    auto sub = b_.subscriber(topics::kGlove);  // pull mode: nothing taken until we ask
    auto pub = a_.publisher(topics::kGlove);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    ASSERT_TRUE(sub.wait_for_matched(1, 10s));
    constexpr uint32_t kSamples = 500;
    auto glove = msg::make_example<msg::GloveSample>(3);
    glove.hand(msg::HAND_RIGHT);
    for (uint32_t i = 1; i <= kSamples; ++i) {
        glove.seq(i);
        ASSERT_TRUE(pub.write(glove));
    }
    // Best effort: wait for the last sample to be there, then look at what was kept.
    std::vector<msg::GloveSample> kept;
    const auto deadline = Clock::now() + 10s;
    while ((kept.empty() || kept.back().seq() != kSamples) && Clock::now() < deadline) {
        auto s = sub.wait_for_sample(500ms);
        if (s) {
            kept.push_back(*s);
            auto rest = sub.take_all();
            kept.insert(kept.end(), rest.begin(), rest.end());
        }
    }
    ASSERT_FALSE(kept.empty());
    EXPECT_EQ(kept.back().seq(), kSamples) << "the newest sample must be kept";
    EXPECT_LE(kept.size(), static_cast<std::size_t>(qos_for(Intent::kSensorStream).depth) + 1)
        << "a slow reader keeps only the last few samples";
    for (std::size_t i = 1; i < kept.size(); ++i) {
        EXPECT_LT(kept[i - 1].seq(), kept[i].seq());
    }
}

TEST_F(BusTest, EventsArriveInOrderWithEveryFieldIntact)
{
    std::mutex m;
    std::condition_variable cv;
    std::vector<msg::SpeechEvent> got;
    auto sub = b_.subscriber(topics::kSpeech, [&](const msg::SpeechEvent& e, const SampleInfo& info) {
        EXPECT_TRUE(info.valid_data);
        EXPECT_GT(info.source_timestamp_ns, 0);
        std::lock_guard lock(m);
        got.push_back(e);
        cv.notify_all();
    });
    auto pub = a_.publisher(topics::kSpeech);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    for (uint32_t seed = 0; seed < 20; ++seed) {
        ASSERT_TRUE(pub.write(msg::make_example<msg::SpeechEvent>(seed)));
    }
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 10s, [&] { return got.size() == 20; })) << got.size();
    for (uint32_t seed = 0; seed < 20; ++seed) {
        EXPECT_EQ(got[seed], msg::make_example<msg::SpeechEvent>(seed)) << "sample " << seed;
    }
}

TEST_F(BusTest, DisposeIsSeenAsInvalidDataCarryingTheInstancesKey)
{
    std::mutex m;
    std::condition_variable cv;
    int valid = 0;
    int disposed = 0;
    msg::Program disposal;
    auto sub = b_.subscriber(topics::kProgramLibrary, [&](const msg::Program& p, const SampleInfo& info) {
        std::lock_guard lock(m);
        (info.valid_data ? valid : disposed)++;
        if (!info.valid_data) disposal = p;
        cv.notify_all();
    });
    auto pub = a_.publisher(topics::kProgramLibrary);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    auto program = msg::make_example<msg::Program>(4);
    ASSERT_TRUE(pub.write(program));
    std::unique_lock lock(m);
    // State keeps one sample per key: a dispose written at once could replace the sample
    // before it is taken, so see the sample first.
    ASSERT_TRUE(cv.wait_for(lock, 10s, [&] { return valid == 1; }));
    lock.unlock();
    ASSERT_TRUE(pub.dispose(program));
    lock.lock();
    ASSERT_TRUE(cv.wait_for(lock, 10s, [&] { return valid == 1 && disposed == 1; }));
    msg::Program key;  // the name (the key), every other field default
    key.name(program.name());
    EXPECT_FALSE(program.name().empty());
    EXPECT_EQ(disposal, key);
}

TEST_F(BusTest, DifferentPartitionsNeverMeet)
{
    BusConfig other = config_;
    other.partition += "-other";
    Participant c(other);
    auto sub = c.subscriber(topics::kSpeech);
    auto pub = a_.publisher(topics::kSpeech);
    auto same = b_.subscriber(topics::kSpeech);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    ASSERT_TRUE(pub.write(msg::make_example<msg::SpeechEvent>(1)));
    EXPECT_TRUE(same.wait_for_sample(10s).has_value());
    EXPECT_FALSE(sub.wait_for_sample(300ms).has_value());
    EXPECT_EQ(pub.matched(), 1u);
}

TEST_F(BusTest, DiscoveryListsRemoteEndpointsWithTypeAndParticipant)
{
    auto pub = a_.publisher(topics::kRobotState);
    const bool found = b_.wait_for_endpoints(
        [&](const std::vector<EndpointInfo>& all) {
            for (const auto& e : all) {
                // The participant's own announcement may come after its endpoints'.
                if (e.topic == "pbi/robot/state" && e.kind == EndpointInfo::Kind::kPublisher &&
                    e.partition == config_.partition && e.type_name == "pbi::msg::RobotState" &&
                    e.participant == config_.participant_name) {
                    return true;
                }
            }
            return false;
        },
        10s);
    EXPECT_TRUE(found);
}

TEST_F(BusTest, AThrowingCallbackDoesNotStopDelivery)
{
    Counter calls;
    auto sub = b_.subscriber(topics::kSpeech, [&](const msg::SpeechEvent&, const SampleInfo&) {
        calls.add();
        if (calls.get() == 1) {
            throw std::runtime_error("handler failure on purpose");
        }
    });
    auto pub = a_.publisher(topics::kSpeech);
    ASSERT_TRUE(pub.wait_for_matched(1, 10s));
    ASSERT_TRUE(pub.write(msg::make_example<msg::SpeechEvent>(1)));
    ASSERT_TRUE(pub.write(msg::make_example<msg::SpeechEvent>(2)));
    EXPECT_TRUE(calls.wait_for(2, 10s)) << calls.get();
}

TEST(BusTypes, ATopicKeepsOneType)
{
    Participant p(test_config("bus_test"));
    auto w = p.publisher(topics::kSpeech);
    try {
        p.writer("pbi/speech", Intent::kEvent, type_ops<msg::GestureEvent>());
        FAIL() << "a second type on a topic must be refused";
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "topic 'pbi/speech' is already used with type pbi::msg::SpeechEvent, not "
                               "pbi::msg::GestureEvent");
    }
}

}  // namespace
}  // namespace pbi::bus
