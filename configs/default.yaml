# fhdrl_explore / fhdrl_bench configuration: every key, each at its compiled default (a test checks
# both). Pass a file holding only the keys you change with --config; unknown keys are errors, so
# typos never fall back silently. A nested struct is a nested mapping (td3_controller.collision).
# The robot section is read first and fills what it implies (the radii and limits marked
# "from robot" below); set those by hand only to differ on purpose: validation refuses a part that
# disagrees with the robot or with another part, naming both fields.
sim:
  physics_hz: 100.0            # fixed physics steps per simulated second
  velocity_iterations: 4       # Box2D solver iterations
  position_iterations: 2
  treat_unknown_as_solid: true # unknown cells and the outside of the image block robot and lidar
robot:                         # Turtlebot3 waffle_pi: the one source of the robot's numbers
  length: 0.281                # m
  width: 0.306                 # m
  disc_footprint: false        # collide as the circumscribed disc instead of the box
  mass: 1.8                    # kg, only matters when pushed by obstacles
  footprint_radius: 0.21       # m, the disc planners and controllers keep clear (>= circumscribed 0.208)
  max_v: 0.26                  # m/s
  max_omega: 1.82              # rad/s
  max_accel_v: 2.5             # m/s^2
  max_accel_omega: 3.2         # rad/s^2
lidar:                         # LDS-01
  beams: 360
  range_min: 0.12              # m
  range_max: 3.5               # m
  rate_hz: 5.0
  noise_stddev: 0.0            # m, Gaussian on every hit
  dropout: 0.0                 # probability a beam gives no reading (NaN; the mapper skips it)
  mount_x: 0.0                 # m ahead of the robot centre
  use_broadphase: false        # true: every beam through b2World::RayCast (same ranges, slower)
odometry:                      # drift of the simulated odometry (a random walk); with localization
  enabled: false               # off, the robot's pose estimate is the odometry (--odometry-noise)
  translation_stddev: 0.02     # m per sqrt(m travelled)
  rotation_stddev: 0.02        # rad per sqrt(rad turned)
localization:                  # what AMCL or SLAM leaves: estimate = truth + a bounded, slowly drifting
  error_xy_m: 0.0              # error (Ornstein-Uhlenbeck, stddev half the bound); m, bound on |error| (0: off)
  error_yaw_rad: 0.0           # rad, bound on the yaw error (0: off); --localization-error M,DEG
  correlation_time_s: 20.0     # s; the mapper, planner and controller see the estimate, metrics the truth
obstacles:
  count: 0                     # moving obstacles
  shape: cylinder              # cylinder | box
  size: 0.3                    # m
  speed: 0.2                   # m/s
  motion: bounce               # bounce | patrol
  min_start_distance: 1.0      # m from the robot's start
mapping:
  backend: logodds             # logodds | octomap
  prob_hit: 0.7
  prob_miss: 0.4
  clamp_min: 0.1192
  clamp_max: 0.971
  occupancy_threshold: 0.5
  hit_extension: 0.0001        # m a hit endpoint is pushed along its beam (off the cell boundary)
  range_noise_stddev: 0.0      # m, from lidar.noise_stddev: a hit is marked 2σ beyond its range, free space ends at it
inflation:                     # Nav2 inflation layer
  inscribed_radius: 0.21       # m, from robot.footprint_radius
  inflation_radius: 0.55       # m
  cost_scaling_factor: 3.0     # 1/m
  inflate_unknown: false
frontier:
  min_size_m: 0.75             # frontiers shorter than this are ignored
  goal_search_radius_m: 1.5
  start_search_radius_m: 0.5
  max_wall_contact_fraction: 0.5
  min_passage_m: 0.5           # shorter frontiers are kept when they span a passage this wide (a wall at each end); 0: off
planner:
  cost_weight: 3.0             # A* step cost = length * (1 + w * cost / 252)
  allow_unknown: false
  unknown_cost: 252.0
  turn_clearance_m: 0.26       # m from lethal cells within which the box cannot turn in place (corner 0.208 + margin 0.02 + ~half a cell)
  turn_band_weight: 3.0        # extra step cost per metre in that band: paths keep out of it where the space allows (0: off)
heuristic:
  selector: fh                 # fh | fh-as-coded | nf | cfe | gdae | explore-lite | fh-path | gain | tour
  alpha: 1.6                   # D: where the slope begins (m)
  beta: 4.9                    # D: its steepness (m)
  gamma: 0.4                   # h = gamma*D + (1-gamma)*O
  cfe_lambda: 0.5              # CFE: path-cost decay (1/m)
  cfe_sensor_range_m: 3.5
  gdae_l1_m: 5.0
  gdae_l2_m: 10.0
  gdae_kernel_cells: 14
  explore_lite_potential_scale: 3.0      # explore_lite: cost = 3.0 * distance * res - 1.0 * cells * res
  explore_lite_gain_scale: 1.0
  explore_lite_min_frontier_size_m: 0.75
  gain_range_m: 3.5            # gain, tour: unknown area the lidar would see from a viewpoint
  gain_rays: 360
  gain_lambda: 0.25            # utility = gain * exp(-lambda * path distance), 1/m
  tour_min_gain_m2: 0.0        # tour: viewpoints seeing less wait until nothing else is left (0: none waits)
  tour_turn_cost_m_per_rad: 0.14  # metres one radian of turning from the heading costs
  tour_exact_max: 12           # viewpoints solved exactly (Held-Karp); beyond: 2-opt + Or-opt
  tour_max_viewpoints: 24      # the nearest this many (by path) make up the tour
  tour_distance_reuse: 50      # selections a viewpoint-to-viewpoint distance is reused
  tour_neighbours: 8           # exact distances to each viewpoint's nearest; others via the robot
controller:                    # Regulated Pure Pursuit (Nav2's parameter names)
  max_linear_vel: 0.26         # m/s, from robot.max_v
  max_angular_vel: 1.82        # rad/s, from robot.max_omega
  max_linear_accel: 2.5        # m/s^2, from robot.max_accel_v
  max_angular_accel: 3.2       # rad/s^2, from robot.max_accel_omega
  use_velocity_scaled_lookahead: true
  lookahead_dist: 0.6          # m, when the look-ahead is not velocity-scaled
  lookahead_time: 1.5          # s
  min_lookahead_dist: 0.3      # m
  max_lookahead_dist: 0.9      # m
  use_rotate_to_heading: true
  rotate_to_heading_min_angle: 0.785  # rad
  rotate_to_heading_angular_vel: 1.8  # rad/s
  regulated_linear_scaling_min_radius: 0.9  # m: slow down on arcs tighter than this
  regulated_linear_scaling_min_speed: 0.05  # m/s
  use_cost_regulated_linear_velocity_scaling: true
  inscribed_radius: 0.21       # m, must equal inflation.inscribed_radius
  inflation_cost_scaling_factor: 3.0  # 1/m, must equal inflation.cost_scaling_factor
  cost_scaling_dist: 0.6       # m: slow down when an obstacle is closer than this
  cost_scaling_gain: 1.0
  approach_velocity_scaling_dist: 0.6  # m of remaining path where the approach slow-down starts
  min_approach_linear_velocity: 0.05   # m/s
  goal_tolerance: 0.25         # m
  max_allowed_time_to_collision: 1.0   # s of forward simulation
  collision:
    robot_radius: 0.21         # m, from robot.footprint_radius
    unknown_is_obstacle: false
    contact_margin: 0.02       # m the robot's box (robot.length x width) keeps from lethal cells: Box2D's two 1 cm skins
  scan_stop_distance: 0.1      # m beyond the footprint: lidar emergency stop
td3_controller:                # --controller td3 (observation layout: from the weights file)
  goal_mode: carrot            # carrot (a point along the A* path) | frontier (the goal itself, the paper)
  lookahead: 1.2               # m along the path, carrot mode
  visible_carrot: true         # pull the carrot back until the robot can see it on the costmap
  min_lookahead: 0.5           # m
  goal_tolerance: 0.25         # m, must equal controller.goal_tolerance
  rotate_to_heading_angle: 0.9 # rad: turn in place beyond this goal bearing (0: never)
  rotate_to_heading_omega: 1.5 # rad/s
  action_period: 0.2           # s: one action per 5 Hz scan, as in training
  safety_filter: true          # veto commands whose arc enters the inscribed band
  safety_horizon_s: 0.6        # s of the arc checked
  safety_distance: 0.25        # m of the arc checked at most
  handover_after_s: 1.0        # s of refusals in a row, then the classical controller drives (0: never)
  handover_distance: 1.0       # m it drives before the policy resumes
  collision:
    robot_radius: 0.22         # m, robot.footprint_radius + 1 cm (see docs/design/td3.md)
    unknown_is_obstacle: false
    contact_margin: 0.02       # m, as controller.collision.contact_margin
  dynamic_shield:              # track moving obstacles in the lidar; dodge a predicted contact
    enabled: true
    horizon_s: 2.0             # s a command is held in the prediction
    time_step: 0.1             # s between predicted poses
    robot_radius: 0.21         # m, from robot.footprint_radius
    margin: 0.05               # m beyond robot + obstacle radius that counts as contact
    static_margin: 0.01        # m beyond the robot radius for any other lidar return
    static_range: 1.5          # m: other returns farther than this are ignored
    speed_steps: 4             # forward speeds in the command grid
    reverse_steps: 2           # reverse speeds the shield may pick, down to -max_reverse_v (0: forward only, as the policy)
    max_reverse_v: 0.26        # m/s the shield may back the robot at, though the policy never reverses (0: forward only)
    omega_steps: 4             # turn rates: 2 * omega_steps + 1 values
    tracker:
      segment_gap: 0.15        # m between returns of one segment
      max_blob_width: 0.5      # m: wider lidar segments are walls, not moving obstacles
      min_blob_beams: 2
      occlusion_step: 0.1      # m
      gate: 0.3                # m between a prediction and a blob it may take
      max_speed: 0.8           # m/s
      velocity_window: 5       # scans in the least-squares velocity
      min_speed: 0.06          # m/s: slower tracks count as static
      min_age: 3               # scans before a velocity is trusted
      max_missed: 2            # scans a track survives unseen
      free_space_scans: 8      # scans searched for a beam through the track (0: off)
      free_margin: 0.15        # m
      min_radius: 0.1          # m
moved_obstacles:               # take back the marks moving obstacles leave where no later beam passes
  enabled: true
  forget_after_s: 1.0          # s a moving track's mark goes without a hit before it is set back (free or unknown)
  recent_s: 30.0               # s: cells occupied this recently may be something moving ("blocked by something moving?")
  tracker:                     # the lidar blob tracker that tells what moves (as td3_controller.dynamic_shield.tracker)
    segment_gap: 0.15
    max_blob_width: 0.5
    min_blob_beams: 2
    occlusion_step: 0.1
    gate: 0.3
    max_speed: 0.8
    velocity_window: 5
    min_speed: 0.06
    min_age: 3
    max_missed: 2
    free_space_scans: 8
    free_margin: 0.15
    min_radius: 0.1
dynamic_shield:                # on every command the loop sends (classical controller, recoveries, waiting); td3 has its own
  enabled: true
  horizon_s: 2.0             # s a command is held in the prediction
  time_step: 0.1             # s between predicted poses
  robot_radius: 0.21         # m, from robot.footprint_radius
  margin: 0.05               # m beyond robot + obstacle radius that counts as contact
  static_margin: 0.01        # m beyond the robot radius for any other lidar return
  static_range: 1.5          # m: other returns farther than this are ignored
  speed_steps: 4             # forward speeds in the command grid
  reverse_steps: 2           # reverse speeds the shield may pick, down to -controller.max_linear_vel
  max_reverse_v: 0.0         # m/s beyond that limit (0: controller.max_linear_vel alone)
  omega_steps: 4             # turn rates: 2 * omega_steps + 1 values
  tracker:
    segment_gap: 0.15
    max_blob_width: 0.5
    min_blob_beams: 2
    occlusion_step: 0.1
    gate: 0.3
    max_speed: 0.8
    velocity_window: 5
    min_speed: 0.06
    min_age: 3
    max_missed: 2
    free_space_scans: 8
    free_margin: 0.15
    min_radius: 0.1
loop:
  control_hz: 20.0
  map_update_period_s: 0.5
  reselect_period_s: 2.0
  hysteresis: 0.15
  hysteresis_abs: 0.02
  min_goal_time_s: 3.0
  preemption_tabu_s: .inf      # a goal left for a better one never preempts again
  goal_match_radius_m: 1.0
  goal_moved_m: 0.3            # replan when the goal point moves more than this
  replan_period_s: 5.0
  blacklist_radius_m: 0.6
  progress_distance_m: 0.1     # m the remaining path must shrink to count as progress
  progress_timeout_s: 10.0
  max_recoveries: 2
  max_strikes: 2               # give-ups per goal; earlier ones are retried before the run ends
  termination_confirm_s: 3.0
  time_limit_s: 0.0            # s; 0: from the map, max(10800, time_limit_per_m2_s x explorable m²)
  time_limit_per_m2_s: 20.0    # s per explorable m² of that default
  completion_min_rate: 95.0    # % of the explorable area known free for "completed" (ground-truth check)
  return_to_start: false       # drive back to the start pose after exploring (--return-home)
  stopping_guard: true         # brake where a command's stop (accel-limited coast) would touch a lethal cell
  escape: true                 # when back-up and spin leave the robot where it was: short moves, planned on the costmap, further along the path
  escape_repeated_stall: true  # a recovery that begins where the last one began goes straight to the escape
  retrace: true                # where the escape finds no way: back along the robot's own track, up to 1 m
  make_room: true              # where something moves: standing with a tracked blob against it, drive straight away
  make_room_gap_m: 0.08        # m between the blob and the robot's disc (dynamic_shield.robot_radius) that is enough room
  make_room_speed: 0.12        # m/s of that move
  moving_obstacle_delay_s: 10.0  # s before a goal blocked by something moving is a candidate again (delayed, not struck)
  moving_obstacle_patience_s: 300.0  # s a run of delays of one goal may last; later give-ups are struck (not while a track seen moving blocks it)
  moving_obstacle_wait_s: 30.0 # s the run waits before ending while only marks of something moving block a frontier
  timeline_period_s: 1.0       # s between timeline rows
  trajectory_spacing_m: 0.05   # m between trajectory points
