"""The simulator and whole exploration trials from Python."""
from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import fhdrl


def test_simulation_steps_and_scans(scenario1):
    grid = fhdrl.load_map(scenario1).grid
    config = fhdrl.exploration_config()
    start = fhdrl.default_start_pose(grid, config, 1)
    sim = fhdrl.Simulation(grid, config, start, 1)
    scan = sim.scan
    assert scan.dtype == np.float32 and scan.shape == (360,)
    assert np.isfinite(scan).any()
    sim.step_for(0.2, 0.0, 1.0)
    assert sim.time == pytest.approx(1.0)
    # 0.2 m/s for 1 s with a 2.5 m/s^2 ramp: just under 0.2 m forward.
    assert 0.15 < sim.distance_travelled <= 0.2 + 1e-9


def test_start_in_a_wall_is_a_parameter_error(scenario1):
    grid = fhdrl.load_map(scenario1).grid
    with pytest.raises(fhdrl.ParameterError):
        fhdrl.Simulation(grid, fhdrl.exploration_config(), fhdrl.Pose2(0.0, 0.0, 0.0), 1)


def test_trial_is_deterministic_and_matches_the_ticked_run(scenario1):
    a = fhdrl.run_trial(scenario1, selector="nf", seed=2)
    grid = fhdrl.load_map(scenario1).grid
    config = fhdrl.exploration_config(overrides={"heuristic.selector": "nf"})
    b = fhdrl.ExplorationTrial(grid, config, None, 2)
    ticks = 0
    while b.tick():
        ticks += 1
        assert b.explored.data.shape == (grid.height, grid.width)
    assert a.result.completed and b.result.completed
    assert a.result.exploration_rate >= 95.0
    assert (a.result.time_s, a.result.distance_m, a.result.goals) == (b.result.time_s, b.result.distance_m, b.result.goals)
    assert np.array_equal(a.explored.data, b.explored.data)
    assert ticks == round(b.result.time_s * 20) - 1


def test_trial_equals_fhdrl_explore(scenario1, build_dir, tmp_path):
    trial = fhdrl.run_trial(scenario1, selector="nf", seed=3)
    out = tmp_path / "explore"
    subprocess.run([str(build_dir / "fhdrl_explore"), "--map", scenario1, "--selector", "nf", "--seed", "3",
                    "--out", str(out)], check=True, capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["completed"] == trial.result.completed
    assert summary["time_s"] == pytest.approx(trial.result.time_s, abs=1e-6)
    assert summary["distance_m"] == pytest.approx(trial.result.distance_m, abs=1e-3)


def test_why_it_ended_and_the_return_home(scenario1):
    config = fhdrl.exploration_config(overrides={"heuristic.selector": "nf", "loop.return_to_start": True})
    grid = fhdrl.load_map(scenario1).grid
    start = fhdrl.default_start_pose(grid, config, 1)
    trial = fhdrl.ExplorationTrial(grid, config, start, 1)
    trial.run()
    r = trial.result
    assert r.completed and r.end_reason in ("no_frontiers", "unreachable_frontiers")
    assert "completed" in r.end_explanation
    fates = {fate for (_x, _y, _length, _cells, fate) in r.remaining_frontiers}
    assert fates <= {"no_path", "blocked_by_moving_obstacle", "below_minimum_size", "wall_interior"}
    # The missed patches are what the rate misses, largest first.
    missed_m2 = sum(area for (_x, _y, _cells, _occupied, area) in r.missed_patches)
    assert missed_m2 == pytest.approx((100.0 - r.exploration_rate) / 100.0 * r.explorable_area_m2, abs=1e-6)
    sizes = [cells for (_x, _y, cells, occupied, _area) in r.missed_patches if 0 <= occupied <= cells]
    assert len(sizes) == len(r.missed_patches) and sizes == sorted(sizes, reverse=True)
    attempted, reached, time_s, distance_m = r.return_home
    assert attempted and reached and time_s > 0.0 and distance_m > 0.0
    assert np.hypot(trial.pose.x - start.x, trial.pose.y - start.y) < 0.3
    assert trial.time == pytest.approx(r.time_s + time_s)
