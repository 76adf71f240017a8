# pbi-robot with the simulated manipulator: a planar 3R arm over a table,
# kind "arm" (common/robot/include/robot/arm_executor.hpp). Units SI, angles rad.
# `pbi-robot --config deploy/arm.yaml [--robot-id ID]`.
robot_id: arm              # DDS key of its samples; --robot-id overrides
kind: arm                  # the executor (robot::executor_kinds())
log_level: info
world: worlds/table.world  # relative to this file: the table and the objects on it
control_rate_hz: 50        # control ticks per simulated second; RobotState each tick
time_scale: 1.0            # simulated seconds per wall second
deadman_timeout: 1.0       # s (wall) without a command or arbiter heartbeat before it stops
map_period: 1.0            # (the arm has no map)
base: [0, 0, 0]            # the shoulder: x y (m) and the direction of q1 = 0 (rad)
links: [0.8, 0.6, 0.25]    # m: upper arm, forearm, hand to the tool point; reach 1.65 m
joint_min: [-2.8, -2.6, -2.6]   # rad
joint_max: [2.8, 2.6, 2.6]      # rad
home: [0.0, 1.8, 1.2]      # rad: folded, the tool near the shoulder
arm:
  max_joint_velocity: 1.2       # rad/s, each joint
  max_joint_acceleration: 3.0   # rad/s^2, each joint (Goto / GoHome trajectories)
  gripper_opening: 0.08         # m, fully open
  grasp_time: 0.5               # s to open or close
  grasp_radius: 0.2             # m: an object this near the tool is grasped
  move_duration: 1.0            # s, Move without a duration
  max_duration: 30              # s, the longest Move
  max_jog_speed: 0.3            # m/s, Move's velocity bound
  progress_period: 0.5          # s between RUNNING statuses
