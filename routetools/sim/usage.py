"""How much each part of the method carries a run: ticks per part, scene matches, losses.

Every tick of a homing or forager pass is put in one *part* by the behaviour state the
``state`` trace records:

- ``route``: following the memorised route by scene matching (turning to a scene's
  compass reading, matching, scanning for the scene, going around its reference landmark);
- ``goal``: the goal is in view and the animat goes to it (the base scene of the reverse
  route; the resource at the end of the direct route) or scans for the base at the end of
  the route;
- ``fallback``: homing without the route (``paper``: the presumed base direction from the
  route's compass readings and timers; ``odometry``: the home vector and the spiral) and,
  in the ``odometry`` profile, the forager's walk to where the scout memorised a scene.

Obstacle avoidance ticks count for the part whose movement they interrupt.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from routetools.model.run import EventType
from routetools.sim.choices import PassKind, Profile, RouteName
from routetools.sim.simulate import SimResult

_ROUTE_HOMING = ("homing_orient", "homing_match", "homing_scan", "homing_go")
_FORAGER = {
    "forager_orient": "route",
    "forager_match": "route",
    "forager_search": "route",
    "forager_go": "route",
    "forager_to_resource": "goal",
}

PARTS: dict[Profile, dict[PassKind, dict[str, str]]] = {
    Profile.PAPER: {
        PassKind.HOMING: {
            **dict.fromkeys((*_ROUTE_HOMING, "homing_leg", "homing_probe"), "route"),
            **dict.fromkeys(("homing_final", "homing_end"), "goal"),
            **dict.fromkeys(
                ("homing_fallback", "homing_look", "homing_onward", "homing_stranded"),
                "fallback",
            ),
        },
        # the lost forager's search on the scene's heading is the paper's own rule
        PassKind.FORAGER: {**_FORAGER, "forager_probe": "route"},
    },
    Profile.ODOMETRY: {
        PassKind.HOMING: {
            **dict.fromkeys(_ROUTE_HOMING, "route"),
            **dict.fromkeys(("homing_final", "homing_search"), "goal"),
            **dict.fromkeys(("homing_vector", "homing_spiral", "homing_stranded"), "fallback"),
        },
        PassKind.FORAGER: {**_FORAGER, "forager_probe": "fallback"},
    },
}
"""Profile -> pass kind -> behaviour state -> part."""


@dataclass(frozen=True, slots=True)
class PassUsage:
    """One homing or forager pass: its ticks per part and its scene matches."""

    number: int
    kind: PassKind
    after_found: bool
    """Homing: the outbound leg before it reached the resource. Forager: always true."""
    ticks: dict[str, int]
    route_scenes: int
    matches: int
    lost: int


def pass_usage(result: SimResult) -> tuple[PassUsage, ...]:
    """The homing and forager passes of a recorded run, with what carried them."""
    if result.frames is None:
        raise ValueError("the run was simulated without recording")
    frames = result.frames
    behaviour = frames["state"].str.split("/", n=1).str[0].to_numpy()
    passes = frames["pass"].to_numpy()
    ticks_of = frames["tick"].to_numpy()
    parts = PARTS[result.options.profile]
    starts = {e.payload["pass"]: e.payload for e in result.events if e.type == EventType.PASS_START}
    reached = {e.payload["pass"] for e in result.events if e.type == EventType.REACHED_RESOURCE}
    out = []
    for number in sorted(starts):
        kind = PassKind(starts[number]["kind"])
        if kind not in parts:
            continue
        mine = passes == number
        first, last = int(ticks_of[mine].min()), int(ticks_of[mine].max())
        events = [e for e in result.events if first <= e.tick <= last]
        counts = dict.fromkeys(("route", "goal", "fallback"), 0)
        for state in behaviour[mine]:
            part = parts[kind].get(str(state))
            if part is not None:
                counts[part] += 1
        route = RouteName.BACK if kind is PassKind.HOMING else RouteName.DIRECT
        out.append(
            PassUsage(
                number=number,
                kind=kind,
                after_found=kind is PassKind.FORAGER or (number - 1) in reached,
                ticks=counts,
                route_scenes=int(starts[number].get("route_scenes", 0)),
                matches=sum(
                    1
                    for e in events
                    if e.type == EventType.SCENE_MATCHED and e.payload.get("route") == route
                ),
                lost=sum(1 for e in events if e.type == EventType.LOST),
            )
        )
    return tuple(out)


@dataclass(slots=True)
class UsageSummary:
    """Totals over many passes (homing passes after a found resource, forager passes)."""

    homing_ticks: dict[str, int] = field(
        default_factory=lambda: dict.fromkeys(("route", "goal", "fallback"), 0)
    )
    forager_ticks: dict[str, int] = field(
        default_factory=lambda: dict.fromkeys(("route", "goal", "fallback"), 0)
    )
    homing_passes: int = 0
    homing_matches: int = 0
    homing_scenes: int = 0
    homing_lost: int = 0
    homing_no_match: int = 0
    forager_passes: int = 0
    forager_matches: int = 0
    forager_scenes: int = 0
    forager_lost: int = 0

    def add(self, usages: Iterable[PassUsage]) -> None:
        """Count passes in: homing passes after a found resource, and forager passes."""
        for u in usages:
            if u.kind is PassKind.HOMING and u.after_found:
                for k, v in u.ticks.items():
                    self.homing_ticks[k] += v
                self.homing_passes += 1
                self.homing_matches += u.matches
                self.homing_scenes += u.route_scenes
                self.homing_lost += u.lost
                self.homing_no_match += u.matches == 0 and u.route_scenes > 0
            elif u.kind is PassKind.FORAGER:
                for k, v in u.ticks.items():
                    self.forager_ticks[k] += v
                self.forager_passes += 1
                self.forager_matches += u.matches
                self.forager_scenes += u.route_scenes
                self.forager_lost += u.lost

    def document(self) -> dict[str, Any]:
        """The summary as fractions and per-pass means."""

        def share(ticks: dict[str, int]) -> dict[str, float]:
            total = sum(ticks.values()) or 1
            return {k: v / total for k, v in ticks.items()}

        hp, fp = max(1, self.homing_passes), max(1, self.forager_passes)
        return {
            "homing_passes": self.homing_passes,
            "homing_tick_share": share(self.homing_ticks),
            "homing_matches_per_pass": self.homing_matches / hp,
            "homing_route_scenes_per_pass": self.homing_scenes / hp,
            "homing_lost_per_pass": self.homing_lost / hp,
            "homing_passes_without_a_match": self.homing_no_match,
            "forager_passes": self.forager_passes,
            "forager_tick_share": share(self.forager_ticks),
            "forager_matches_per_pass": self.forager_matches / fp,
            "forager_route_scenes_per_pass": self.forager_scenes / fp,
            "forager_lost_per_pass": self.forager_lost / fp,
        }
