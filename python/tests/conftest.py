"""Shared fixtures: the shipped maps and the project's build folder (for its apps), when present."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import fhdrl

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def scenario1() -> str:
    return fhdrl.shipped_map("scenario1")


@pytest.fixture(scope="session")
def build_dir() -> Path:
    """The C++ build with the apps (scripts/test.sh passes FHDRL_BUILD_DIR); tests that need an app skip without it."""
    path = Path(os.environ.get("FHDRL_BUILD_DIR", REPO / "build"))
    if not (path / "fhdrl_explore").exists():
        pytest.skip(f"no fhdrl_explore in {path} (set FHDRL_BUILD_DIR)")
    return path


def ascii_grid(rows: list[str], resolution: float = 0.1) -> fhdrl.OccupancyGrid:
    """A grid from text, top row first as on screen: '#' occupied, '.' free, '?' unknown."""
    values = {"#": 100, ".": 0, "?": -1}
    data = np.array([[values[c] for c in row] for row in reversed(rows)], dtype=np.int8)
    return fhdrl.OccupancyGrid(data, resolution, (0.0, 0.0))
