"""Frontier detection and every selector from Python, on a map drawn by hand."""
from __future__ import annotations

import pytest

import fhdrl
from conftest import ascii_grid

# A 4 x 2 m room at 0.1 m/cell: walls top and bottom, unknown beyond the open left (x = 0) and
# right (x >= 3.1 m) sides. Each side is a frontier of 18 cells (1.8 m).
ROWS = ["#" * 40] + ["?" + "." * 30 + "?" * 9 for _ in range(18)] + ["#" * 40]
ROBOT = (0.85, 1.0, 0.0)  # 0.75 m from the left frontier's cells, 2.2 m from the right one's


def _left_right(result):
    frontiers = result.frontiers
    assert len(frontiers) == 2
    left = min(range(2), key=lambda i: frontiers[i].centroid[0])
    return left, 1 - left


def test_frontiers_are_the_two_open_sides():
    result = fhdrl.select(ascii_grid(ROWS), ROBOT, selector="nf")
    left, right = _left_right(result)
    assert result.frontiers[left].centroid[0] == pytest.approx(0.15)   # the free cells at x = 1
    assert result.frontiers[right].centroid[0] == pytest.approx(3.05)  # the free cells at x = 30
    for f in result.frontiers:
        assert f.size == 18 and f.length_m == pytest.approx(1.8)
        assert f.reachable and f.cells.shape == (18, 2)


def test_nearest_frontier_by_path_is_the_left_side():
    result = fhdrl.select(ascii_grid(ROWS), ROBOT, selector="nf")
    left, right = _left_right(result)
    assert result.chosen == left
    # nf's h is the path distance to the goal point, which lies within 1.5 m of the frontier.
    assert result.scores[left].h == pytest.approx(result.frontiers[left].path_distance_m)
    assert result.scores[left].h < result.scores[right].h


def test_tour_visits_the_near_side_first():
    result = fhdrl.select(ascii_grid(ROWS), ROBOT, selector="tour")
    left, right = _left_right(result)
    assert result.scores[left].tour_rank == 0 and result.scores[right].tour_rank == 1
    assert result.chosen == left
    assert result.scores[left].gain_m2 > 0


@pytest.mark.parametrize("name", fhdrl.selector_names())
def test_every_selector_chooses_a_reachable_frontier(name):
    result = fhdrl.select(ascii_grid(ROWS), ROBOT, selector=name)
    assert result.chosen in (0, 1)
    assert result.scores[result.chosen].reachable


def test_selector_object_keeps_its_caches_between_calls():
    selector = fhdrl.Selector("gain", fhdrl.exploration_config())
    a = selector.select(ascii_grid(ROWS), ROBOT)
    b = selector.select(ascii_grid(ROWS), ROBOT)
    assert [s.h for s in a.scores] == [s.h for s in b.scores]


def _cells(frontiers):
    return [f.cells.tolist() for f in frontiers]


def test_incremental_frontiers_follow_changes_like_a_full_detection():
    grid = ascii_grid(ROWS)
    incremental = fhdrl.IncrementalFrontierDetector(fhdrl.exploration_config())
    incremental.update(grid, (0, 0, 0, 0))  # the first update detects everything
    assert len(incremental) == 2
    assert _cells(incremental.frontiers()) == _cells(fhdrl.select(grid, ROBOT, selector="nf").frontiers)
    # Reveal the unknown band on the right (columns 31-39) as free space closed by a wall at x = 39:
    # the right frontier disappears, the left one stays.
    data = grid.data
    data[1:19, 31:39] = 0
    data[1:19, 39] = 100
    incremental.update(grid, (31, 1, 40, 19))
    assert len(incremental) == 1
    assert _cells(incremental.frontiers()) == _cells(fhdrl.select(grid, ROBOT, selector="nf").frontiers)
    assert incremental.frontiers()[0].centroid[0] == pytest.approx(0.15)
