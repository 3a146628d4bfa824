# TD3 training of the FH-DRL local-navigation policy, sized for one core of a 2-core CPU.
# Every departure from the paper's table is listed in docs/design/td3.md.
env:
  arena_size: 8.0          # m, walled square room
  min_boxes: 2
  max_boxes: 6
  box_min: 0.3
  box_max: 1.2
  max_walls: 2
  goal_min: 1.0            # m, start-goal distance
  goal_max: 5.0
  goal_tolerance: 0.3      # m
  collision_range: 0.22    # m, T_c (a lidar return closer than this ends the episode)
  action_period: 0.2       # s, one action per 5 Hz scan
  episode_time: 60.0       # s
obstacles:
  count: 6                 # the paper's 6 dynamic obstacles
  size: 0.3
  speed: 0.2
observation:
  sectors: 24              # 360 beams min-pooled to 15 deg sectors
  range_max: 3.5
  goal_distance_max: 5.0
  closing_rate: true       # + 24 per-sector closing rates: a velocity cue for the moving obstacles
  closing_scale: 0.1       # m of approach per 0.2 s action that reads 1
reward:
  kind: progress
  collision_penalty: -60.0
  proximity_range: 0.6
td3:
  actor_hidden: [128, 128]
  critic_hidden: [128, 128]
  actor_lr: 0.0003
  critic_lr: 0.001
  gamma: 0.99
  tau: 0.005
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  batch_size: 128
  buffer_capacity: 200000
noise:
  sigma_start: 0.6
  sigma_min: 0.1
  decay_steps: 150000
training:
  total_steps: 400000
  start_steps: 5000
  updates_per_step: 1
  curriculum_goal_max: 2.5   # m: training goals start close and reach env.goal_max at curriculum_steps
  curriculum_steps: 80000
  eval_every: 15000
  eval_episodes: 50
  checkpoint_every: 15000
  log_every: 2500
  seed: 1
