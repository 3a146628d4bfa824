# fhdrl_explore / fhdrl_bench configuration: every key with its default. Pass a file holding only
# the keys you change with --config; unknown keys are errors, so typos never fall back silently.
sim:
  physics_hz: 100.0            # fixed physics steps per simulated second
  velocity_iterations: 4       # Box2D solver iterations
  position_iterations: 2
  treat_unknown_as_solid: true # unknown cells and the outside of the image block robot and lidar
robot:                         # Turtlebot3 waffle_pi
  length: 0.281                # m
  width: 0.306                 # m
  disc_footprint: false        # collide as the circumscribed disc instead of the box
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
  dropout: 0.0                 # probability a beam reads no return
  use_broadphase: false        # true: every beam through b2World::RayCast (same ranges, slower)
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
inflation:                     # Nav2 inflation layer
  inscribed_radius: 0.21       # m (the footprint's circumscribed disc: conservative)
  inflation_radius: 0.55       # m
  cost_scaling_factor: 3.0     # 1/m
  inflate_unknown: false
frontier:
  min_size_m: 0.75             # frontiers shorter than this are ignored
  goal_search_radius_m: 1.5
  start_search_radius_m: 0.5
  max_wall_contact_fraction: 0.5
heuristic:
  selector: fh                 # fh | fh-as-coded | nf | cfe | gdae
  alpha: 1.6                   # D: where the slope begins (m)
  beta: 4.9                    # D: its steepness (m)
  gamma: 0.4                   # h = gamma*D + (1-gamma)*O
  cfe_lambda: 0.5              # CFE: path-cost decay (1/m)
  cfe_sensor_range_m: 3.5
  gdae_l1_m: 5.0
  gdae_l2_m: 10.0
  gdae_kernel_cells: 14
planner:
  cost_weight: 3.0             # A* step cost = length * (1 + w * cost / 252)
  allow_unknown: false
  unknown_cost: 252.0
controller:                    # Regulated Pure Pursuit
  max_linear_vel: 0.26
  max_angular_vel: 1.82
  lookahead_time: 1.5
  min_lookahead_dist: 0.3
  max_lookahead_dist: 0.9
  goal_tolerance: 0.25
  rotate_to_heading_min_angle: 0.785
td3_controller:                # --controller td3 (observation layout: from the weights file)
  goal_mode: carrot            # carrot (a point along the A* path) | frontier (the goal itself, the paper)
  lookahead: 1.2               # m along the path, carrot mode
  visible_carrot: true         # pull the carrot back until the robot can see it on the costmap
  min_lookahead: 0.5           # m
  rotate_to_heading_angle: 0.9 # rad: turn in place beyond this goal bearing (0: never)
  rotate_to_heading_omega: 1.5 # rad/s
  safety_filter: true          # veto commands whose arc enters the inscribed band
  safety_horizon_s: 0.6        # s of the arc checked
  safety_distance: 0.25        # m of the arc checked at most
  safety_radius: 0.22          # m, the disc checked against the costmap (circumscribed 0.21 + 1 cm)
  dynamic_shield: true         # track moving obstacles in the lidar; dodge a predicted contact
  shield_horizon_s: 2.0        # s a command is held in the prediction
  shield_margin: 0.05          # m beyond robot + obstacle radius that counts as contact
  shield_reverse_steps: 0      # reverse speeds the shield may pick (0: forward only, as the policy)
  tracker_max_blob_width: 0.5  # m: wider lidar segments are walls, not moving obstacles
  tracker_min_speed: 0.06      # m/s: slower tracks count as static
loop:
  control_hz: 20.0
  map_update_period_s: 0.5
  reselect_period_s: 2.0
  hysteresis: 0.15
  hysteresis_abs: 0.02
  min_goal_time_s: 3.0
  preemption_tabu_s: .inf      # a goal left for a better one never preempts again
  goal_match_radius_m: 1.0
  replan_period_s: 5.0
  blacklist_radius_m: 0.6
  progress_timeout_s: 10.0
  max_recoveries: 2
  max_strikes: 2               # give-ups per goal; earlier ones are retried before the run ends
  termination_confirm_s: 3.0
  time_limit_s: 10800.0
