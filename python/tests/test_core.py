"""Maps, grids as numpy views, errors as typed exceptions."""
from __future__ import annotations

import numpy as np
import pytest

import fhdrl
from conftest import ascii_grid


def test_shipped_map_loads_with_its_yaml_fields(scenario1):
    m = fhdrl.load_map(scenario1)
    assert m.metadata.resolution == pytest.approx(0.05)
    assert m.metadata.origin == (0.0, 0.0, 0.0)
    grid = m.grid
    assert grid.data.shape == (grid.height, grid.width)
    assert grid.data.dtype == np.int8
    free, occupied, unknown = grid.counts()
    assert free + occupied + unknown == grid.width * grid.height
    assert (grid.data == 0).sum() == free and (grid.data == 100).sum() == occupied


def test_grid_data_is_a_view_without_a_copy():
    grid = ascii_grid(["....", "...."])
    view = grid.data
    view[1, 2] = 100  # row 1 = the top row of the picture, cell (2, 1)
    assert grid.counts() == (7, 1, 0)
    assert grid.data[1, 2] == 100
    assert np.shares_memory(view, grid.data)


def test_row_zero_is_the_bottom_row_at_the_origin():
    grid = ascii_grid(["#...", "...."], resolution=0.5)
    assert grid.data[1, 0] == 100 and grid.data[0, 0] == 0
    assert grid.geometry.cell_of(0.2, 0.7) == (0, 1)
    assert grid.geometry.center(0, 1) == pytest.approx((0.25, 0.75))


def test_save_map_round_trip(tmp_path):
    grid = ascii_grid(["#.?.", "..##"])
    path = tmp_path / "room.yaml"
    fhdrl.save_map(grid, str(path))
    back = fhdrl.load_map(str(path)).grid
    assert np.array_equal(back.data, grid.data)
    assert back.resolution == pytest.approx(0.1)


def test_costmap_is_a_uint8_view_with_nav2_values():
    grid = ascii_grid(["..........", "....#.....", ".........."])
    costmap = fhdrl.inflate(grid)
    assert costmap.data.dtype == np.uint8 and costmap.data.shape == (3, 10)
    assert costmap.data[1, 4] == 254  # the obstacle is lethal
    assert costmap.data[1, 5] == 253  # 0.1 m from it: within the 0.21 m inscribed radius


def test_missing_map_is_a_file_error_naming_it(tmp_path):
    path = str(tmp_path / "nope.yaml")
    with pytest.raises(fhdrl.FileError, match="nope.yaml"):
        fhdrl.load_map(path)


def test_malformed_map_is_a_format_error_naming_the_field(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("image: x.pgm\nresolution: -1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n")
    with pytest.raises(fhdrl.FormatError, match="resolution"):
        fhdrl.load_map(str(path))
    assert issubclass(fhdrl.FormatError, fhdrl.FileError) and issubclass(fhdrl.FileError, fhdrl.Error)


def test_bad_override_is_a_format_error_naming_the_key():
    with pytest.raises(fhdrl.FormatError, match="overrides.*tim_limit_s"):
        fhdrl.exploration_config(overrides={"loop.tim_limit_s": 5})
    with pytest.raises(fhdrl.Error):
        fhdrl.exploration_config(overrides={"loop.control_hz": -1.0})


def test_config_round_trips_through_yaml_text():
    config = fhdrl.exploration_config(overrides={"heuristic.selector": "tour", "loop.time_limit_s": 123.25})
    assert config.selector == "tour" and config.time_limit_s == 123.25
    back = fhdrl.ExplorationConfig.load(None, fhdrl.config_to_yaml(config))
    assert back.fields() == config.fields()


def test_unknown_selector_is_a_parameter_error_listing_the_names():
    with pytest.raises(fhdrl.ParameterError, match="nf"):
        fhdrl.select(ascii_grid(["...."]), (0.1, 0.05, 0.0), selector="nearest")


def test_error_messages_are_the_apps_own(build_dir, tmp_path):
    import subprocess

    missing = str(tmp_path / "missing.yaml")
    with pytest.raises(fhdrl.FileError) as error:
        fhdrl.load_map(missing)
    app = subprocess.run([str(build_dir / "fhdrl_explore"), "--map", missing], capture_output=True, text=True)
    assert app.returncode == 1
    assert f"error: {error.value}" in app.stderr


def test_corrupt_weights_are_a_format_error_naming_the_file(tmp_path):
    path = tmp_path / "actor.safetensors"
    path.write_bytes(b"\x10\x00\x00\x00\x00\x00\x00\x00{not json}      ")
    with pytest.raises(fhdrl.FormatError, match="actor.safetensors"):
        fhdrl.load_weights(str(path))
