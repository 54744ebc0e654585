"""The reverse method as a record: made from a name where a name is read (the simulator's
options, the replay settings), with the parameters that only ``predicted`` takes."""

from __future__ import annotations

import dataclasses

import pytest

from routetools.errors import ReverseError
from routetools.model.world import AnimatConfig
from routetools.replay import ReplayConfig
from routetools.reverse import Mirror, Predicted, ReverseMethod, method_named
from routetools.sim.config import SimOptions


def test_each_method_has_its_name_and_only_predicted_has_parameters():
    assert Mirror().name is ReverseMethod.MIRROR and Mirror().name == "mirror"
    assert dataclasses.fields(Mirror) == ()
    assert Predicted().name is ReverseMethod.PREDICTED and Predicted().name == "predicted"
    # the defaults: the simulator's calibrated animat, its 120 degree view and 60 cell range,
    # and the matcher's 30 degree compass tolerance
    assert Predicted() == Predicted(
        speed_cells_per_tick=0.5, fov_deg=120.0, range_cells=60.0, max_turn_deg=30.0
    )


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("speed_cells_per_tick", float("inf"), "must be a number of cells per tick > 0"),
        ("fov_deg", 0.0, "must be in (0, 360] degrees, got 0.0."),
        ("fov_deg", 361.0, "must be in (0, 360] degrees, got 361.0."),
        ("range_cells", 0.0, "must be a number of cells > 0, got 0.0."),
        ("max_turn_deg", 181.0, "must be in [0, 180] degrees, got 181.0."),
    ],
)
def test_predicted_refuses_a_parameter_out_of_range_and_names_it(field, value, message):
    # (a speed of 0: see test_reverse_predicted.py)
    with pytest.raises(ReverseError) as caught:
        Predicted(**{field: value})
    assert caught.value.parameter == field
    assert str(caught.value).startswith(f"{field} {message}")


def test_a_method_by_its_name():
    assert method_named("mirror") == Mirror()
    assert method_named("mirror", speed_cells_per_tick=2.0) == Mirror()  # not the mirror's
    assert method_named("predicted") == Predicted()
    assert method_named(ReverseMethod.PREDICTED, speed_cells_per_tick=2.0) == Predicted(2.0)
    # a name that is no method: see test_reverse_predicted.py


def test_the_simulator_reverses_with_its_animats_speed_view_and_range():
    animat = AnimatConfig(speed_cells_per_tick=0.7, fov_deg=90.0, range_cells=40.0)
    assert SimOptions().reverse_method_for(animat) == Mirror()
    predicted = SimOptions(reverse_method="predicted").reverse_method_for(animat)
    assert predicted == Predicted(0.7, 90.0, 40.0, 30.0)


def test_a_replay_reverses_with_its_speed_setting():
    assert ReplayConfig(speed_cells_per_tick=0.7).reversal_method() == Mirror()
    config = ReplayConfig(reverse_method="predicted", speed_cells_per_tick=0.7)
    assert config.reversal_method() == Predicted(speed_cells_per_tick=0.7)
