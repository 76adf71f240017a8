// Speaking to ROS 2 nodes on their own DDS topics, with no ROS installation: the
// message types of idl/ros2 (registered under ROS 2's DDS type names, e.g.
// "geometry_msgs::msg::dds_::Twist_"), ROS 2's topic-name mapping ("rt/" + the fully
// qualified topic name), its QoS profiles (Intent::kRos2Default / kRos2SensorData) and
// no DDS partition (a ROS 2 namespace is part of the topic name, not a partition).
//
//   bus::ros2::Ros2Link link({.domain_id = 0, .ros_namespace = "/tb3_0"});
//   link.send_velocity(0.1, 0.0);                       // rt/tb3_0/cmd_vel
//   if (auto o = link.latest_odometry()) { ... }        // rt/tb3_0/odom
//
// Nothing here names a DDS vendor; both backends carry the same CDR bytes.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <ros2_idl/geometry_msgs.h>
#include <ros2_idl/nav_msgs.h>
#include <ros2_idl/rmw_dds_common.h>

#include "bus/bus.hpp"

namespace pbi::msg {
// ROS 2's DDS type names (rosidl: <package>::msg::dds_::<Message>_), as rmw registers them.
template <>
struct TypeName<builtin_interfaces::msg::dds_::Time_> {
    static constexpr const char* value = "builtin_interfaces::msg::dds_::Time_";
};
template <>
struct TypeName<std_msgs::msg::dds_::Header_> {
    static constexpr const char* value = "std_msgs::msg::dds_::Header_";
};
template <>
struct TypeName<geometry_msgs::msg::dds_::Vector3_> {
    static constexpr const char* value = "geometry_msgs::msg::dds_::Vector3_";
};
template <>
struct TypeName<geometry_msgs::msg::dds_::Twist_> {
    static constexpr const char* value = "geometry_msgs::msg::dds_::Twist_";
};
template <>
struct TypeName<geometry_msgs::msg::dds_::TwistStamped_> {
    static constexpr const char* value = "geometry_msgs::msg::dds_::TwistStamped_";
};
template <>
struct TypeName<geometry_msgs::msg::dds_::Pose_> {
    static constexpr const char* value = "geometry_msgs::msg::dds_::Pose_";
};
template <>
struct TypeName<nav_msgs::msg::dds_::Odometry_> {
    static constexpr const char* value = "nav_msgs::msg::dds_::Odometry_";
};
template <>
struct TypeName<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_> {
    static constexpr const char* value = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
};
}  // namespace pbi::msg

namespace pbi::bus::ros2 {

using Twist = geometry_msgs::msg::dds_::Twist_;
using TwistStamped = geometry_msgs::msg::dds_::TwistStamped_;
using Odometry = nav_msgs::msg::dds_::Odometry_;
using ParticipantEntitiesInfo = rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_;

// The DDS topic and the participant USER_DATA through which ROS 2 tools see nodes.
inline constexpr const char* kGraphTopic = "ros_discovery_info";
inline constexpr const char* kEnclaveUserData = "enclave=/;";

// 32 hex digits (EndpointInfo::guid, Participant::guid) as a GID, and back.
rmw_dds_common::msg::dds_::Gid_ gid(const std::string& guid_hex);
std::string guid_hex(const rmw_dds_common::msg::dds_::Gid_& gid);

// A ROS 2 node name from any id: letters, digits and '_' kept, anything else '_' (no two
// in a row), a leading digit prefixed with "n" ("tb3-a" -> "tb3_a", "3" -> "n3").
std::string node_name_for(const std::string& id);

// The DDS topic name rmw gives a ROS 2 topic: "rt" + namespace + "/" + name, e.g.
// ("", "cmd_vel") -> "rt/cmd_vel", ("/tb3_0", "odom") -> "rt/tb3_0/odom". A name that
// starts with '/' is absolute (the namespace is ignored). Throws ConfigError naming the
// value when a name or namespace is not a valid ROS 2 name (letters, digits, '_', '/';
// no empty or digit-first token).
std::string dds_topic_name(const std::string& ros_namespace, const std::string& topic);

// ROS_DOMAIN_ID when it is set and not empty, else `fallback`. Throws ConfigError naming
// the variable and its value when it is not an integer 0..232.
int domain_from_env(int fallback);

// A participant as a ROS 2 node has one: `domain_id`, no partition, USER_DATA
// kEnclaveUserData.
BusConfig ros2_bus_config(int domain_id, const std::string& participant_name);

// A typed writer or reader on a DDS topic name (dds_topic_name()) of a ROS 2 participant.
template <class T>
Publisher<T> publisher(Participant& p, const std::string& dds_topic, Intent qos)
{
    return Publisher<T>(p.writer(dds_topic.c_str(), qos, type_ops<T>()));
}
template <class T>
Subscriber<T> subscriber(Participant& p, const std::string& dds_topic, Intent qos, Callback<T> callback)
{
    auto handler = [cb = std::move(callback)](const void* s, const SampleInfo& i) { cb(*static_cast<const T*>(s), i); };
    return Subscriber<T>(p.reader(dds_topic.c_str(), qos, type_ops<T>(), handler));
}

// "reliable" -> kRos2Default, "best_effort" -> kRos2SensorData; nullopt otherwise.
std::optional<Intent> qos_from_name(const std::string& name);

// Whose clock stamps a TwistStamped command (LinkConfig::stamp_source).
enum class StampSource {
    kWall,  // this host's wall clock
    kOdom,  // the robot's: the newest odometry's header.stamp plus the time since it arrived
};

struct LinkConfig {
    int domain_id = 0;
    std::string ros_namespace;            // "" or e.g. "/tb3_0"
    std::string cmd_vel = "cmd_vel";      // ROS topic names, relative to the namespace
    std::string odom = "odom";
    // A reliable writer matches reliable and best-effort readers; a best-effort reader
    // matches reliable and best-effort writers: these defaults meet any robot.
    Intent cmd_vel_qos = Intent::kRos2Default;
    Intent odom_qos = Intent::kRos2SensorData;
    // cmd_vel as geometry_msgs/TwistStamped (ros2_control's diff drive since Jazzy), with
    // header.stamp the wall time and header.frame_id `cmd_vel_frame`.
    bool cmd_vel_stamped = false;
    std::string cmd_vel_frame = "base_link";
    // A base that drops commands older than a timeout by its own clock (ros2_control's diff
    // drive: cmd_vel_timeout, 0.5 s) ignores every wall-stamped command when the clocks
    // differ by more, or run on simulated time; kOdom stamps in the robot's time instead.
    // Before the first odometry, the wall clock.
    StampSource stamp_source = StampSource::kWall;
    std::string participant_name = "pbi-robot";
    // The ROS 2 node the link announces on ros_discovery_info, with cmd_vel's writer and
    // odom's reader: `ros2 node list` shows <node_namespace>/<node_name>.
    std::string node_namespace = "/pbi";
    std::string node_name = "pbi_robot";
};

struct OdometrySample {
    Odometry odom;
    uint64_t count = 0;          // samples received so far, this one included
    int64_t received_ns = 0;     // steady clock
};

// The bridge's side: publishes Twist on cmd_vel, keeps the newest Odometry from odom.
// Thread-safe.
class Ros2Link {
public:
    // Throws ConfigError on a bad name or when the middleware refuses.
    explicit Ros2Link(const LinkConfig& config);
    ~Ros2Link();
    Ros2Link(const Ros2Link&) = delete;
    Ros2Link& operator=(const Ros2Link&) = delete;

    // geometry_msgs/Twist with linear.x = v, angular.z = w, the rest 0.
    Status send_velocity(double v, double w);
    Status send(const Twist& twist);
    std::optional<OdometrySample> latest_odometry() const;
    uint64_t odometry_count() const { return count_.load(); }

    std::size_t cmd_vel_subscribers() const { return cmd_vel_ ? cmd_vel_->matched() : cmd_vel_stamped_->matched(); }
    // The DDS type this link writes on cmd_vel, e.g. "geometry_msgs::msg::dds_::Twist_".
    const char* cmd_vel_type() const;
    // Readers of the cmd_vel topic in the ROS domain (discovery) that read another type, as
    // "<type> (<participant>)": a TwistStamped base for a Twist link, or the reverse.
    std::vector<std::string> cmd_vel_readers_of_another_type() const;
    std::size_t odom_publishers() const { return odom_->matched(); }
    const std::string& cmd_vel_topic() const { return cmd_vel_topic_; }
    const std::string& odom_topic() const { return odom_topic_; }
    const LinkConfig& config() const { return config_; }
    // e.g. "rt/cmd_vel (reliable), rt/odom (best effort), ROS domain 0"
    std::string describe() const;
    Participant& participant() { return *participant_; }

private:
    int64_t command_stamp_ns() const;

    LinkConfig config_;
    std::string cmd_vel_topic_;
    std::string odom_topic_;
    std::unique_ptr<Participant> participant_;
    std::optional<Publisher<Twist>> cmd_vel_;                // one of these two
    std::optional<Publisher<TwistStamped>> cmd_vel_stamped_;
    mutable std::mutex mutex_;
    std::optional<OdometrySample> latest_;  // guarded by mutex_
    std::atomic<uint64_t> count_{0};
    std::optional<Subscriber<Odometry>> odom_;
    std::optional<Publisher<ParticipantEntitiesInfo>> graph_;  // ros_discovery_info
};

}  // namespace pbi::bus::ros2
