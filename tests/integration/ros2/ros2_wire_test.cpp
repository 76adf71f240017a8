// The ROS 2 messages on the wire: the bytes of idl/ros2's types (fastddsgen, Fast CDR)
// against a CDR encoding written out by hand from the .msg definitions and the CDR rules
// (XCDR1, little endian, primitives aligned to their size from the end of the 4-byte
// encapsulation header, strings as uint32 length with the NUL, then the chars); ROS 2's
// topic names, type names and QoS; and Ros2Link in one process against a second
// participant that plays the robot.
#include <stdlib.h>
#include <unistd.h>

#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "bus/ros2.hpp"

namespace pbi::bus::ros2 {
namespace {

using namespace std::chrono_literals;

// A ROS domain away from PBI's busy domain 0; the namespace keeps runs apart within it.
int ros_domain() { return 150 + static_cast<int>(::getpid() % 80); }

// A CDR writer by hand: nothing from Fast CDR.
struct HandCdr {
    std::vector<unsigned char> bytes{0x00, 0x01, 0x00, 0x00};  // CDR_LE encapsulation, options 0
    std::size_t body() const { return bytes.size() - 4; }
    void align(std::size_t n)
    {
        while (body() % n != 0) {
            bytes.push_back(0);
        }
    }
    template <class T>
    void put(T v)
    {
        align(sizeof(T));
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));  // this machine is little endian (checked below)
        bytes.insert(bytes.end(), b, b + sizeof(T));
    }
    void put_string(const std::string& s)
    {
        put(static_cast<uint32_t>(s.size() + 1));
        bytes.insert(bytes.end(), s.begin(), s.end());
        bytes.push_back(0);
    }
};

template <class T>
std::vector<unsigned char> library_bytes(const T& sample)
{
    const TypeOps& ops = type_ops<T>();
    std::vector<char> buf(encoded_size(ops, &sample) + 16, 0);  // zeroed: padding compares equal
    const std::size_t n = encode(ops, &sample, buf.data(), buf.size());
    return std::vector<unsigned char>(buf.begin(), buf.begin() + static_cast<long>(n));
}

std::string hex(const std::vector<unsigned char>& b)
{
    std::string s;
    char x[4];
    for (std::size_t i = 0; i < b.size(); ++i) {
        std::snprintf(x, sizeof x, "%02x", b[i]);
        s += x;
        s += (i % 16 == 15) ? "\n" : " ";
    }
    return s;
}

TEST(Ros2Wire, ThisMachineIsLittleEndian)
{
    const uint32_t one = 1;
    unsigned char b[4];
    std::memcpy(b, &one, 4);
    ASSERT_EQ(b[0], 1) << "the hand encoding below assumes little endian";
}

TEST(Ros2Wire, TwistBytesAreSixDoublesAfterTheHeader)
{
    Twist t;
    t.linear().x(0.25);
    t.linear().y(-1.5);
    t.linear().z(3.0);
    t.angular().x(1e-3);
    t.angular().y(-2.0);
    t.angular().z(0.75);
    HandCdr h;
    for (double d : {0.25, -1.5, 3.0, 1e-3, -2.0, 0.75}) {
        h.put(d);
    }
    ASSERT_EQ(h.bytes.size(), 52u);  // 4 + 6 * 8
    const auto lib = library_bytes(t);
    EXPECT_EQ(lib, h.bytes) << "library:\n" << hex(lib) << "\nhand:\n" << hex(h.bytes);
}

TEST(Ros2Wire, TwistStampedBytesAreHeaderThenTwist)
{
    TwistStamped t;
    t.header().stamp().sec(-5);
    t.header().stamp().nanosec(999999999);
    t.header().frame_id("base_link");
    t.twist().linear().x(0.1);
    t.twist().angular().z(-0.2);
    HandCdr h;
    h.put<int32_t>(-5);
    h.put<uint32_t>(999999999);
    h.put_string("base_link");  // 8: 4 + 10 bytes, ends at 22; the doubles start at 24
    for (double d : {0.1, 0.0, 0.0, 0.0, 0.0, -0.2}) {
        h.put(d);
    }
    ASSERT_EQ(h.body(), 72u);
    const auto lib = library_bytes(t);
    EXPECT_EQ(lib, h.bytes) << "library:\n" << hex(lib) << "\nhand:\n" << hex(h.bytes);
    EXPECT_STREQ(type_ops<TwistStamped>().type_name, "geometry_msgs::msg::dds_::TwistStamped_");
}

Odometry sample_odometry()
{
    Odometry o;
    o.header().stamp().sec(1700000000);
    o.header().stamp().nanosec(123456789);
    o.header().frame_id("odom");
    o.child_frame_id("base_footprint");
    o.pose().pose().position().x(1.5);
    o.pose().pose().position().y(-2.25);
    o.pose().pose().position().z(0.0);
    o.pose().pose().orientation().z(std::sin(0.35));
    o.pose().pose().orientation().w(std::cos(0.35));
    std::array<double, 36> pc{}, tc{};
    for (std::size_t i = 0; i < 36; ++i) {
        pc[i] = 0.5 + static_cast<double>(i);
        tc[i] = -static_cast<double>(i) / 8;
    }
    o.pose().covariance(pc);
    o.twist().twist().linear().x(0.2);
    o.twist().twist().angular().z(-0.4);
    o.twist().covariance(tc);
    return o;
}

HandCdr hand_odometry()
{
    HandCdr h;
    h.put<int32_t>(1700000000);         // header.stamp.sec
    h.put<uint32_t>(123456789);         // header.stamp.nanosec
    h.put_string("odom");               // header.frame_id: at 8, 4 + 5 bytes
    h.put_string("base_footprint");     // child_frame_id: at 20 (aligned), 4 + 15 bytes
    for (double d : {1.5, -2.25, 0.0}) {  // pose.pose.position: at 40 (aligned to 8)
        h.put(d);
    }
    for (double d : {0.0, 0.0, std::sin(0.35), std::cos(0.35)}) {  // orientation x y z w
        h.put(d);
    }
    for (int i = 0; i < 36; ++i) {
        h.put(0.5 + i);  // pose.covariance
    }
    for (double d : {0.2, 0.0, 0.0, 0.0, 0.0, -0.4}) {  // twist.twist linear, angular
        h.put(d);
    }
    for (int i = 0; i < 36; ++i) {
        h.put(-static_cast<double>(i) / 8);  // twist.covariance
    }
    return h;
}

TEST(Ros2Wire, OdometryBytesMatchAHandEncoding)
{
    const HandCdr h = hand_odometry();
    // 40 (header, child frame, padding) + 56 (pose) + 288 + 48 (twist) + 288 = 720.
    ASSERT_EQ(h.body(), 720u);
    const auto lib = library_bytes(sample_odometry());
    ASSERT_EQ(lib.size(), h.bytes.size());
    EXPECT_EQ(lib, h.bytes) << "library:\n" << hex(lib) << "\nhand:\n" << hex(h.bytes);
}

TEST(Ros2Wire, HandEncodedOdometryDecodesFieldByField)
{
    const HandCdr h = hand_odometry();
    Odometry o;
    ASSERT_TRUE(decode(type_ops<Odometry>(), &o, reinterpret_cast<const char*>(h.bytes.data()), h.bytes.size()));
    EXPECT_EQ(o.header().stamp().sec(), 1700000000);
    EXPECT_EQ(o.header().stamp().nanosec(), 123456789u);
    EXPECT_EQ(o.header().frame_id(), "odom");
    EXPECT_EQ(o.child_frame_id(), "base_footprint");
    EXPECT_EQ(o.pose().pose().position().y(), -2.25);
    EXPECT_EQ(o.pose().pose().orientation().w(), std::cos(0.35));
    EXPECT_EQ(o.pose().covariance()[35], 35.5);
    EXPECT_EQ(o.twist().twist().angular().z(), -0.4);
    EXPECT_EQ(o.twist().covariance()[8], -1.0);
    // Truncated: refused, never a crash.
    EXPECT_FALSE(decode(type_ops<Odometry>(), &o, reinterpret_cast<const char*>(h.bytes.data()), 300));
}

TEST(Ros2Wire, TypesAreRegisteredUnderRos2sDdsNamesWithoutKeys)
{
    EXPECT_STREQ(type_ops<Twist>().type_name, "geometry_msgs::msg::dds_::Twist_");
    EXPECT_STREQ(type_ops<Odometry>().type_name, "nav_msgs::msg::dds_::Odometry_");
    EXPECT_FALSE(type_ops<Twist>().has_key);
    EXPECT_FALSE(type_ops<Odometry>().has_key);
}

// rmw_dds_common/ParticipantEntitiesInfo as rmw writes it on ros_discovery_info: the
// participant's GID (16 bytes, Jazzy's Gid), then its nodes, each namespace, name, reader
// and writer GIDs.
TEST(Ros2Wire, ParticipantEntitiesInfoBytesMatchAHandEncoding)
{
    const std::string participant = "0102030405060708090a0b0c000001c1";
    const std::string reader = "0102030405060708090a0b0c00000204", writer = "0102030405060708090a0b0c00000103";
    rmw_dds_common::msg::dds_::NodeEntitiesInfo_ node;
    node.node_namespace("/pbi");
    node.node_name("rosbot");
    node.reader_gid_seq({gid(reader)});
    node.writer_gid_seq({gid(writer)});
    ParticipantEntitiesInfo info;
    info.gid(gid(participant));
    info.node_entities_info_seq({node});
    HandCdr h;
    auto put_gid = [&](const std::string& g) {
        for (std::size_t i = 0; i < 16; ++i) {
            h.bytes.push_back(static_cast<unsigned char>(std::stoi(g.substr(2 * i, 2), nullptr, 16)));
        }
    };
    put_gid(participant);
    h.put<uint32_t>(1);  // one node, at 16
    h.put_string("/pbi");
    h.put_string("rosbot");  // at 32 (aligned)
    h.put<uint32_t>(1);      // reader GIDs, at 44 (aligned)
    put_gid(reader);
    h.put<uint32_t>(1);  // writer GIDs
    put_gid(writer);
    ASSERT_EQ(h.body(), 84u);
    const auto lib = library_bytes(info);
    EXPECT_EQ(lib, h.bytes) << "library:\n" << hex(lib) << "\nhand:\n" << hex(h.bytes);
    EXPECT_EQ(guid_hex(info.gid()), participant);
    EXPECT_STREQ(type_ops<ParticipantEntitiesInfo>().type_name, "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
    EXPECT_FALSE(type_ops<ParticipantEntitiesInfo>().has_key);
}

TEST(Ros2Names, NodeNamesFromRobotIds)
{
    EXPECT_EQ(node_name_for("rosbot"), "rosbot");
    EXPECT_EQ(node_name_for("tb3-a"), "tb3_a");
    EXPECT_EQ(node_name_for("a--b.c"), "a_b_c");  // ROS names have no "__"
    EXPECT_EQ(node_name_for("3"), "n3");
    EXPECT_EQ(node_name_for(""), "n");
}

TEST(Ros2Names, TopicNamesAreMappedAsRmwDoes)
{
    EXPECT_EQ(dds_topic_name("", "cmd_vel"), "rt/cmd_vel");
    EXPECT_EQ(dds_topic_name("/", "odom"), "rt/odom");
    EXPECT_EQ(dds_topic_name("/tb3_0", "odom"), "rt/tb3_0/odom");
    EXPECT_EQ(dds_topic_name("tb3_0", "cmd_vel"), "rt/tb3_0/cmd_vel");
    EXPECT_EQ(dds_topic_name("/a/b", "diff_drive/odom"), "rt/a/b/diff_drive/odom");
    EXPECT_EQ(dds_topic_name("/tb3_0", "/cmd_vel"), "rt/cmd_vel");  // absolute
    for (const auto& [ns, t] : std::vector<std::pair<std::string, std::string>>{
             {"", ""}, {"", "cmd vel"}, {"", "1odom"}, {"//x", "odom"}, {"/x/", "odom"}, {"", "a__b"}, {"", "odom/"},
             {"/tb3-0", "odom"}}) {
        EXPECT_THROW(dds_topic_name(ns, t), ConfigError) << "'" << ns << "' '" << t << "'";
    }
    try {
        dds_topic_name("/tb3-0", "odom");
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("'/tb3-0'"), std::string::npos) << e.what();
    }
}

TEST(Ros2Names, DomainComesFromRosDomainId)
{
    ::unsetenv("ROS_DOMAIN_ID");
    EXPECT_EQ(domain_from_env(7), 7);
    ::setenv("ROS_DOMAIN_ID", "42", 1);
    EXPECT_EQ(domain_from_env(7), 42);
    ::setenv("ROS_DOMAIN_ID", "", 1);
    EXPECT_EQ(domain_from_env(7), 7);
    for (const char* bad : {"x", "233", "-1", "4 2"}) {
        ::setenv("ROS_DOMAIN_ID", bad, 1);
        EXPECT_THROW(domain_from_env(0), ConfigError) << bad;
    }
    ::unsetenv("ROS_DOMAIN_ID");
}

TEST(Ros2Qos, ProfilesAreRmwsDefaultAndSensorData)
{
    // rmw/qos_profiles.h: rmw_qos_profile_default = KEEP_LAST 10, RELIABLE, VOLATILE;
    // rmw_qos_profile_sensor_data = KEEP_LAST 5, BEST_EFFORT, VOLATILE.
    constexpr Qos d = qos_for(Intent::kRos2Default);
    EXPECT_TRUE(d.reliable);
    EXPECT_FALSE(d.transient_local);
    EXPECT_FALSE(d.keep_all);
    EXPECT_EQ(d.depth, 10);
    constexpr Qos s = qos_for(Intent::kRos2SensorData);
    EXPECT_FALSE(s.reliable);
    EXPECT_FALSE(s.transient_local);
    EXPECT_EQ(s.depth, 5);
    EXPECT_EQ(qos_from_name("reliable"), Intent::kRos2Default);
    EXPECT_EQ(qos_from_name("best_effort"), Intent::kRos2SensorData);
    EXPECT_EQ(qos_from_name("Reliable"), std::nullopt);
}

// The robot's side in this process: a second participant as a ROS 2 base driver has one.
TEST(Ros2Link, SendsTwistAndKeepsTheNewestOdometryOnRos2Topics)
{
    const std::string ns = "/pbi_wire_" + std::to_string(::getpid());
    LinkConfig config;
    config.ros_namespace = ns;
    config.domain_id = ros_domain();
    config.participant_name = "ros2-wire-test-bridge";
    Ros2Link link(config);
    EXPECT_EQ(link.cmd_vel_topic(), "rt" + ns + "/cmd_vel");
    EXPECT_EQ(link.odom_topic(), "rt" + ns + "/odom");

    Participant robot(ros2_bus_config(ros_domain(), "ros2-wire-test-robot"));
    std::mutex m;
    std::condition_variable cv;
    std::vector<Twist> got;
    auto cmd = subscriber<Twist>(robot, link.cmd_vel_topic(), Intent::kRos2Default,
                                 [&](const Twist& t, const SampleInfo&) {
                                     std::lock_guard lock(m);
                                     got.push_back(t);
                                     cv.notify_all();
                                 });
    auto odom = publisher<Odometry>(robot, link.odom_topic(), Intent::kRos2Default);  // reliable, as turtlebot3_node
    ASSERT_TRUE(cmd.wait_for_matched(1, 20s));
    ASSERT_TRUE(odom.wait_for_matched(1, 20s));  // best-effort reader meets a reliable writer
    // Volatile: the bridge's writer must know the reader before it writes.
    for (auto until = Clock::now() + 20s; link.cmd_vel_subscribers() < 1 && Clock::now() < until;) {
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(link.cmd_vel_subscribers(), 1u);

    ASSERT_TRUE(link.send_velocity(0.125, -0.5));
    {
        std::unique_lock lock(m);
        ASSERT_TRUE(cv.wait_for(lock, 10s, [&] { return !got.empty(); }));
        EXPECT_EQ(got[0].linear().x(), 0.125);
        EXPECT_EQ(got[0].angular().z(), -0.5);
        EXPECT_EQ(got[0].linear().y(), 0.0);
    }
    EXPECT_FALSE(link.latest_odometry());
    Odometry o = sample_odometry();
    const auto deadline = Clock::now() + 10s;
    while (link.odometry_count() < 3 && Clock::now() < deadline) {
        o.pose().pose().position().x(o.pose().pose().position().x() + 1);
        ASSERT_TRUE(odom.write(o));
        std::this_thread::sleep_for(20ms);
    }
    ASSERT_GE(link.odometry_count(), 3u);
    std::this_thread::sleep_for(100ms);
    const auto latest = link.latest_odometry();
    ASSERT_TRUE(latest);
    EXPECT_EQ(latest->odom.pose().pose().position().x(), o.pose().pose().position().x());  // the newest
    EXPECT_EQ(latest->odom.child_frame_id(), "base_footprint");

    // Discovery shows what a ROS 2 graph tool would: topic, ROS 2 type name, no partition.
    const bool seen = robot.wait_for_endpoints(
        [&](const std::vector<EndpointInfo>& eps) {
            bool w = false, r = false;
            for (const auto& e : eps) {
                w |= e.kind == EndpointInfo::Kind::kPublisher && e.topic == link.cmd_vel_topic() &&
                     e.type_name == "geometry_msgs::msg::dds_::Twist_" && e.partition.empty();
                r |= e.kind == EndpointInfo::Kind::kSubscriber && e.topic == link.odom_topic() &&
                     e.type_name == "nav_msgs::msg::dds_::Odometry_" && e.partition.empty();
            }
            return w && r;
        },
        10s);
    EXPECT_TRUE(seen);
}

TEST(Ros2Link, StampedCmdVelSendsTwistStampedWithTheWallTime)
{
    const std::string ns = "/pbi_stamped_" + std::to_string(::getpid());
    LinkConfig config;
    config.ros_namespace = ns;
    config.domain_id = ros_domain();
    config.cmd_vel_stamped = true;
    config.cmd_vel_frame = "base_footprint";
    Ros2Link link(config);
    Participant robot(ros2_bus_config(ros_domain(), "ros2-wire-test-robot"));
    std::mutex m;
    std::condition_variable cv;
    std::optional<TwistStamped> got;
    auto cmd = subscriber<TwistStamped>(robot, link.cmd_vel_topic(), Intent::kRos2Default,
                                        [&](const TwistStamped& t, const SampleInfo&) {
                                            std::lock_guard lock(m);
                                            got = t;
                                            cv.notify_all();
                                        });
    ASSERT_TRUE(cmd.wait_for_matched(1, 20s));
    for (auto until = Clock::now() + 20s; link.cmd_vel_subscribers() < 1 && Clock::now() < until;) {
        std::this_thread::sleep_for(10ms);
    }
    const int64_t before = std::chrono::duration_cast<std::chrono::seconds>(
                               std::chrono::system_clock::now().time_since_epoch()).count();
    ASSERT_TRUE(link.send_velocity(0.05, 0.25));
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, 10s, [&] { return got.has_value(); }));
    EXPECT_EQ(got->twist().linear().x(), 0.05);
    EXPECT_EQ(got->twist().angular().z(), 0.25);
    EXPECT_EQ(got->header().frame_id(), "base_footprint");
    EXPECT_GE(got->header().stamp().sec(), before);
    EXPECT_LE(got->header().stamp().sec(), before + 5);
}

// The QoS really is what the config says: a reliable odom reader never matches a robot
// that publishes odom best-effort, while the default best-effort reader does.
TEST(Ros2Link, QosDecidesWhatMatches)
{
    const std::string ns = "/pbi_qos_" + std::to_string(::getpid());
    Participant robot(ros2_bus_config(ros_domain(), "ros2-wire-test-robot"));
    auto odom = publisher<Odometry>(robot, dds_topic_name(ns, "odom"), Intent::kRos2SensorData);
    auto cmd = subscriber<Twist>(robot, dds_topic_name(ns, "cmd_vel"), Intent::kRos2SensorData,
                                 [](const Twist&, const SampleInfo&) {});
    LinkConfig strict;
    strict.ros_namespace = ns;
    strict.domain_id = ros_domain();
    strict.odom_qos = Intent::kRos2Default;
    Ros2Link reliable_reader(strict);
    Ros2Link default_reader(LinkConfig{.domain_id = ros_domain(), .ros_namespace = ns});
    ASSERT_TRUE(odom.wait_for_matched(1, 20s));
    ASSERT_TRUE(cmd.wait_for_matched(2, 20s));  // reliable writers meet a best-effort reader
    std::this_thread::sleep_for(1s);            // time for a wrong match to happen
    EXPECT_EQ(default_reader.odom_publishers(), 1u);
    EXPECT_EQ(reliable_reader.odom_publishers(), 0u);
    EXPECT_EQ(odom.matched(), 1u);
}

}  // namespace
}  // namespace pbi::bus::ros2
