// The executor of a simulated manipulator: a planar 3R arm over a table
// (robot/arm_kinematics.hpp) with a parallel gripper, objects lying on the table. Kind
// "arm". Its primitives:
//   Goto(position)             the tool to a point on the table: inverse kinematics (the
//                              tool angle chosen near radial), then a quintic joint-space
//                              trajectory under the joint velocity / acceleration limits;
//                              a point off the table, out of reach or only reachable
//                              outside the joint limits is REJECTED with the reason
//   GoHome()                   the home joint configuration, the same way
//   Move(velocity, angle, duration)   a Cartesian jog: the tool moves at `velocity` m/s
//                              along its own axis turned by `angle` (rad, counter-clockwise;
//                              0 forward, pi/2 left; fixed in the world when it starts),
//                              its angle held, joint rates by damped least squares on the
//                              Jacobian, scaled to the joint velocity limit; FAILED at a
//                              joint limit or the table's edge
//   Grasp(state)               "close": the gripper closes in grasp_time s and holds the
//                              object within grasp_radius of the tool (FAILED, gripper
//                              closed empty, when there is none); "open": it opens and the
//                              object held stays where the tool is
//   Stop()                     zero velocity at once; every running primitive is preempted
// Goto, GoHome and Move are exclusive (a new one preempts the one running); Grasp runs
// beside them. An object held moves with the tool.
//
// RobotState: pose = the tool (x, y, tool angle), velocity = the tool's in its own frame,
// joint_positions = [q1, q2, q3 (rad), gripper opening (m)], tool_pose = the tool at the
// table's height, rotated by the tool angle about z. pbi/sim/truth: the tool's pose.
// Not thread-safe.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/arm_kinematics.hpp"
#include "robot/executor.hpp"
#include "robot/expected.hpp"

namespace pbi::robot {

struct TableObject {
    std::string id;
    Vec2 position;
    bool held = false;
};

// The table and what lies on it, from a world file:
//   table XMIN YMIN XMAX YMAX [HEIGHT]    the table top (m), once; height default 0
//   object ID X Y                         an object on it, ids unique
// '#' starts a comment. Errors name the file and the line.
struct TableWorld {
    Box table{{-1, -1}, {1, 1}};
    double height = 0;
    std::vector<TableObject> objects;
    std::string source;  // the file it came from
};
Expected<TableWorld> parse_table_world(const std::string& text, const std::string& source);
Expected<TableWorld> load_table_world(const std::string& path);

struct ArmParams {
    ArmGeometry geometry;
    Joints home{0, 0, 0};               // rad; must be within the limits
    double max_joint_velocity = 1.0;    // rad/s, each joint
    double max_joint_acceleration = 2.0;  // rad/s^2, each joint (Goto / GoHome trajectories, braking)
    double gripper_opening = 0.08;      // m, fully open
    double grasp_time = 0.5;            // s to open or close
    double grasp_radius = 0.12;         // m: an object this near the tool (in the plane) is grasped
    double goal_tolerance = 1e-3;       // m: a Goto ends when the trajectory does; checked by FK
    double move_duration = 1.0;         // s, Move without a duration
    double max_duration = 30.0;         // s, the longest Move
    double max_jog_speed = 0.3;         // m/s, Move's velocity bound
    double progress_period = 0.5;       // s between RUNNING updates
};

class ArmExecutor : public Executor {
public:
    ArmExecutor(TableWorld world, ArmParams params);
    ~ArmExecutor() override;

    std::string kind() const override { return "arm"; }
    const std::vector<msg::PrimitiveSpec>& primitives() const override { return specs_; }
    Updates submit(const std::string& command_id, const msg::PrimitiveCall& call) override;
    Updates step(double dt) override;
    Updates halt(msg::PrimitiveState state, const std::string& reason) override;
    bool active() const override;
    void fill_state(msg::RobotState& state) const override;
    bool fill_map(msg::GridMap&) const override { return false; }
    uint64_t map_revision() const override { return 0; }
    // Goto / GoHome: the tool's path along the planned trajectory, sampled.
    PlannedPath planned_path() const override;
    uint64_t path_revision() const override { return path_revision_; }
    // The simulation's truth: the tool's pose (the arm knows its joints exactly), no
    // vacuum, no pellets.
    bool simulated() const override { return true; }
    bool fill_truth(msg::SimTruth& truth) const override;

    const Joints& joints() const { return q_; }
    const Joints& joint_velocities() const { return qd_; }
    Pose tool() const { return forward_kinematics(params_.geometry, q_); }
    double gripper() const { return gripper_; }  // m open
    const std::vector<TableObject>& objects() const { return world_.objects; }
    const TableObject* held() const;
    const TableWorld& world() const { return world_; }
    const ArmParams& params() const { return params_; }
    const std::vector<PrimitiveDef>& definitions() const { return defs_; }

    class Motion;  // a running motion primitive (internal)

private:
    void brake_joints(double dt);
    struct Running {
        std::string command_id;
        std::string primitive;
        std::unique_ptr<Motion> motion;  // null for Grasp
        double since_progress = 0;
        bool announced = false;
    };
    Updates finish(std::optional<Running>& slot, msg::PrimitiveState state, const std::string& message);
    void set_joints(const Joints& q);
    Updates start_trajectory(const std::string& command_id, const std::string& name, const Joints& goal,
                             const std::string& what);
    void step_grasp(double dt, Updates& out);

    TableWorld world_;
    const ArmParams params_;
    std::vector<PrimitiveDef> defs_;
    std::vector<msg::PrimitiveSpec> specs_;
    Joints q_{};
    Joints qd_{};
    double gripper_ = 0;
    double gripper_target_ = 0;
    std::optional<Running> motion_;  // Goto, GoHome, Move
    std::optional<Running> grasp_;   // Grasp
    bool grasp_close_ = false;
    std::string released_;  // the object the running Grasp(open) let go of
    uint64_t path_revision_ = 0;
    std::vector<Vec2> path_;
    Vec2 tool_velocity_{};
    double tool_omega_ = 0;
};

// The "arm" kind: the table world named by `world`, with the keys base, links,
// joint_min, joint_max, home, and arm.* (see deploy/arm.yaml for every key and unit).
std::unique_ptr<Executor> make_arm_executor(app::ConfigFile& file, const std::string& config_dir);

}  // namespace pbi::robot
