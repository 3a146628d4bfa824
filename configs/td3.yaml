# TD3 training of the FH-DRL local-navigation policy, sized for one core of a 2-core CPU.
# Every departure from the paper's table is listed in docs/design/td3.md.
# Every key of the loader is stated with the value the run uses. Lines marked "override" depart
# from the compiled defaults (Td3TrainingConfig{}); every other line is the compiled default.
# tests/learning/td3_training_config_test.cpp checks both, key by key.
env:
  arena_size: 8.0          # m, walled square room
  resolution: 0.05         # m per cell
  min_boxes: 2
  max_boxes: 6
  box_min: 0.3             # m, box side
  box_max: 1.2
  max_walls: 2
  wall_min: 1.0            # m, interior wall length
  wall_max: 3.0
  maps: []                 # map_server YAMLs used instead of a random arena with map_probability
  map_probability: 0.0
  goal_min: 1.0            # m, start-goal distance
  goal_max: 5.0
  goal_tolerance: 0.3      # m
  collision_range: 0.22    # m, T_c (a lidar return closer than this ends the episode)
  start_clearance: 0.15    # m beyond the circumscribed radius for starts and goals
  action_period: 0.2       # s, one action per 5 Hz scan
  episode_time: 60.0       # s
sim:
  physics_hz: 100.0
  velocity_iterations: 4
  position_iterations: 2
  treat_unknown_as_solid: true
robot:                     # Turtlebot3 waffle_pi
  length: 0.281            # m
  width: 0.306             # m
  disc_footprint: false
  mass: 1.8                # kg
  footprint_radius: 0.21   # m
  max_v: 0.26              # m/s
  max_omega: 1.82          # rad/s
  max_accel_v: 2.5         # m/s^2
  max_accel_omega: 3.2     # rad/s^2
lidar:                     # LDS-01
  beams: 360
  range_min: 0.12          # m
  range_max: 3.5           # m
  rate_hz: 5.0
  noise_stddev: 0.0        # m (fhdrl_train --lidar-noise)
  dropout: 0.0             # probability (fhdrl_train --lidar-dropout)
  mount_x: 0.0             # m
  use_broadphase: false
obstacles:
  count: 6                 # the paper's 6 dynamic obstacles
  shape: cylinder
  size: 0.3
  speed: 0.2
  motion: bounce
  min_start_distance: 1.0  # m
odometry:
  enabled: false
  translation_stddev: 0.02
  rotation_stddev: 0.02
observation:
  sectors: 24              # 360 beams min-pooled to 15 deg sectors
  range_max: 3.5
  goal_distance_max: 5.0
  max_v: 0.26
  max_omega: 1.82
  max_reverse_v: 0.0
  closing_rate: false
  closing_scale: 0.1
reward:
  kind: progress
  paper_scale: 0.02
  paper_denominator_min: 0.1
  progress_gain: 10.0
  turn_cost: 0.1
  time_cost: 0.05
  proximity_range: 0.5
  proximity_cost: 1.0
  approach_cost: 0.0
  approach_range: 1.0
  approach_speed: 0.5
  goal_reward: 20.0
  collision_penalty: -30.0
  drl_goal_reward: 100.0
  drl_collision_penalty: -100.0
td3:
  act_dim: 2
  actor_hidden: [128, 128]   # override (default 6 x 256)
  critic_hidden: [128, 128]  # override (default 3 x 256)
  actor_lr: 0.0003
  critic_lr: 0.001
  gamma: 0.99
  tau: 0.005                 # override (default 0.003)
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  batch_size: 128            # override (default 256)
  buffer_capacity: 200000
noise:
  sigma_start: 0.6           # override (default 1.0)
  sigma_min: 0.1
  decay_steps: 120000        # override (default 500000)
training:
  total_steps: 300000        # override (default 200000)
  start_steps: 5000
  updates_per_step: 1
  curriculum_goal_max: 2.5   # m: training goals start close and reach env.goal_max at curriculum_steps
  curriculum_steps: 80000    # override (default 0: no curriculum)
  eval_every: 15000          # override (default 25000)
  eval_episodes: 50          # override (default 30)
  eval_dynamic_obstacles: -1
  shield: false
  checkpoint_every: 15000    # override (default 25000)
  log_every: 2500            # override (default 2000)
  seed: 1
