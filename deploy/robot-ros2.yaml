# pbi-robot driving a ROS 2 mobile robot (a TurtleBot, a Nav2 / Gazebo simulation, or
# build/bin/pbi-ros2-standin) over ROS 2's own DDS topics, with no ROS installed:
#   pbi-robot --config deploy/robot-ros2.yaml
# publishes geometry_msgs/msg/Twist on <namespace>/cmd_vel (DDS topic rt/<ns>/cmd_vel) and
# reads nav_msgs/msg/Odometry on <namespace>/odom. See services/robot/README.md, "Driving a
# ROS 2 robot". Every key is optional; units SI.
robot_id: tb3              # DDS key of its PBI samples; --robot-id overrides
kind: ros2
log_level: info
control_rate_hz: 50        # control ticks (cmd_vel while moving) per second
time_scale: 1.0            # keep 1: a real robot runs in real time
deadman_timeout: 1.0       # s without a PrimitiveCommand or arbiter heartbeat before it stops
ros2:
  domain_id: -1            # ROS domain; -1: ROS_DOMAIN_ID from the environment, else 0
  namespace: ""            # e.g. /tb3_0 for a namespaced robot (multi-robot Nav2 / Gazebo)
  cmd_vel_topic: cmd_vel   # relative to the namespace; /absolute names ignore it
  odom_topic: odom
  cmd_vel_stamped: false   # true: geometry_msgs/TwistStamped (ros2_control diff drive on Jazzy)
  cmd_vel_frame: base_link # its header.frame_id
  stamp_source: wall       # header.stamp: wall (this host's clock) or odom (the robot's: the
                           # newest odometry stamp + its age), for a base whose clock differs
  odom_frame: odom         # odometry header.frame_id; another is refused (counted, logged)
  base_frame: base_footprint # odometry child_frame_id (TurtleBot3; ros2_control: base_link)
  max_clock_skew: 0.5      # s between odometry stamps and this host's clock before a warning
  cmd_vel_qos: reliable    # reliable (rmw default) meets reliable and best_effort readers
  odom_qos: best_effort    # best_effort (sensor data) meets reliable and best_effort writers
  odom_timeout: 0.5        # s of odometry silence while moving before it halts (FAILED)
  limits:
    max_linear: 0.22       # m/s (TurtleBot3 Burger: 0.22; Waffle: 0.26)
    max_angular: 2.0       # rad/s (Burger: 2.84; Waffle: 1.82)
  goto:
    linear_gain: 1.0       # 1/s, forward speed per metre to go
    heading_gain: 2.5      # 1/s, yaw rate per radian of heading error
    turn_in_place: 0.6     # rad: turn on the spot first when the goal is further off
    goal_tolerance: 0.05   # m
    stall_timeout: 20      # s without getting 1 cm closer before a Goto fails
    workspace: 50          # m, |x| and |y| of Goto points
  move_duration: 1.0       # s, Move / Turn without a duration
  max_duration: 60         # s
  odom_in_world:           # where the robot's odometry origin lies in the PBI world frame
    x: 0
    y: 0
    theta: 0
  # home: [0, 0]           # GoHome target in the world frame; the odometry origin if absent
