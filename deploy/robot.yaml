# pbi-robot: the simulated Cye (thesis 3.3) in the lab world. Every key is optional
# except world; units SI. `pbi-robot --config deploy/robot.yaml [--robot-id ID]`.
robot_id: cye              # DDS key of its samples; --robot-id overrides
kind: mobile-vacuum        # the executor (robot::executor_kinds())
log_level: info
world: worlds/lab.world    # relative to this file; the hidden world of the simulation
start: [0, 0, 0]           # true pose at start, m m rad (home is 0 0 0)
control_rate_hz: 50        # control ticks per simulated second; RobotState each tick
time_scale: 1.0            # simulated seconds per wall second
deadman_timeout: 1.0       # s (wall) without a PrimitiveCommand or an ArbitrationStatus
                           # heartbeat on pbi/task/status before a moving robot stops
map_period: 1.0            # s (wall) between GridMap samples, at most
drive:
  radius: 0.2              # m, the 10" x 16" body as a disc
  wheel_base: 0.33         # m
  max_speed: 0.5           # m/s
  max_angular_speed: 2.0   # rad/s
  max_acceleration: 1.0    # m/s^2
  max_angular_acceleration: 6.0  # rad/s^2
  max_deceleration: 1.0    # m/s^2, slowing down and a Stop: from 0.5 m/s at rest in 0.5 s, 12.5 cm on
  max_angular_deceleration: 6.0  # rad/s^2
  nozzle_width: 0.40       # m, the vacuum's width; AreaCoverage stripes follow it
  nozzle_depth: 0.06       # m
odometry:
  scale_error_left: 0.001  # encoder distance = true * (1 + this)
  scale_error_right: -0.001
  noise: 0.001             # m per sqrt(m) of wheel travel
  seed: 1
motor:
  idle_current: 0.2        # A
  current_per_speed: 1.5   # A per m/s
  stall_current: 3.0       # A added while blocked
  bump_threshold: 2.0      # A: above it a bump is sensed
dock_capture_radius: 0.5   # m: GoHome docks if the robot is truly this near home
map:
  resolution: 0.05         # m per cell of the robot's own probability grid
  extent: [-2, -4, 8, 4]   # xmin ymin xmax ymax, m; Goto targets must lie inside
planner:
  margin: 0.05             # m added to the radius around obstacles found
  clearance: 0.15          # m of soft cost beyond that
  occupied_threshold: 0.65
executor:
  goal_tolerance: 0.05     # m
  coverage_overlap: 0.1    # fraction of the nozzle width
  max_bumps: 40            # per Goto / GoHome
  stall_timeout: 30        # s without progress before a Goto fails
  move_duration: 1.0       # s, Move / Turn without a duration
  max_duration: 60         # s, the longest Move / Turn
  progress_period: 0.5     # s between RUNNING statuses
