"""What carried a run: ticks per part and matches per pass, against the run's own trace."""

from __future__ import annotations

from routetools.sim.simulate import simulate
from routetools.sim.usage import UsageSummary, pass_usage
from tests.factories.sim import STRAIGHT, legacy, make_world, odometry_options


def test_usage_counts_the_trace_and_the_events():
    result = simulate(legacy(make_world(**STRAIGHT)), odometry_options(seed=6, ticks=4000))
    usages = pass_usage(result)
    assert [u.kind for u in usages] == ["homing", "forager", "homing"]
    frames = result.frames
    behaviour = frames["state"].str.split("/").str[0]
    for u in usages:
        mine = frames["pass"] == u.number
        prefix = "homing_" if u.kind == "homing" else "forager_"
        assert sum(u.ticks.values()) == int((mine & behaviour.str.startswith(prefix)).sum())
        first, last = frames["tick"][mine].min(), frames["tick"][mine].max()
        route = "back" if u.kind == "homing" else "direct"
        assert u.matches == sum(
            1
            for e in result.events
            if e.type == "scene_matched" and e.payload["route"] == route and first <= e.tick <= last
        )
        assert u.after_found
    assert usages[0].route_scenes == len(result.back.scenes) - 1
    assert usages[1].route_scenes == len(result.direct.scenes)
    # in this world homing needs no path integration at all
    assert usages[0].ticks["fallback"] == usages[2].ticks["fallback"] == 0
    summary = UsageSummary()
    summary.add(usages)
    doc = summary.document()
    assert doc["homing_passes"] == 2 and doc["forager_passes"] == 1
    share = doc["homing_tick_share"]
    assert abs(sum(share.values()) - 1.0) < 1e-12 and share["route"] > 0.5
