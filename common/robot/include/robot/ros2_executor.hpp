// The executor of a ROS 2 mobile robot (kind "ros2"): it drives the robot only through
// the robot's velocity command (cmd_vel: linear.x, angular.z) and knows where it is only
// from the robot's odometry (odom). No map, no planner:
//   Goto(position)            go-to-goal controller on odometry: turn towards the point,
//                             drive with a heading correction, stop within goal_tolerance
//   GoHome()                  Goto the configured home (the odometry origin by default)
//   Move(velocity, duration)  add a forward velocity to whatever runs, for duration s
//   Turn(angular_velocity, duration)   add an angular velocity likewise
//   Stop()                    zero velocity at once; every running primitive is preempted
// Goto and GoHome replace one another; Move and Turn are overlays, as on the vacuum robot.
//
// The link to the robot is a VelocityPort, implemented over DDS by the service (ROS 2's
// own topics, bus/ros2.hpp); this file knows nothing of DDS. Deadman towards the robot:
// halt() and the end of motion send a zero velocity; while active, odometry that stays
// silent for odom_timeout seconds halts everything FAILED with the reason, and so does a
// port that knows the commands cannot reach the robot (command_blocked). Poses are
// reported in the PBI world frame: odom_in_world places the robot's odometry frame in it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/executor.hpp"
#include "robot/geometry.hpp"

namespace pbi::robot {

// What the robot's odometry says, in its odometry frame.
struct OdomReading {
    Pose pose;       // x, y and yaw (from the orientation quaternion)
    double v = 0;    // forward velocity, m/s (twist.linear.x, child frame)
    double w = 0;    // yaw rate, rad/s (twist.angular.z)
};

class VelocityPort {
public:
    virtual ~VelocityPort() = default;
    // Sends one velocity command (m/s forward, rad/s counter-clockwise).
    virtual void command(double v, double w) = 0;
    // The newest odometry with the number of samples received so far (it grows with
    // every new sample); nullopt before the first one.
    virtual std::optional<std::pair<uint64_t, OdomReading>> odometry() = 0;
    // The link in words for messages, e.g. "rt/cmd_vel, rt/odom (domain 0)".
    virtual std::string describe() const = 0;
    // Why commands cannot move the robot, "" while nothing is known against them (e.g. the
    // robot reads cmd_vel as another message type): motion is refused, or fails, with it.
    virtual std::string command_blocked() { return {}; }
    // Why the newest odometry sample was refused (e.g. its frame ids), "" when none was:
    // named where motion is refused or halted for want of odometry.
    virtual std::string odometry_refused() const { return {}; }
};

struct Ros2Params {
    double max_linear = 0.22;       // m/s, |cmd_vel.linear.x| (TurtleBot3 Burger's limit)
    double max_angular = 2.0;       // rad/s, |cmd_vel.angular.z|
    double linear_gain = 1.0;       // 1/s: forward speed per metre to the goal
    double heading_gain = 2.5;      // 1/s: yaw rate per radian of heading error
    double turn_in_place = 0.6;     // rad: a larger heading error turns on the spot first
    double goal_tolerance = 0.05;   // m: Goto and GoHome succeed within it
    double workspace = 50;          // m: Goto points within [-workspace, workspace]
    double odom_timeout = 0.5;      // s of odometry silence (while active) before halting
    double stall_timeout = 20;      // s without getting 1 cm closer before a Goto fails
    double move_duration = 1.0;     // s, Move and Turn when no duration is given
    double max_duration = 60.0;     // s, the longest Move or Turn
    double progress_period = 0.5;   // s between RUNNING updates
    Pose odom_in_world;             // the odometry frame's origin in the world frame
    std::optional<Vec2> home;       // world frame; the odometry origin when absent
};

class Ros2Executor : public Executor {
public:
    Ros2Executor(std::unique_ptr<VelocityPort> port, Ros2Params params);
    ~Ros2Executor() override;  // sends a zero velocity

    std::string kind() const override { return "ros2"; }
    const std::vector<msg::PrimitiveSpec>& primitives() const override { return specs_; }
    Updates submit(const std::string& command_id, const msg::PrimitiveCall& call) override;
    Updates step(double dt) override;
    Updates halt(msg::PrimitiveState state, const std::string& reason) override;
    bool active() const override;
    void fill_state(msg::RobotState& state) const override;
    bool fill_map(msg::GridMap&) const override { return false; }
    uint64_t map_revision() const override { return 0; }
    // Goto / GoHome: the straight line from where it started to its goal.
    PlannedPath planned_path() const override;
    uint64_t path_revision() const override { return path_revision_; }

    const Ros2Params& params() const { return params_; }
    const std::vector<PrimitiveDef>& definitions() const { return defs_; }
    // The last velocity sent (v, w).
    std::pair<double, double> last_command() const { return {last_v_, last_w_}; }
    // The newest odometry pose in the world frame (the odometry origin before any).
    Pose world_pose() const;

private:
    struct Running {
        std::string command_id;
        std::string primitive;
        Vec2 goal;               // world frame (Goto, GoHome)
        Vec2 start;              // world frame
        double start_distance = 0;
        double best_distance = 0;
        double since_better = 0;
        double v = 0, w = 0;     // overlays
        double remaining = 0;    // overlays, s
        double duration = 0;
        double since_progress = 0;
        double progress = 0;
        bool announced = false;
    };
    Updates finish(std::optional<Running>& slot, msg::PrimitiveState state, const std::string& message);
    void refresh_odometry();
    // " (<why the newest odometry was refused>)", or "".
    std::string refused_odometry() const;
    void send(double v, double w);

    std::unique_ptr<VelocityPort> port_;
    const Ros2Params params_;
    std::vector<PrimitiveDef> defs_;
    std::vector<msg::PrimitiveSpec> specs_;
    std::optional<Running> main_;   // Goto, GoHome
    std::optional<Running> move_;   // Move overlay
    std::optional<Running> turn_;   // Turn overlay
    std::optional<OdomReading> odom_;
    uint64_t odom_seq_ = 0;
    double odom_silence_ = 0;       // s since the last new odometry sample
    double last_v_ = 0, last_w_ = 0;
    bool moving_ = false;           // a non-zero command was sent since the last zero
    uint64_t path_revision_ = 0;
};

// A world-frame yaw from an odometry quaternion (z axis up).
double yaw_from_quaternion(double x, double y, double z, double w);

// Reads the executor keys of the "ros2" kind (ros2.limits.*, ros2.goto.*, ros2.odom_timeout,
// ros2.odom_in_world.*, ros2.home.*; see deploy/robot-ros2.yaml). The link keys
// (domain, namespace, topics, QoS) are the service's.
Ros2Params read_ros2_params(app::ConfigFile& file);

}  // namespace pbi::robot
