"""Ordinal scales, override files, --set overrides and unit conversions."""

from __future__ import annotations

from pathlib import Path

import pytest

from routetools.api import sample_path
from routetools.errors import SceneError, ValidationError
from routetools.scene import (
    DISTANCE_CATEGORIES,
    SceneConfig,
    cells_to_metres,
    config_to_dict,
    config_with_overrides,
    default_scene_config,
    load_scene_config,
    metres_to_cells,
    parse_set_options,
    seconds_to_ticks,
    ticks_to_seconds,
)

SAMPLE = sample_path()


@pytest.mark.parametrize(
    ("dir_deg", "expected"),
    [
        (0.0, "ahead"),
        (10.0, "ahead"),
        (-10.0, "ahead"),
        (10.5, "slightly right"),
        (-30.0, "slightly left"),
        (30.01, "right"),
        (-60.0, "left"),
        (61.0, "far right"),
        (-135.0, "far left"),
        (135.5, "behind"),
        (-179.0, "behind"),
        (190.0, "behind"),  # wraps to -170
        (370.0, "ahead"),  # wraps to 10
    ],
)
def test_direction_categories_of_the_defaults(dir_deg: float, expected: str) -> None:
    # Defaults: ahead <= 10 < slightly <= 30 < side <= 60 < far <= 135 < behind.
    assert default_scene_config().direction_category(dir_deg) == expected


@pytest.mark.parametrize(
    ("dist", "expected"),
    [
        (0.0, "very close"),
        (8.0, "very close"),
        (8.001, "close"),
        (20.0, "close"),
        (20.5, "medium"),
        (40.0, "medium"),
        (40.1, "far"),
        (1e6, "far"),
    ],
)
def test_distance_categories_of_the_defaults(dist: float, expected: str) -> None:
    # Defaults: very close <= Delta = 8 < close <= 20 < medium <= 40 < far.
    config = default_scene_config()
    assert config.delta_cells == 8.0
    assert config.distance_category(dist) == expected
    assert DISTANCE_CATEGORIES[config.distance_index(dist)] == expected


def test_delta_is_the_upper_bound_of_very_close() -> None:
    config = SceneConfig(delta_cells=3.0)
    assert config.distance_category(3.0) == "very close"
    assert config.distance_category(3.01) == "close"


def test_overrides_parse_strings_and_keep_the_rest() -> None:
    base = default_scene_config()
    changed = config_with_overrides(base, {"delta_cells": "5.5", "min_segment_ticks": "20"})
    assert changed.delta_cells == 5.5
    assert changed.min_segment_ticks == 20
    assert isinstance(changed.min_segment_ticks, int)
    assert changed.close_max_cells == base.close_max_cells
    assert base.delta_cells == 8.0  # the input is not modified


def test_unknown_key_lists_the_valid_keys() -> None:
    with pytest.raises(ValidationError) as info:
        config_with_overrides(default_scene_config(), {"delta": "3"})
    message = str(info.value)
    assert "delta: unknown setting" in message
    assert "delta_cells" in message and "compass_tolerance_deg" in message


@pytest.mark.parametrize(
    ("overrides", "expected"),
    [
        ({"delta_cells": "abc"}, r"delta_cells: expected a number, got 'abc'"),
        ({"delta_cells": "25"}, r"close_max_cells: expected more than delta_cells"),
        ({"delta_cells": "-1"}, r"delta_cells: expected a number > 0"),
        ({"slight_max_deg": "5"}, r"slight_max_deg: expected more than ahead_max_deg"),
        ({"far_side_max_deg": "200"}, r"far_side_max_deg: expected a number < 180"),
        ({"match_threshold": "1.5"}, r"match_threshold: expected a number in \[0, 1\]"),
        ({"min_segment_ticks": "2.5"}, r"min_segment_ticks: expected an integer"),
        ({"min_segment_ticks": "0"}, r"min_segment_ticks: expected an integer >= 1"),
        ({"compass_tolerance_deg": "nan"}, r"compass_tolerance_deg: expected a finite number"),
        ({"delta_cells": True}, r"delta_cells: expected a number, got True"),
        ({"passed_cone_deg": "200"}, r"passed_cone_deg: expected a number in \[0, 180\]"),
        ({"track_gate_deg": "-1"}, r"track_gate_deg: expected a number in \[0, 180\]"),
        ({"pass_margin_deg": "61"}, r"pass_margin_deg: expected a number in \[0, fov_deg / 2\]"),
        ({"lost_sight_ticks": "-1"}, r"lost_sight_ticks: expected an integer >= 0"),
    ],
)
def test_bad_values(overrides: dict, expected: str) -> None:
    with pytest.raises(ValidationError, match=expected):
        config_with_overrides(default_scene_config(), overrides)


def test_direct_construction_is_validated() -> None:
    with pytest.raises(ValidationError, match="scene configuration"):
        SceneConfig(close_max_cells=1.0)


def test_toml_file(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text("delta_cells = 4\ncompass_tolerance_deg = 45.0\n")
    config = load_scene_config(path)
    assert config.delta_cells == 4.0
    assert config.compass_tolerance_deg == 45.0
    assert config.match_threshold == default_scene_config().match_threshold


def test_toml_scene_table_and_yaml(tmp_path: Path) -> None:
    toml = tmp_path / "s.toml"
    toml.write_text("[scene]\ndelta_cells = 4\n")
    assert load_scene_config(toml).delta_cells == 4.0
    yaml_path = tmp_path / "s.yaml"
    yaml_path.write_text("delta_cells: 6\nmin_segment_ticks: 3\n")
    config = load_scene_config(yaml_path)
    assert (config.delta_cells, config.min_segment_ticks) == (6.0, 3)
    empty = tmp_path / "e.yml"
    empty.write_text("")
    assert load_scene_config(empty) == default_scene_config()


def test_file_errors_name_the_file(tmp_path: Path) -> None:
    bad_key = tmp_path / "k.toml"
    bad_key.write_text("delta_cels = 4\nfoo = 1\n")
    with pytest.raises(ValidationError, match=r"k.toml is not valid \(2 problems\)"):
        load_scene_config(bad_key)
    bad_toml = tmp_path / "t.toml"
    bad_toml.write_text("delta_cells = = 4\n")
    with pytest.raises(SceneError, match=r"t.toml is not valid TOML"):
        load_scene_config(bad_toml)
    bad_yaml = tmp_path / "y.yaml"
    bad_yaml.write_text("delta_cells: [1,\n")
    with pytest.raises(SceneError, match=r"y.yaml is not valid YAML"):
        load_scene_config(bad_yaml)
    not_mapping = tmp_path / "l.yaml"
    not_mapping.write_text("- 1\n")
    with pytest.raises(ValidationError, match="expected a mapping"):
        load_scene_config(not_mapping)
    with pytest.raises(SceneError, match=r"must be a .toml, .yaml or .yml file"):
        load_scene_config(tmp_path / "c.json")
    with pytest.raises(SceneError, match=r"does not exist"):
        load_scene_config(tmp_path / "missing.toml")


def test_sample_override_file_is_valid() -> None:
    config = load_scene_config(SAMPLE / "scene-config.toml")
    assert config != default_scene_config()


def test_defaults_when_no_file_and_dict_round_trip() -> None:
    assert load_scene_config(None) == default_scene_config() == SceneConfig()
    data = config_to_dict(default_scene_config())
    assert data["delta_cells"] == 8.0
    assert SceneConfig(**data) == default_scene_config()


def test_set_options() -> None:
    assert parse_set_options(["a=1", " b = x "]) == {"a": "1", "b": "x"}
    with pytest.raises(SceneError, match="is not KEY=VALUE"):
        parse_set_options(["delta_cells"])


def test_unit_conversions() -> None:
    # A 0.25 m cell: 1.5 m is 6 cells; 10 Hz ticks: 2.34 s is 23 ticks.
    assert metres_to_cells(1.5, 0.25) == 6.0
    assert cells_to_metres(6.0, 0.25) == 1.5
    assert seconds_to_ticks(2.34, 0.1) == 23
    assert ticks_to_seconds(23, 0.1) == pytest.approx(2.3)
    with pytest.raises(SceneError, match="cell_m must be > 0"):
        metres_to_cells(1.0, 0.0)
    with pytest.raises(SceneError, match="tick_s must be > 0"):
        seconds_to_ticks(1.0, -1.0)
