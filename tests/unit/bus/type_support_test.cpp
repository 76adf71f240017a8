// CDR encoding through TypeOps, checked against bytes worked out by hand from the
// CDR rules (OMG DDS-XTypes 7.4.3, XCDR1): little endian, primitives aligned to their
// size from the start of the payload after the 4-byte encapsulation header.
#include <cstring>

#include <gtest/gtest.h>

#include "bus/type_support.hpp"

namespace pbi::bus {
namespace {

TEST(TypeSupport, EncodesAsTheCdrRulesSay)
{
    msg::Pose2 pose;  // three doubles
    pose.x(1.0);
    pose.y(-2.0);
    pose.theta(0.5);
    std::vector<char> buf(64);
    const auto n = encode(type_ops<msg::Pose2>(), &pose, buf.data(), buf.size());
    ASSERT_EQ(n, 4u + 24u);
    EXPECT_EQ(buf[0], 0x00);  // CDR_LE encapsulation
    EXPECT_EQ(buf[1], 0x01);
    double x = 0;
    std::memcpy(&x, buf.data() + 4 + 8, sizeof x);
    EXPECT_EQ(x, -2.0);

    msg::RecognizedWord w;  // string, int64 (aligned to 8), int64, double
    w.text("go");
    w.start_time(7);
    std::vector<char> b2(64);
    const auto n2 = encode(type_ops<msg::RecognizedWord>(), &w, b2.data(), b2.size());
    // 4 length + "go\0" = 7 bytes, padded to 8, then 3 x 8 bytes.
    ASSERT_EQ(n2, 4u + 8u + 24u);
    uint32_t len = 0;
    std::memcpy(&len, b2.data() + 4, 4);
    EXPECT_EQ(len, 3u);  // includes the terminating NUL
    EXPECT_STREQ(b2.data() + 8, "go");
    int64_t start = 0;
    std::memcpy(&start, b2.data() + 4 + 8, 8);
    EXPECT_EQ(start, 7);
}

TEST(TypeSupport, EveryTypeDecodesWhatItEncodes)
{
    msg::for_each_type([]<class T>(const char* name) {
        const T original = msg::make_example<T>(3);
        const TypeOps& ops = type_ops<T>();
        std::vector<char> buf(encoded_size(ops, &original));
        ASSERT_EQ(encode(ops, &original, buf.data(), buf.size()), buf.size()) << name;
        T back;
        ASSERT_TRUE(decode(ops, &back, buf.data(), buf.size())) << name;
        EXPECT_EQ(back, original) << name;
    });
}

TEST(TypeSupport, TruncatedOrCorruptSamplesAreRefusedNotCrashed)
{
    const auto original = msg::make_example<msg::TaskRequest>(5);
    const TypeOps& ops = type_ops<msg::TaskRequest>();
    std::vector<char> buf(encoded_size(ops, &original));
    encode(ops, &original, buf.data(), buf.size());
    for (std::size_t cut = 0; cut < buf.size(); ++cut) {
        msg::TaskRequest back;
        EXPECT_FALSE(decode(ops, &back, buf.data(), cut)) << "accepted a sample cut at " << cut;
    }
    // A sequence length far beyond the data.
    std::vector<char> bad = buf;
    const uint32_t huge = 0x7fffffff;
    std::memcpy(bad.data() + 4, &huge, 4);  // the robot_id string length
    msg::TaskRequest back;
    EXPECT_FALSE(decode(ops, &back, bad.data(), bad.size()));
}

TEST(TypeSupport, KeysSerializeOnlyTheKeyFields)
{
    msg::RobotState a = msg::make_example<msg::RobotState>(1);
    msg::RobotState b = msg::make_example<msg::RobotState>(2);
    b.robot_id(a.robot_id());
    EXPECT_EQ(encode_key(type_ops<msg::RobotState>(), &a), encode_key(type_ops<msg::RobotState>(), &b));
    b.robot_id("other");
    EXPECT_NE(encode_key(type_ops<msg::RobotState>(), &a), encode_key(type_ops<msg::RobotState>(), &b));
    EXPECT_FALSE(type_ops<msg::LatencyProbe>().has_key);
    EXPECT_TRUE(type_ops<msg::GloveSample>().has_key);
}

}  // namespace
}  // namespace pbi::bus
