# Issue 15 section 2's world: six moving obstacles (0.3 m cylinders bouncing at 0.2 m/s), the
# shipped defaults otherwise. Used by scripts/run_moving_obstacles_acceptance.sh.
obstacles:
  count: 6
