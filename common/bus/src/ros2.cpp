#include "bus/ros2.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>

#include "match_board.hpp"  // detail::guid_hex

namespace pbi::bus::ros2 {

namespace {

int64_t steady_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// A ROS 2 name: tokens of letters, digits and '_' separated by '/', each non-empty and
// not starting with a digit, no "__"; a leading '/' makes it absolute.
void check_name(const std::string& what, const std::string& name, bool allow_empty)
{
    const auto bad = [&](const std::string& why) { throw ConfigError(what + " '" + name + "': " + why); };
    if (name.empty() || name == "/") {
        if (!allow_empty) {
            bad("not a topic name");
        }
        return;
    }
    const std::string body = name[0] == '/' ? name.substr(1) : name;
    std::size_t start = 0;
    for (;;) {
        const std::size_t end = std::min(body.find('/', start), body.size());
        const std::string token = body.substr(start, end - start);
        if (token.empty()) {
            bad("empty token (\"//\" or a trailing '/')");
        }
        if (std::isdigit(static_cast<unsigned char>(token[0]))) {
            bad("token '" + token + "' starts with a digit");
        }
        for (char c : token) {
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
                bad(std::string("character '") + c + "' is not allowed (letters, digits, '_' and '/')");
            }
        }
        if (token.find("__") != std::string::npos) {
            bad("\"__\" is not allowed in a ROS 2 name");
        }
        if (end == body.size()) {
            return;
        }
        start = end + 1;
    }
}

}  // namespace

std::string dds_topic_name(const std::string& ros_namespace, const std::string& topic)
{
    check_name("ROS 2 namespace", ros_namespace, true);
    check_name("ROS 2 topic", topic, false);
    if (topic[0] == '/') {
        return "rt" + topic;
    }
    std::string ns = ros_namespace;
    if (!ns.empty() && ns[0] != '/') {
        ns = "/" + ns;
    }
    if (ns == "/") {
        ns.clear();
    }
    return "rt" + ns + "/" + topic;
}

int domain_from_env(int fallback)
{
    const char* d = std::getenv("ROS_DOMAIN_ID");
    if (d == nullptr || *d == '\0') {
        return fallback;
    }
    const std::string_view s(d);
    int value = -1;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size() || value < 0 || value > 232) {
        throw ConfigError("ROS_DOMAIN_ID='" + std::string(s) + "': expected a DDS domain id, an integer 0..232");
    }
    return value;
}

BusConfig ros2_bus_config(int domain_id, const std::string& participant_name)
{
    BusConfig c;
    c.domain_id = domain_id;
    c.partition.clear();  // ROS 2 uses no partitions
    c.participant_name = participant_name;
    c.user_data = kEnclaveUserData;  // what rmw sets: ROS 2 tools list only such participants' nodes
    c.validate();
    return c;
}

rmw_dds_common::msg::dds_::Gid_ gid(const std::string& guid_hex)
{
    rmw_dds_common::msg::dds_::Gid_ g;
    for (std::size_t i = 0; i < g.data().size() && 2 * i + 1 < guid_hex.size(); ++i) {
        unsigned value = 0;
        std::from_chars(guid_hex.data() + 2 * i, guid_hex.data() + 2 * i + 2, value, 16);
        g.data()[i] = static_cast<uint8_t>(value);
    }
    return g;
}

std::string guid_hex(const rmw_dds_common::msg::dds_::Gid_& gid) { return detail::guid_hex(gid.data().data()); }

std::string node_name_for(const std::string& id)
{
    std::string name;
    for (char c : id) {
        const char k = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
        if (k != '_' || name.empty() || name.back() != '_') {  // ROS names have no "__"
            name += k;
        }
    }
    if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) {
        name = "n" + name;
    }
    return name;
}

std::optional<Intent> qos_from_name(const std::string& name)
{
    if (name == "reliable") {
        return Intent::kRos2Default;
    }
    if (name == "best_effort") {
        return Intent::kRos2SensorData;
    }
    return std::nullopt;
}

Ros2Link::Ros2Link(const LinkConfig& config)
    : config_(config),
      cmd_vel_topic_(dds_topic_name(config.ros_namespace, config.cmd_vel)),
      odom_topic_(dds_topic_name(config.ros_namespace, config.odom))
{
    participant_ = std::make_unique<Participant>(ros2_bus_config(config.domain_id, config.participant_name));
    if (config.cmd_vel_stamped) {
        cmd_vel_stamped_.emplace(publisher<TwistStamped>(*participant_, cmd_vel_topic_, config.cmd_vel_qos));
    } else {
        cmd_vel_.emplace(publisher<Twist>(*participant_, cmd_vel_topic_, config.cmd_vel_qos));
    }
    odom_.emplace(subscriber<Odometry>(*participant_, odom_topic_, config.odom_qos,
                                       [this](const Odometry& o, const SampleInfo& info) {
                                           if (!info.valid_data) {
                                               return;
                                           }
                                           const uint64_t n = count_.load() + 1;
                                           {
                                               std::lock_guard lock(mutex_);
                                               latest_ = OdometrySample{o, n, steady_ns()};
                                           }
                                           count_.store(n);
                                       }));
    // rmw's graph: this participant has one node, whose writer is cmd_vel's and whose
    // reader is odom's. Transient local: a ROS 2 tool started later still gets it.
    rmw_dds_common::msg::dds_::NodeEntitiesInfo_ node;
    node.node_namespace(config.node_namespace);
    node.node_name(config.node_name);
    node.writer_gid_seq({gid(cmd_vel_ ? cmd_vel_->guid() : cmd_vel_stamped_->guid())});
    node.reader_gid_seq({gid(odom_->guid())});
    ParticipantEntitiesInfo info;
    info.gid(gid(participant_->guid()));
    info.node_entities_info_seq({node});
    graph_.emplace(publisher<ParticipantEntitiesInfo>(*participant_, kGraphTopic, Intent::kRos2Graph));
    if (auto st = graph_->write(info); !st) {
        throw ConfigError("the ROS 2 graph announcement on " + std::string(kGraphTopic) + " was refused: " +
                          st.error().message());
    }
}

Ros2Link::~Ros2Link()
{
    odom_.reset();  // waits for a callback in flight
    // The last Twist (the zero of a halt) reaches the robot before the writer goes.
    if (cmd_vel_) {
        cmd_vel_->wait_for_acknowledgments(std::chrono::milliseconds(500));
    } else {
        cmd_vel_stamped_->wait_for_acknowledgments(std::chrono::milliseconds(500));
    }
    cmd_vel_.reset();
    cmd_vel_stamped_.reset();
}

Status Ros2Link::send_velocity(double v, double w)
{
    Twist t;
    t.linear().x(v);
    t.angular().z(w);
    return send(t);
}

Status Ros2Link::send(const Twist& twist)
{
    if (cmd_vel_) {
        return cmd_vel_->write(twist);
    }
    TwistStamped t;
    const int64_t now = command_stamp_ns();
    t.header().stamp().sec(static_cast<int32_t>(now / 1'000'000'000));
    t.header().stamp().nanosec(static_cast<uint32_t>(now % 1'000'000'000));
    t.header().frame_id(config_.cmd_vel_frame);
    t.twist(twist);
    return cmd_vel_stamped_->write(t);
}

int64_t Ros2Link::command_stamp_ns() const
{
    if (config_.stamp_source == StampSource::kOdom) {
        std::lock_guard lock(mutex_);
        if (latest_) {
            const auto& stamp = latest_->odom.header().stamp();
            return static_cast<int64_t>(stamp.sec()) * 1'000'000'000 + stamp.nanosec() + (steady_ns() - latest_->received_ns);
        }
    }
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

const char* Ros2Link::cmd_vel_type() const
{
    return cmd_vel_ ? msg::TypeName<Twist>::value : msg::TypeName<TwistStamped>::value;
}

std::vector<std::string> Ros2Link::cmd_vel_readers_of_another_type() const
{
    std::vector<std::string> others;
    for (const auto& e : participant_->endpoints()) {
        if (e.kind == EndpointInfo::Kind::kSubscriber && e.topic == cmd_vel_topic_ && e.type_name != cmd_vel_type()) {
            others.push_back(e.type_name + " (" + (e.participant.empty() ? e.guid : e.participant) + ")");
        }
    }
    return others;
}

std::optional<OdometrySample> Ros2Link::latest_odometry() const
{
    std::lock_guard lock(mutex_);
    return latest_;
}

std::string Ros2Link::describe() const
{
    auto q = [](Intent i) { return qos_for(i).reliable ? "reliable" : "best effort"; };
    return cmd_vel_topic_ + (config_.cmd_vel_stamped ? " TwistStamped" : "") + " (" + q(config_.cmd_vel_qos) + "), " + odom_topic_ + " (" + q(config_.odom_qos) +
           "), ROS domain " + std::to_string(config_.domain_id);
}

}  // namespace pbi::bus::ros2
