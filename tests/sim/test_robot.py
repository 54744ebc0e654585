"""The robot error model: each error's distribution, the camera's detection curve, the
challenge settings, and noise scale 0 as the ideal animat of before, bit for bit."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from routetools.errors import SimError
from routetools.io.routefile import dumps_route
from routetools.io.worldfile import load_world
from routetools.model.world import AnimatConfig
from routetools.sim.config import CELL_M, SimOptions
from routetools.sim.geometry import Field, Seen
from routetools.sim.robot import Robot, RobotErrors, displaced
from routetools.sim.simulate import simulate
from tests.factories.sim import STRAIGHT, make_world

WORLDS = Path(__file__).resolve().parents[2] / "data" / "samples" / "worlds"

K0_CASES = [
    ("cfg03_straight", 4, 0.0, "paper"),
    ("cfg06_obstacles", 7, 90.0, "paper"),
    ("cfg05_repeated_ids", 2, 216.0, "paper"),
    ("cfg02_dense", 11, 144.0, "odometry"),
]


# Six decimals: NumPy's vectorised sin, cos and exp differ in the last bit from one CPU to
# another (AVX-512 or not), so full-precision text is the same run only on the same machine.
# Rounded, a last-bit difference shows only for a value within 1e-15 of a rounding edge.
DIGITS = 6


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def _rounded(value: object) -> object:
    """A JSON value with its floats rounded to DIGITS, without ``sources`` (which reverse
    routes record since issue 23; the fingerprints were made before)."""
    if isinstance(value, float):
        return round(value, DIGITS) + 0.0  # + 0.0: no "-0.0"
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items() if k != "sources"}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return value


def _json(document: object) -> str:
    return json.dumps(_rounded(document), sort_keys=True)


def _route_sha(route) -> str | None:
    return _sha(_json(json.loads(dumps_route(route)))) if route else None


def fingerprint(result) -> dict:
    """What a run produced, hashed from its text with floats rounded to DIGITS (no file
    writer involved)."""
    o = result.outcome
    return {
        "frames": _sha(result.frames.round(DIGITS).to_csv(index=False)),
        "sightings": _sha(result.sightings.round(DIGITS).to_csv(index=False)),
        "events": _sha("\n".join(_json(e.document()) for e in result.events)),
        "direct": _route_sha(result.direct),
        "back": _route_sha(result.back),
        "outcome": [
            o.passes,
            o.round_trips,
            o.returned,
            o.not_returned,
            o.ticks,
            o.category.value,
            o.returned_by_route,
            o.fallback_ticks,
        ],
    }


@pytest.mark.parametrize(("name", "seed", "heading", "profile"), K0_CASES)
def test_noise_scale_zero_is_the_ideal_animat_of_before(name, seed, heading, profile) -> None:
    """k0_fingerprints.json was made by the simulator of 2026-12-22 before the error model
    existed (commit 2e7865d, with this file's fingerprint); noise scale 0 must give the very
    same run."""
    expected = json.loads((Path(__file__).parent / "k0_fingerprints.json").read_text())
    world = load_world(WORLDS / f"{name}.yaml")
    options = SimOptions(seed=seed, heading_deg=heading, profile=profile, noise_scale=0.0)
    assert fingerprint(simulate(world, options)) == expected[f"{name}-{seed}-{profile}"]


def _robots(n: int, errors: RobotErrors | None = None, k: float = 1.0) -> list[Robot]:
    world = make_world(**STRAIGHT)
    field_ = Field(world)
    return [Robot(errors or RobotErrors(), k, world.animat, field_, CELL_M, s) for s in range(n)]


def _close(sample: np.ndarray, mean: float, sd: float) -> None:
    """Sample mean within 4 standard errors of ``mean``, sample sd within 10% of ``sd``."""
    n = sample.size
    assert abs(float(sample.mean()) - mean) < 4 * sd / math.sqrt(n)
    assert float(sample.std(ddof=1)) == pytest.approx(sd, rel=0.1)


def test_per_run_errors_have_the_documented_spread() -> None:
    e = RobotErrors()
    robots = _robots(2000)
    _close(np.array([r.speed_scale for r in robots]), 1.0, e.speed_scale_sd)
    _close(np.array([r.turn_gain for r in robots]), 1.0, e.turn_gain_sd)
    _close(np.array([r.bias_deg for r in robots]), 0.0, e.compass_bias_deg)
    # |N(0, s)| has mean s * sqrt(2 / pi)
    a1 = np.array([r.iron[0] for r in robots])
    a2 = np.array([r.iron[2] for r in robots])
    assert a1.mean() == pytest.approx(e.compass_iron_deg * math.sqrt(2 / math.pi), rel=0.06)
    assert a2.mean() == pytest.approx(e.compass_soft_iron_deg * math.sqrt(2 / math.pi), rel=0.06)
    # twice the noise scale, twice the spread
    _close(np.array([r.speed_scale for r in _robots(2000, k=2.0)]), 1.0, 2 * e.speed_scale_sd)


def test_per_tick_errors_have_the_documented_spread() -> None:
    e = RobotErrors()
    robot = _robots(1)[0]
    steps = np.array([robot.step_cells(0.5) for _ in range(4000)])
    _close(steps / (0.5 * robot.speed_scale), 1.0, e.speed_noise_sd)
    _close(np.array([robot.slip_deg() for _ in range(4000)]), 0.0, e.slip_deg)
    assert robot.turn_deg(1.5) == pytest.approx(1.5 * robot.turn_gain)


def test_compass_drift_is_a_random_walk_and_iron_error_follows_the_heading() -> None:
    e = replace(RobotErrors(), compass_iron_deg=0.0, compass_soft_iron_deg=0.0)
    ends = []
    for robot in _robots(600, e):
        error = 0.0
        for _ in range(400):
            error = robot.compass_error_deg(0.0)
        ends.append(error - robot.bias_deg)
    # after 400 steps of N(0, w): N(0, w * 20)
    _close(np.array(ends), 0.0, e.compass_walk_deg * 20)
    # no drift: the error is a1 sin(yaw + p1) + a2 sin(2 yaw + p2), worked out by hand
    still = replace(RobotErrors(), compass_walk_deg=0.0)
    robot = _robots(1, still)[0]
    a1, p1, a2, p2 = robot.iron
    for yaw in (0.0, 90.0, 200.0):
        rad = math.radians(yaw)
        expected = robot.bias_deg + a1 * math.sin(rad + p1) + a2 * math.sin(2 * rad + p2)
        assert robot.compass_error_deg(yaw) == pytest.approx(expected)


def test_detection_probability_at_hand_computed_sizes() -> None:
    e = RobotErrors()  # 50% at 15 px, spread 2 px
    assert e.detection_probability(15.0) == pytest.approx(0.5)
    assert e.detection_probability(17.0) == pytest.approx(1 / (1 + math.exp(-1)))
    assert e.detection_probability(11.0) == pytest.approx(1 / (1 + math.exp(2)))
    # 640 px over 120 degrees: focal length 320 / tan(60 deg) = 184.752 px
    assert e.focal_px(120.0) == pytest.approx(184.752, abs=1e-3)
    # the base's 0.15 m marker spans 15 px at 184.752 * 0.15 / 15 = 1.8475 m = 18.475 cells
    assert e.half_range_cells(0.15, 120.0, 0.1) == pytest.approx(18.475, abs=1e-3)
    # the edge: nothing lost within 70% of the half-view, 30% lost at the edge, linear
    assert e.edge_factor(np.array([0.0, 42.0, 51.0, 60.0]), 60.0) == pytest.approx(
        [1.0, 1.0, 0.85, 0.7]
    )


def _base_seen_at(distance_cells: float, robot: Robot, field_: Field, n: int) -> float:
    index = np.array([int(np.flatnonzero(field_.kinds == 2)[0])] * 1)
    hits = 0
    for _ in range(n):
        seen = Seen(
            index=index,
            center_dir=np.zeros(1),
            center_dist=np.full(1, distance_cells),
            left_dir=np.full(1, -5.0),
            left_dist=np.full(1, distance_cells),
            right_dir=np.full(1, 5.0),
            right_dist=np.full(1, distance_cells),
        )
        hits += len(robot.detect(seen, field_, CELL_M))
    return hits / n


def test_the_camera_detects_the_base_as_often_as_its_marker_size_says() -> None:
    world = make_world(**STRAIGHT)
    field_ = Field(world)
    robot = Robot(RobotErrors(), 1.0, world.animat, field_, CELL_M, 3)
    # 18.475 cells: 15 px, half the time; 13.196 cells: 21 px, 1 / (1 + e^-3) = 95.26%
    assert _base_seen_at(18.475, robot, field_, 4000) == pytest.approx(0.5, abs=0.03)
    assert _base_seen_at(13.196, robot, field_, 4000) == pytest.approx(0.9526, abs=0.015)
    # noise scale 2 doubles the misses: 1 - 2 * (1 - 0.9526)
    twice = Robot(RobotErrors(), 2.0, world.animat, field_, CELL_M, 3)
    assert _base_seen_at(13.196, twice, field_, 4000) == pytest.approx(0.9052, abs=0.02)


def test_wrong_ids_come_from_the_dictionary_at_the_documented_rate() -> None:
    world = make_world(landmarks=[(7, 100, 40, 3)])
    field_ = Field(world)
    errors = replace(RobotErrors(), wrong_id_rate=0.05)
    robot = Robot(errors, 1.0, world.animat, field_, CELL_M, 5)
    seen = field_.sense(100.0, 25.0, 0.0)  # off the base, facing the landmark
    assert len(seen) == 1
    detections = [robot.detect(seen, field_, CELL_M) for _ in range(4000)]
    read = [d.id_of(0, field_) for d in detections if len(d)]
    wrong = [i for i in read if i != 7]
    assert len(wrong) / len(read) == pytest.approx(0.05, abs=0.012)
    assert all(isinstance(i, int) and 0 <= i < 50 and i != 7 for i in wrong)


def test_errors_are_checked() -> None:
    with pytest.raises(SimError, match="slip_deg"):
        RobotErrors(slip_deg=-1.0)
    with pytest.raises(SimError, match="noise_scale"):
        SimOptions(noise_scale=-0.5)
    with pytest.raises(SimError, match="base_view_cells"):
        SimOptions(base_view_cells=0.0)


def test_displacement_lands_the_body_clear_at_the_distance() -> None:
    world = make_world(obstacles=[(100, 60, 5)])
    field_ = Field(world)
    rng = np.random.default_rng(1)
    for _ in range(50):
        x, y = displaced(field_, 100.0, 40.0, 30.0, rng)
        assert math.hypot(x - 100.0, y - 40.0) == pytest.approx(30.0)
        assert not field_.collides(x, y)


def test_a_displaced_animat_jumps_at_the_start_of_homing_and_is_not_told() -> None:
    world = make_world(**STRAIGHT)
    options = SimOptions(seed=2, passes=2, noise_scale=0.0, displace_cells=25.0)
    result = simulate(world, options)
    frames = result.frames
    step = np.hypot(np.diff(frames["x"]), np.diff(frames["y"]))
    jumps = np.flatnonzero(step > 1.0)
    assert len(jumps) == 1
    assert step[jumps[0]] == pytest.approx(25.0)
    # it happens as the homing pass (pass 2) begins, at the resource
    assert frames["pass"].iloc[jumps[0]] == 2
    assert result.events and any(e.type == "reached_resource" for e in result.events)


def test_the_base_is_seen_only_from_base_view_cells() -> None:
    world = make_world(**STRAIGHT)
    result = simulate(world, SimOptions(seed=1, passes=2, noise_scale=0.0, base_view_cells=20.0))
    base = result.sightings[result.sightings["kind"] == "base"]
    assert len(base) > 0
    assert base["center_dist"].max() <= 20.0


def test_meta_records_the_model_and_noise_scale() -> None:
    world = make_world(**STRAIGHT, animat=AnimatConfig())
    result = simulate(world, SimOptions(seed=1, passes=1, ticks=50, noise_scale=2.0))
    options = result.to_run().meta["source"]["options"]
    assert options["noise_scale"] == 2.0
    assert options["robot_errors"]["marker_px50"] == 15.0
    assert options["displace_cells"] == 0.0


def test_never_found_runs_do_not_all_make_the_same_number_of_passes() -> None:
    """With the ideal animat every run of this world made 48 passes (seeds 0-2 too)."""
    world = load_world(WORLDS / "cfg07_hidden_base.yaml")
    passes = {simulate(world, SimOptions(seed=s, record=False)).outcome.passes for s in range(3)}
    assert len(passes) > 1


def _homing_facts(result) -> tuple[int | None, int | None]:
    """The tick the base first came into view in the homing pass (pass 2), and the tick its
    last reverse scene before the base scene was matched, read off the recorded run."""
    frames, sightings = result.frames, result.sightings
    homing = set(frames.loc[frames["pass"] == 2, "tick"])
    base = sightings[(sightings["kind"] == "base") & sightings["tick"].isin(homing)]
    last = len(result.back.scenes) - 2
    matched = [
        e.tick
        for e in result.events
        if e.type == "scene_matched" and e.payload["route"] == "back" and e.payload["scene"] == last
    ]
    return (int(base["tick"].min()) if len(base) else None), (matched[0] if matched else None)


def test_returned_by_scenes_only_when_the_last_scene_came_before_the_base() -> None:
    """The straight world: base at (100, 20), the reverse route's last scene before the base
    scene is the mirror of the scene at landmark 1 (100 +- 6, 50), 30 cells from the base."""
    world = make_world(**STRAIGHT)
    # the base seen from 60 cells (the ideal animat): in view before that last scene
    far = simulate(world, SimOptions(seed=1, passes=2, noise_scale=0.0))
    base_tick, last_tick = _homing_facts(far)
    assert base_tick is not None and (last_tick is None or base_tick <= last_tick)
    assert far.outcome.returned == 1 and far.outcome.returned_by_route == 1
    assert far.outcome.returned_by_scenes == 0
    assert far.outcome.trips[0].by_scenes is False
    # the base seen from 10 cells only: the last scene is matched first
    near = simulate(world, SimOptions(seed=1, passes=2, noise_scale=0.0, base_view_cells=10.0))
    base_tick, last_tick = _homing_facts(near)
    assert last_tick is not None and base_tick is not None and last_tick < base_tick
    assert near.outcome.returned == 1 and near.outcome.returned_by_scenes == 1
    assert near.result_row().returned_by_scenes == 1
