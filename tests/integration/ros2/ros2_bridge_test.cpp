// The ROS 2 bridge: pbi-robot with `kind: ros2` and pbi-ros2-standin (a unicycle that
// speaks ROS 2's own DDS topics) in separate processes. The test drives pbi-robot as the
// arbiter would (PrimitiveCommand, heartbeats on pbi/task/status) and checks the
// stand-in's own pose (its stdout), not the bridge's belief. Each test has its own ROS
// namespace, so parallel runs never share rt/<ns>/cmd_vel.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "bus/ros2.hpp"
#include "heartbeats.hpp"
#include "messages.hpp"
#include "primitive_watch.hpp"
#include "robot_watch.hpp"
#include "sample_log.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

constexpr const char* kRobot = "rosbot";

// The ROS side of these tests: a domain away from PBI's (domain 0, busy with every other
// test), spread by pid; the namespace keeps runs that share a domain apart.
int ros_domain() { return 150 + static_cast<int>(::getpid() % 80); }

struct StandinPose {
    double x = NAN, y = NAN, yaw = NAN, v = NAN, w = NAN;
};

// "pose x=.. y=.. yaw=.. v=.. w=.." or "final x=.. y=.. yaw=.."
std::optional<StandinPose> parse_pose(const std::string& line)
{
    StandinPose p;
    if (std::sscanf(line.c_str(), "pose x=%lf y=%lf yaw=%lf v=%lf w=%lf", &p.x, &p.y, &p.yaw, &p.v, &p.w) == 5 ||
        std::sscanf(line.c_str(), "final x=%lf y=%lf yaw=%lf", &p.x, &p.y, &p.yaw) == 3) {
        return p;
    }
    return std::nullopt;
}

class Ros2Bridge : public ::testing::Test {
protected:
    void start_standin(const std::string& program = "pbi-ros2-standin", std::vector<std::string> extra = {})
    {
        std::vector<std::string> args{"--namespace", ns_, "--domain", std::to_string(ros_domain()), "--rate", "30"};
        args.insert(args.end(), extra.begin(), extra.end());
        standin_ = &rig_.start(program, args);
        const auto ready = standin_->wait_for_line("READY", 20s);
        ASSERT_TRUE(ready) << program << " did not start";
        EXPECT_NE(ready->find("rt" + ns_ + "/odom"), std::string::npos) << *ready;
    }

    // pbi-robot kind ros2 on the test's namespace; `ros2_keys` are more lines of its ros2: block.
    void start_robot(const std::string& ros2_keys = "")
    {
        const std::string config = rig_.write("robot.yaml", "robot_id: other\nkind: ros2\nlog_level: info\ndeadman_timeout: 1.0\n"
                                                            "ros2:\n  domain_id: " + std::to_string(ros_domain()) +
                                                                "\n  namespace: " + ns_ + "\n  odom_timeout: 1.0\n" + ros2_keys);
        robot_ = &rig_.start_logged("pbi-robot", {"--config", config, "--robot-id", kRobot});
        auto c = rig_.log(bus::topics::kRobotCapabilities)
                     .find([](const msg::RobotCapabilities& x) { return x.robot_id() == kRobot; },
                           60s);  // generous: a loaded 2-core CI machine once took > 20 s
        ASSERT_TRUE(c) << "no RobotCapabilities from pbi-robot, which "
                       << (robot_->wait(0ms) ? "has exited" : "is still running");
        caps_ = *c;
        ASSERT_TRUE(commands_.wait_for_matched(1, 20s));
        ASSERT_TRUE(status_reader_.wait_for_matched(1, 20s));
        beats_.emplace(status_, kRobot);
    }

    void send(const std::string& id, const std::string& primitive, std::vector<msg::Parameter> params = {})
    {
        ASSERT_TRUE(commands_.write(primitive_command(id, msg::primitive_call(primitive, std::move(params)), kRobot)));
    }

    std::optional<msg::PrimitiveStatus> wait_status(const std::string& id,
                                                    const std::function<bool(const msg::PrimitiveStatus&)>& pred,
                                                    std::chrono::milliseconds timeout)
    {
        return primitive_status(statuses_, id, pred, timeout);
    }
    msg::PrimitiveStatus wait_end(const std::string& id, std::chrono::milliseconds timeout = 60s)
    {
        return primitive_end(statuses_, id, timeout);
    }
    // Sends a motion primitive once the bridge has odometry from the stand-in (before it
    // has, the bridge refuses motion): pbi-robot logs "first odometry" when its first
    // sample is in. Returns `id`.
    std::string send_motion(const std::string& id, const std::string& primitive, std::vector<msg::Parameter> params = {})
    {
        if (!had_odometry_) {
            had_odometry_ = robot_->wait_for_line("first odometry", 30s).has_value();
            EXPECT_TRUE(had_odometry_) << "pbi-robot logged no first odometry from the stand-in";
        }
        send(id, primitive, std::move(params));
        return id;
    }
    // Waits until `id` reaches a RUNNING status (the bridge really drives).
    bool wait_running(const std::string& id)
    {
        return wait_status(id, [](const msg::PrimitiveStatus& x) { return x.state() == msg::PRIMITIVE_RUNNING; }, 20s)
            .has_value();
    }
    // The stand-in's next pose line that satisfies `pred`.
    std::optional<StandinPose> standin_pose(const std::function<bool(const StandinPose&)>& pred,
                                            std::chrono::milliseconds timeout)
    {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left <= 0ms) {
                return std::nullopt;
            }
            const auto line = standin_->read_line(left);
            if (!line) {
                return std::nullopt;
            }
            if (auto p = parse_pose(*line); p && pred(*p)) {
                return p;
            }
        }
    }
    // The first pose line the stand-in writes from now on that satisfies `pred`: what it
    // does after something the test did, not a line it wrote before.
    std::optional<StandinPose> fresh_standin_pose(const std::function<bool(const StandinPose&)>& pred,
                                                  std::chrono::milliseconds timeout)
    {
        standin_->skip_pending();
        return standin_pose(pred, timeout);
    }
    // Ends the stand-in and returns its final pose.
    std::optional<StandinPose> standin_final()
    {
        standin_->signal(SIGTERM);
        auto p = standin_pose([](const StandinPose& s) { return std::isnan(s.v); }, 10s);
        EXPECT_EQ(standin_->wait(10s), 0);
        return p;
    }

    // Writes `o` `times` times as a robot without a cmd_vel reader would, and waits until
    // the bridge has acknowledged them (start_robot with "odom_qos: reliable"): proven
    // delivered before the next command goes out, with no pause between the writes.
    void odometry_only(const bus::ros2::Odometry& o, int times = 1)
    {
        if (!fake_) {
            fake_ = std::make_unique<bus::Participant>(
                bus::ros2::ros2_bus_config(ros_domain(), "ros2-bridge-test-odometry-only"));
            fake_odom_.emplace(bus::ros2::publisher<bus::ros2::Odometry>(*fake_, bus::ros2::dds_topic_name(ns_, "odom"),
                                                                         bus::Intent::kRos2Default));
            ASSERT_TRUE(fake_odom_->wait_for_matched(1, 20s));
        }
        for (int i = 0; i < times; ++i) {
            ASSERT_TRUE(fake_odom_->write(o));
        }
        ASSERT_TRUE(fake_odom_->wait_for_acknowledgments(20s)) << "pbi-robot's odom reader never acknowledged the samples";
    }
    // Odometry at the origin in the bridge's default frames.
    static bus::ros2::Odometry odometry_at_origin()
    {
        bus::ros2::Odometry o;
        o.header().frame_id("odom");
        o.child_frame_id("base_footprint");
        o.pose().pose().orientation().w(1);
        return o;
    }

    // Goto a point, then check where the stand-in really is.
    void goto_reaches_its_point()
    {
        const std::string id = send_motion("g1", "Goto", {msg::point_parameter("position", 0.6, 0.3)});
        const auto t0 = std::chrono::steady_clock::now();
        const auto end = wait_end(id, 40s);
        const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_EQ(end.state(), msg::PRIMITIVE_SUCCEEDED) << end.message();
        // The end of motion sent a zero Twist: the stand-in stands still.
        const auto still = fresh_standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s);
        ASSERT_TRUE(still) << "the stand-in never stopped";
        const auto fin = standin_final();
        ASSERT_TRUE(fin);
        // The bridge's state comes from the stand-in's odometry: the state that shows where
        // the stand-in ended (its last odometry; it prints 4 decimals) is the one to judge.
        const msg::RobotState s = states_
                                      .find([&](const msg::RobotState& x) {
                                          return x.robot_id() == kRobot && std::abs(x.pose().x() - fin->x) < 1e-3 &&
                                                 std::abs(x.pose().y() - fin->y) < 1e-3;
                                      }, 5s)
                                      .value_or(newest(states_, kRobot));
        EXPECT_NEAR(s.pose().x(), 0.6, 0.06);
        EXPECT_NEAR(s.pose().y(), 0.3, 0.06);
        // The bridge stops within goal_tolerance (0.05 m) on odometry, then the robot coasts
        // at ~0.05 m/s until the zero Twist arrives: 3 cm allow 0.6 s of that on a loaded host.
        EXPECT_LE(std::hypot(fin->x - 0.6, fin->y - 0.3), 0.08);
        // 0.67 m at no more than 0.22 m/s, after turning 0.46 rad: at least 3 s.
        EXPECT_GE(took, std::hypot(0.6, 0.3) / 0.22 - 0.1);
        std::printf("ros2 Goto (0.6, 0.3) from the origin: %.2f s, the stand-in ends %.3f m from the goal\n", took,
                    std::hypot(fin->x - 0.6, fin->y - 0.3));
    }

    static inline int counter_ = 0;
    const std::string ns_ = "/pbi_test_" + std::to_string(::getpid()) + "_" + std::to_string(++counter_);
    ServiceRig rig_{"ros2-bridge"};
    Process* standin_ = nullptr;
    Process* robot_ = nullptr;
    bool had_odometry_ = false;
    bus::Publisher<msg::PrimitiveCommand>& commands_ = rig_.publisher(bus::topics::kPrimitiveCommand);
    bus::Publisher<msg::ArbitrationStatus>& status_ = rig_.publisher(bus::topics::kTaskStatus);
    // pbi/primitive/status carries events (a late reader misses them): the test's own reader,
    // so that start_robot can wait for it to match pbi-robot's writer.
    SampleLog<msg::PrimitiveStatus> statuses_;
    bus::Subscriber<msg::PrimitiveStatus> status_reader_ = rig_.bus().subscriber(
        bus::topics::kPrimitiveStatus, [this](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) {
            if (i.valid_data) statuses_.add(s);
        });
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
    msg::RobotCapabilities caps_;
    std::optional<Heartbeats> beats_;  // after the rig: it writes on status_
    std::unique_ptr<bus::Participant> fake_;  // odometry_only's robot
    std::optional<bus::Publisher<bus::ros2::Odometry>> fake_odom_;
};

TEST_F(Ros2Bridge, AdvertisesTheRos2PrimitivesAndRefusesMotionWithoutARobot)
{
    start_robot();
    EXPECT_EQ(caps_.robot_kind(), "ros2");
    std::vector<std::string> names;
    for (const auto& p : caps_.primitives()) {
        names.push_back(p.name());
    }
    EXPECT_EQ(names, (std::vector<std::string>{"Goto", "GoHome", "Move", "Turn", "Stop"}));
    send("g0", "Goto", {msg::point_parameter("position", 1, 0)});
    const auto end = wait_end("g0", 20s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_REJECTED);
    EXPECT_NE(end.message().find("no odometry"), std::string::npos) << end.message();
    EXPECT_NE(end.message().find("rt" + ns_ + "/odom"), std::string::npos) << end.message();
}

TEST_F(Ros2Bridge, GotoReachesItsPointOnTheStandin)
{
    start_standin();
    start_robot();
    goto_reaches_its_point();
}

TEST_F(Ros2Bridge, StopStopsTheStandin)
{
    start_standin();
    start_robot();
    const std::string m1 =
        send_motion("m1", "Move", {msg::scalar_parameter("velocity", 0.1), msg::scalar_parameter("duration", 20.0)});
    ASSERT_TRUE(wait_running(m1));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.v > 0.09; }, 5s)) << "the stand-in never moved";
    send("s1", "Stop");
    EXPECT_EQ(wait_end(m1, 10s).state(), msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(wait_end("s1", 10s).state(), msg::PRIMITIVE_SUCCEEDED);
    const auto still = fresh_standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s);
    ASSERT_TRUE(still) << "the stand-in still moves after Stop";
    const auto later = fresh_standin_pose([](const StandinPose&) { return true; }, 5s);
    ASSERT_TRUE(later);
    EXPECT_EQ(later->x, still->x);  // it stays where it stopped
    EXPECT_GT(still->x, 0.0);  // it had moved forward
}

TEST_F(Ros2Bridge, OdometrySilenceHaltsTheBridge)
{
    start_standin();
    start_robot();
    const std::string g2 = send_motion("g2", "Goto", {msg::point_parameter("position", 3.0, 0.0)});
    ASSERT_TRUE(wait_running(g2));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.v > 0.1; }, 10s)) << "the stand-in never moved";
    standin_->signal(SIGSTOP);  // the robot's odometry goes silent (and it hears nothing)
    const auto end = wait_end(g2, 10s);
    standin_->signal(SIGCONT);
    ASSERT_EQ(end.state(), msg::PRIMITIVE_FAILED) << end.message();
    EXPECT_NE(end.message().find("odometry silent"), std::string::npos) << end.message();
    // The zero Twist sent on halt is reliable: the stand-in gets it once it runs again.
    EXPECT_TRUE(fresh_standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s))
        << "the stand-in kept driving after the halt";
}

// A base that takes TwistStamped on cmd_vel (ros2_control's diff drive on Jazzy) and
// publishes odom best-effort.
TEST_F(Ros2Bridge, StampedCmdVelAndBestEffortOdometry)
{
    start_standin("pbi-ros2-standin", {"--stamped", "--odom-qos", "best_effort"});
    start_robot("  cmd_vel_stamped: true\n");
    goto_reaches_its_point();
}

// ROS 2's graph tools see the bridge as the node /pbi/rosbot: its participant carries
// rmw's enclave USER_DATA, and its ros_discovery_info (rmw_dds_common's message, decoded
// here) names that node with the GIDs of its cmd_vel writer and odom reader, as this
// test's own discovery reports them.
TEST_F(Ros2Bridge, Ros2ToolsSeeTheBridgeAsANodeWithItsTopics)
{
    start_robot();
    bus::Participant tool(bus::ros2::ros2_bus_config(ros_domain(), "ros2-bridge-test-graph-tool"));
    SampleLog<bus::ros2::ParticipantEntitiesInfo> infos;
    auto reader = bus::ros2::subscriber<bus::ros2::ParticipantEntitiesInfo>(
        tool, bus::ros2::kGraphTopic, bus::Intent::kRos2Graph,
        [&](const bus::ros2::ParticipantEntitiesInfo& x, const bus::SampleInfo& i) {
            if (i.valid_data) infos.add(x);
        });
    const std::string cmd_vel = "rt" + ns_ + "/cmd_vel", odom = "rt" + ns_ + "/odom";
    std::optional<bus::EndpointInfo> writer, odom_reader, graph_writer;
    ASSERT_TRUE(tool.wait_for_endpoints(
        [&](const std::vector<bus::EndpointInfo>& all) {
            for (const auto& e : all) {
                const bool pub = e.kind == bus::EndpointInfo::Kind::kPublisher;
                if (pub && e.topic == cmd_vel) writer = e;
                if (!pub && e.topic == odom) odom_reader = e;
            }
            for (const auto& e : all) {  // the bridge's own announcement writer
                if (writer && e.kind == bus::EndpointInfo::Kind::kPublisher && e.topic == bus::ros2::kGraphTopic &&
                    e.guid.substr(0, 24) == writer->guid.substr(0, 24)) {
                    graph_writer = e;
                }
            }
            return writer && odom_reader && graph_writer;
        },
        20s))
        << "the bridge's cmd_vel writer, odom reader and ros_discovery_info writer were not all discovered";
    EXPECT_EQ(writer->participant_user_data, "enclave=/;");
    EXPECT_EQ(odom_reader->participant_user_data, "enclave=/;");
    EXPECT_EQ(graph_writer->type_name, "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
    // Other bridges may share the domain: the bridge's is the one whose participant GID
    // has the prefix of the cmd_vel writer's GUID.
    const auto info = infos.find(
        [&](const bus::ros2::ParticipantEntitiesInfo& x) {
            return bus::ros2::guid_hex(x.gid()).substr(0, 24) == writer->guid.substr(0, 24);
        },
        20s);
    ASSERT_TRUE(info) << "no ros_discovery_info from the bridge's participant";
    EXPECT_EQ(bus::ros2::guid_hex(info->gid()).substr(24), "000001c1");  // the participant entity
    ASSERT_EQ(info->node_entities_info_seq().size(), 1u);
    const auto& node = info->node_entities_info_seq()[0];
    EXPECT_EQ(node.node_namespace(), "/pbi");
    EXPECT_EQ(node.node_name(), "rosbot");
    ASSERT_EQ(node.writer_gid_seq().size(), 1u);
    EXPECT_EQ(bus::ros2::guid_hex(node.writer_gid_seq()[0]), writer->guid);
    ASSERT_EQ(node.reader_gid_seq().size(), 1u);
    EXPECT_EQ(bus::ros2::guid_hex(node.reader_gid_seq()[0]), odom_reader->guid);
}

// A base that reads TwistStamped while the bridge sends Twist matches nothing: the bridge
// finds the other reader in discovery, warns, and the Goto ends with the reason at once,
// not at the 20 s stall timeout.
TEST_F(Ros2Bridge, ATwistStampedBaseTellsATwistBridgeAtOnce)
{
    start_standin("pbi-ros2-standin", {"--stamped"});
    start_robot();
    const auto t0 = std::chrono::steady_clock::now();
    const std::string id = send_motion("g1", "Goto", {msg::point_parameter("position", 0.6, 0.3)});
    const auto end = wait_end(id, 10s);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(end.state() == msg::PRIMITIVE_REJECTED || end.state() == msg::PRIMITIVE_FAILED) << end.message();
    EXPECT_NE(end.message().find("rt" + ns_ + "/cmd_vel is read as geometry_msgs::msg::dds_::TwistStamped_ (pbi-ros2-standin"),
              std::string::npos)
        << end.message();
    EXPECT_NE(end.message().find("set ros2.cmd_vel_stamped: true"), std::string::npos) << end.message();
    EXPECT_TRUE(robot_->wait_for_line("cmd_vel type mismatch", 10s)) << "pbi-robot did not warn";
    const auto still = fresh_standin_pose([](const StandinPose&) { return true; }, 5s);
    ASSERT_TRUE(still);
    EXPECT_EQ(still->x, 0.0) << "the stand-in moved on a Twist it does not read";
    std::printf("Twist bridge, TwistStamped base: the Goto ended %.2f s after it was sent\n", took);
}

// Odometry but nobody reading cmd_vel (a wrong topic, or the base driver down): the bridge
// drives blind, and says so.
TEST_F(Ros2Bridge, CommandsNobodyReadsAreReported)
{
    start_robot("  odom_qos: reliable\n");
    ASSERT_NO_FATAL_FAILURE(odometry_only(odometry_at_origin()));
    send_motion("g5", "Goto", {msg::point_parameter("position", 1, 0)});
    const auto unheard = robot_->wait_for_line("cmd_vel unheard", 10s);
    ASSERT_TRUE(unheard) << "pbi-robot did not report that nobody reads its cmd_vel";
    EXPECT_NE(unheard->find("topic=rt" + ns_ + "/cmd_vel"), std::string::npos) << *unheard;
    // With no more odometry the Goto then fails on the silence.
    EXPECT_EQ(wait_end("g5", 20s).state(), msg::PRIMITIVE_FAILED);
}

// Odometry in another frame than the configured one (ros2.base_frame, base_footprint by
// default) is refused, counted and logged, and motion is refused naming why.
TEST_F(Ros2Bridge, OdometryOfAnotherChildFrameIsRefusedWithTheReason)
{
    start_standin("pbi-ros2-standin", {"--child-frame", "base_link"});
    start_robot();
    const auto refused = robot_->wait_for_line("odometry refused", 30s);
    ASSERT_TRUE(refused) << "pbi-robot did not log the refusal";
    EXPECT_NE(refused->find("count=1 "), std::string::npos) << *refused;
    send("g4", "Goto", {msg::point_parameter("position", 1, 0)});
    const auto end = wait_end("g4", 20s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_REJECTED);
    EXPECT_NE(end.message().find("no odometry"), std::string::npos) << end.message();
    EXPECT_NE(end.message().find("(odometry refused: child_frame_id 'base_link', expected 'base_footprint' (ros2.base_frame))"),
              std::string::npos)
        << end.message();
}

// A base on its own clock, 100 s ahead of this host's, that brakes on a TwistStamped
// stamped more than 0.5 s before its own time (ros2_control's cmd_vel_timeout): the skew is
// reported, and wall-clock stamps never move it.
TEST_F(Ros2Bridge, ARobotOnAnotherClockIsReportedAndDropsWallStamps)
{
    start_standin("pbi-ros2-standin", {"--stamped", "--clock-offset", "100", "--cmd-vel-timeout", "0.5"});
    start_robot("  cmd_vel_stamped: true\n");
    // Logged as the first odometry is taken, before "first odometry".
    const auto skew = robot_->wait_for_line("odometry clock", 30s);
    ASSERT_TRUE(skew) << "pbi-robot did not report the skew";
    // The stamp against this host's clock when the sample is checked: 100 s less its age.
    double seconds = 0;
    ASSERT_EQ(std::sscanf(skew->c_str() + skew->find("skew_s="), "skew_s=%lf", &seconds), 1) << *skew;
    EXPECT_GT(seconds, 99.0) << *skew;
    EXPECT_LE(seconds, 100.0) << *skew;
    EXPECT_NE(skew->find("set ros2.stamp_source: odom"), std::string::npos) << *skew;
    const std::string m1 =
        send_motion("m1", "Move", {msg::scalar_parameter("velocity", 0.1), msg::scalar_parameter("duration", 2.0)});
    const auto stale = standin_->wait_for_line("stale cmd_vel", 10s);
    ASSERT_TRUE(stale) << "the stand-in took wall-stamped commands";
    EXPECT_EQ(wait_end(m1, 20s).state(), msg::PRIMITIVE_SUCCEEDED);
    const auto fin = standin_final();
    ASSERT_TRUE(fin);
    EXPECT_EQ(fin->x, 0.0) << "the stand-in moved on stale commands";
}

// stamp_source: odom stamps the commands in the robot's own time: the same base drives.
TEST_F(Ros2Bridge, OdomStampsDriveARobotOnAnotherClock)
{
    start_standin("pbi-ros2-standin", {"--stamped", "--clock-offset", "100", "--cmd-vel-timeout", "0.5"});
    start_robot("  cmd_vel_stamped: true\n  stamp_source: odom\n");
    goto_reaches_its_point();
}

// The PBI deadman (no arbiter heartbeat) and pbi-robot's own exit both end in a zero Twist.
TEST_F(Ros2Bridge, DeadmanAndShutdownStopTheStandin)
{
    start_standin();
    start_robot();
    const std::string m1 =
        send_motion("m1", "Move", {msg::scalar_parameter("velocity", 0.1), msg::scalar_parameter("duration", 30.0)});
    ASSERT_TRUE(wait_running(m1));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.v > 0.09; }, 5s)) << "the stand-in never moved";
    beats_.reset();
    const auto end = wait_end(m1, 10s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_FAILED);
    EXPECT_NE(end.message().find("deadman"), std::string::npos) << end.message();
    EXPECT_TRUE(fresh_standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s))
        << "the stand-in kept driving after the deadman";

    beats_.emplace(status_, kRobot);
    const std::string t1 =
        send_motion("t1", "Turn", {msg::scalar_parameter("angular_velocity", 0.5), msg::scalar_parameter("duration", 30.0)});
    ASSERT_TRUE(wait_running(t1));
    ASSERT_TRUE(standin_pose([](const StandinPose& p) { return p.w > 0.4; }, 5s)) << "the stand-in never turned";
    robot_->signal(SIGTERM);
    EXPECT_EQ(robot_->wait(20s), 0);
    EXPECT_TRUE(fresh_standin_pose([](const StandinPose& p) { return p.v == 0 && p.w == 0; }, 5s))
        << "the stand-in kept turning after pbi-robot exited";
}

// A robot whose odometry is garbage (NaN pose, in the right frames) is treated as one
// without odometry: motion is refused with the reason, and pbi-robot goes on running.
TEST_F(Ros2Bridge, MalformedOdometryIsNoOdometry)
{
    start_robot("  odom_qos: reliable\n");
    bus::ros2::Odometry o = odometry_at_origin();
    o.pose().pose().position().x(std::nan(""));
    ASSERT_NO_FATAL_FAILURE(odometry_only(o, 10));
    send("g3", "Goto", {msg::point_parameter("position", 1, 0)});
    const auto end = wait_end("g3", 20s);
    EXPECT_EQ(end.state(), msg::PRIMITIVE_REJECTED);
    EXPECT_NE(end.message().find("no odometry"), std::string::npos) << end.message();
    EXPECT_NE(end.message().find("(odometry refused: a pose or twist that is not finite)"), std::string::npos)
        << end.message();
    EXPECT_FALSE(robot_->wait(200ms)) << "pbi-robot exited";
}

#ifdef PBI_ROS2_CROSS_VENDOR
// The bridge on this build's vendor, the stand-in on the other one: what a ROS 2 robot on
// another rmw (rmw_fastrtps_cpp or rmw_cyclonedds_cpp) sees.
TEST_F(Ros2Bridge, CrossVendorGotoReachesItsPoint)
{
    const std::string other = std::string(bus::Participant::vendor()) == "fastdds" ? "cyclonedds" : "fastdds";
    start_standin("pbi-ros2-standin-" + other);
    start_robot();
    goto_reaches_its_point();
}
#endif

}  // namespace
}  // namespace pbi::testing
