"""Following a route over a run's logged observations, tick by tick (pure).

At every tick the scene module's matcher (:func:`routetools.scene.match_scene`, the code the
simulator's forager uses) compares the *active* route scene ``k`` and the next scene
``k + 1`` with the landmarks seen at that tick (:func:`routetools.scene.group_landmarks`).
The verdict of a tick is one of :class:`Verdict`:

- ``advanced``: the next scene matched (and scored at least as well as the active one, or
  the active one did not match): it becomes active and is recognised. Before the active
  scene was recognised, only once ``skip_fraction`` of the route's time from it to the next
  (``gap`` below) has passed since the last progress: the animat must have walked part of
  the active scene's segment to be where the next is seen, and a glimpse of the next
  scene's landmarks (while turning round at the start, say) is not progress;
- ``matched``: the active scene matched (the first time, it is recognised);
- ``passed``: the active scene was recognised and its reference landmark, seen at most
  ``passed_dist_cells`` away, has been out of sight for ``passed_gap_ticks``: the animat has
  gone round it, the next scene becomes active (not yet recognised);
- ``searching``: neither matched, and the allowance has not run out;
- ``lost``: neither the active nor the next scene matched (nor was a reference passed) for
  more than ``lost_after_ticks + period_factor * gap`` ticks, where ``gap`` is the route's
  own time from the last recognised scene to the next one (between the ticks at which each
  is expected in view, see :func:`_expected_gaps`: ``t_start`` for direct and ``predicted``
  reverse routes, ``t_end`` for ``mirror`` ones; it includes skipped scenes; the period for
  the last scene; before any recognition, from the route's start, or the reversal's
  ``now_tick``, to the first scene). The loss is recorded (scene,
  tick, why) and, unless ``stop_at_loss``, the replay goes on like the animat does (the
  forager searches for the current or next scene; the homing animat heads for the base,
  watching for any later scene of its route, so a reverse route that had been picked up (a
  scene recognised) is rejoined at any later scene that matches, verdict ``advanced``):
  a later match puts it back on track, and each further allowance without one is another
  loss;
- ``reached_goal``: the goal is reached: an object of the goal's kind (resource or base)
  seen at most ``goal_dist_cells`` away after the animat has been away from it (so a route
  home replayed from the base does not end at once), or (``goal_events``) the run's
  ``reached_resource`` / ``reached_base`` event; the replay ends. Which scenes were
  recognised on the way, and where the route was lost, tell how much of the route led
  there.

The replay ends as ``reached_goal``, ``lost`` (the run ended, or ``stop_at_loss`` stopped
it, while the route was lost) or ``run_ended`` (the frames ran out while on track).

Reaching the goal says only that the log got there. The route was *followed* when the goal
was reached after the route's last non-goal scene was recognised, with no loss after that
recognition (a run that went elsewhere and came to the goal by itself was not following it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from routetools.errors import Param, ReplayError
from routetools.model import Bypass, EventType, Goal, Landmark, Route, RouteKind, Run, SceneObject
from routetools.replay.config import ReplayConfig
from routetools.replay.records import (
    Ending,
    Loss,
    Observations,
    Recognition,
    ReplayResult,
    TickRecord,
    Verdict,
)
from routetools.scene import (
    MatchResult,
    SceneConfig,
    group_landmarks,
    match_scene,
    objects_by_tick,
)
from routetools.scene.observe import id_key

__all__ = [
    "GOAL_EVENTS",
    "PROGRESS_EVERY",
    "last_route_scene",
    "loss_limit_ticks",
    "outcome_document",
    "prepare_observations",
    "replay_observations",
    "replay_route",
    "route_followed",
    "select_frames",
]


PROGRESS_EVERY = 500

GOAL_EVENTS = {Goal.RESOURCE: EventType.REACHED_RESOURCE, Goal.BASE: EventType.REACHED_BASE}


def prepare_observations(run: Run) -> Observations:
    """Split a run's sightings by frame once (the objects do not depend on any setting)."""
    frames = run.frames
    if len(frames) == 0:
        raise ReplayError(f"{run.path or 'the run'} has no frames; there is nothing to replay.")
    ticks = frames["tick"].to_numpy()
    compass = frames["compass_deg"].to_numpy(dtype=float)
    by_tick = objects_by_tick(run.sightings)  # one pass over the table
    objects = [by_tick.get(int(t), ()) for t in ticks.tolist()]
    events: dict[EventType, list[int]] = {}
    for event in run.events:
        if event.type in GOAL_EVENTS.values():
            events.setdefault(EventType(event.type), []).append(event.tick)
    return Observations(
        ticks=tuple(int(t) for t in ticks),
        compass_deg=tuple(float(c) for c in compass),
        objects=tuple(objects),
        goal_event_ticks={k: tuple(sorted(v)) for k, v in events.items()},
        source=str(run.path) if run.path is not None else "the run",
    )


def loss_limit_ticks(config: ReplayConfig, gap_ticks: float) -> int:
    """The whole ticks a route may go without progress before it counts as lost:
    ``lost_after_ticks + period_factor * gap_ticks`` rounded *up* (ticks are whole, so a
    limit of 214.5 lets a wait of 215 ticks pass; the route is lost at 216). A float
    error of a billionth of a tick does not round up."""
    return math.ceil(config.lost_after_ticks + config.period_factor * gap_ticks - 1e-9)


def select_frames(
    run: Run,
    pass_number: int | None = None,
    from_tick: int | None = None,
    to_tick: int | None = None,
) -> Run:
    """The part of a run to replay: one pass (leg) and/or a tick range (inclusive).

    Raises:
        ReplayError: the run has no ``pass`` column but a pass was asked for, or nothing
            is left.
    """
    frames = run.frames
    keep = np.ones(len(frames), dtype=bool)
    if pass_number is not None:
        if "pass" not in frames.columns:
            raise ReplayError(
                f"{run.path or 'the run'} has no 'pass' column, so ",
                Param("pass_number", pass_number),
                " cannot select a leg; use ",
                Param("from_tick"),
                "/",
                Param("to_tick"),
                " instead.",
            )
        keep &= frames["pass"].to_numpy() == pass_number
    if from_tick is not None:
        keep &= frames["tick"].to_numpy() >= from_tick
    if to_tick is not None:
        keep &= frames["tick"].to_numpy() <= to_tick
    if not keep.any():
        raise ReplayError(
            f"no frames of {run.path or 'the run'} are left after selecting "
            f"pass={pass_number}, from_tick={from_tick}, to_tick={to_tick}; check the range."
        )
    if keep.all():
        return run
    chosen = frames.loc[keep].reset_index(drop=True)
    tick_set = set(chosen["tick"].tolist())
    first, last = int(chosen["tick"].iloc[0]), int(chosen["tick"].iloc[-1])
    sightings = run.sightings[run.sightings["tick"].isin(tick_set)].reset_index(drop=True)
    # Events of the selected pass belong to it even when logged at the next pass's first
    # tick (the simulator logs reaching the resource at the tick the return starts).
    events = tuple(
        e
        for e in run.events
        if first <= e.tick <= last
        or (pass_number is not None and e.payload.get("pass") == pass_number)
    )
    return Run(meta=run.meta, frames=chosen, sightings=sightings, events=events, path=run.path)


def _verdict_text(prefix: str, reasons: Sequence[str]) -> str:
    return f"{prefix}: " + "; ".join(reasons)


def _nan_to_none(value: float) -> float | None:
    return None if math.isnan(value) else value


def _expected_gaps(route: Route) -> dict[int, int]:
    """Ticks the animat may travel after recognising scene ``j`` until scene ``j + 1``.

    Measured between the ticks where each scene is expected in view: its ``t_start`` for a
    direct route and a ``predicted`` reverse one (the view expected where the segment
    starts), its ``t_end`` (``t_start + period``) for a ``mirror`` reverse route, whose
    mirrored view was memorised at the far end of the segment and comes into view once the
    animat has walked its period (the paper's animat does just that). These differences
    include the periods of skipped scenes; the gap after the last scene is its period. Key
    ``-1`` is the time from the start to the first scene: from the reversal's ``now_tick``
    for a reverse route, else 0.
    """
    scenes = route.scenes
    reverse_meta = route.meta.get("reverse") if isinstance(route.meta, dict) else None
    reverse_meta = reverse_meta if isinstance(reverse_meta, dict) else {}
    mirrored = route.kind is RouteKind.REVERSE and reverse_meta.get("method", "mirror") == (
        "mirror"
    )
    seen_at = [s.t_start_tick + (max(0, s.period_ticks) if mirrored else 0) for s in scenes]
    gaps = {j: max(0, seen_at[j + 1] - seen_at[j]) for j in range(len(scenes) - 1)}
    gaps[len(scenes) - 1] = max(0, scenes[-1].period_ticks)
    origin = scenes[0].t_start_tick
    if route.kind is RouteKind.REVERSE:
        now = reverse_meta.get("now_tick")
        if isinstance(now, int) and not isinstance(now, bool):
            origin = now
    gaps[-1] = max(0, seen_at[0] - origin)
    return gaps


@dataclass(slots=True)
class _Follower:
    """The state of a replay as it goes tick by tick (see :func:`replay_observations`)."""

    route: Route
    scene_config: SceneConfig
    config: ReplayConfig
    explain: bool
    expected: dict[int, int]
    reference_ids: list[set[str]]
    progress_tick: int
    k: int = 0
    recognised: dict[int, int] = field(default_factory=dict)
    last_recognised: int | None = None
    ref_close_tick: int | None = None
    ref_last_seen: int | None = None
    losses: list[Loss] = field(default_factory=list)
    on_track: bool = True
    stopped: bool = False

    def step(
        self, tick: int, compass: float | None, objects: Sequence[SceneObject]
    ) -> tuple[Verdict, float, float, list[str]]:
        """Match the active and the next scene at ``tick`` and move along the route: the
        verdict, the two scores and the reasons."""
        scenes, k = self.route.scenes, self.k
        count = len(scenes)
        landmarks = group_landmarks(objects, self.scene_config) if objects else ()
        current = match_scene(
            scenes[k], landmarks, compass, self.scene_config, explain=self.explain
        )
        following = (
            match_scene(scenes[k + 1], landmarks, compass, self.scene_config, explain=self.explain)
            if k + 1 < count
            else None
        )
        reasons = [_verdict_text(f"scene {k}", current.reasons)]
        if following is not None:
            reasons.append(_verdict_text(f"scene {k + 1}", following.reasons))
        seen_now = self._watch_reference(tick, objects)

        score, next_score = current.score, following.score if following else math.nan
        if (
            following is not None
            and following.matched
            and (not current.matched or following.score >= current.score)
            and self._may_skip(tick)
        ):
            self.k += 1
            self._recognise(tick)
            self.ref_close_tick = self.ref_last_seen = None
            return Verdict.ADVANCED, following.score, math.nan, reasons
        if current.matched:
            self._recognise(tick)
            return Verdict.MATCHED, score, next_score, reasons
        rejoined = self._rejoin(landmarks, compass, objects)
        if rejoined is not None:
            later, result = rejoined
            reasons.append(
                f"rejoined the route at scene {later} after a loss: " + "; ".join(result.reasons)
            )
            self.k = later
            self._recognise(tick)
            self.ref_close_tick = self.ref_last_seen = None
            return Verdict.ADVANCED, result.score, math.nan, reasons
        if self._reference_passed(tick, seen_now):
            reasons.append(
                f"reference landmark of scene {k} passed: seen within "
                f"{self.config.passed_dist_cells:g} cells at tick {self.ref_close_tick}, out "
                f"of sight since tick {self.ref_last_seen}"
            )
            self.k += 1
            self.progress_tick = tick
            self.on_track = True
            self.ref_close_tick = self.ref_last_seen = None
            return Verdict.PASSED, math.nan, math.nan, reasons
        allowance = loss_limit_ticks(
            self.config,
            self.expected[-1 if self.last_recognised is None else self.last_recognised],
        )
        gap = tick - self.progress_tick
        if gap <= allowance:
            return Verdict.SEARCHING, score, next_score, reasons
        never = "" if k in self.recognised else f"; scene {k} was never recognised"
        nxt = f" nor scene {k + 1}" if k + 1 < count else ""
        why = (
            f"neither scene {k}{nxt} matched for {gap} ticks (allowed "
            f"{allowance}){never}; last verdict: {current.reasons[-1]}"
        )
        self.losses.append(Loss(scene=k, tick=tick, why=why))
        reasons.append(why)
        self.on_track = False
        self.progress_tick = tick  # a further loss needs another allowance
        self.stopped = self.config.stop_at_loss
        return Verdict.LOST, score, next_score, reasons

    def _rejoin(
        self,
        landmarks: Sequence[Landmark],
        compass: float | None,
        objects: Sequence[SceneObject],
    ) -> tuple[int, MatchResult] | None:
        """A reverse route, lost after it had been picked up (a scene recognised), is
        rejoined at the first later scene (after the next, before the base scene) that
        matches: the lost homing animat, heading for the base, watches for any later scene
        of its route. ``None`` otherwise."""
        if (
            self.route.kind is not RouteKind.REVERSE
            or self.on_track
            or self.last_recognised is None
        ):
            return None
        in_view = {id_key(obj.id) for obj in objects}
        for later in range(self.k + 2, len(self.route.scenes) - 1):
            if not self.reference_ids[later] & in_view:
                continue
            result = match_scene(
                self.route.scenes[later],
                landmarks,
                compass,
                self.scene_config,
                explain=self.explain,
            )
            if result.matched:
                return later, result
        return None

    def _may_skip(self, tick: int) -> bool:
        """Whether the next scene may become active now: at once when the active one was
        recognised, else once ``skip_fraction`` of the route's time from the active scene
        to the next has passed since the last progress."""
        if self.k in self.recognised:
            return True
        return tick - self.progress_tick >= self.config.skip_fraction * self.expected[self.k]

    def _recognise(self, tick: int) -> None:
        self.recognised.setdefault(self.k, tick)
        self.last_recognised = self.k
        self.progress_tick = tick
        self.on_track = True

    def _watch_reference(self, tick: int, objects: Sequence[SceneObject]) -> bool:
        """Note where the active scene's reference landmark is; whether it is seen now."""
        seen_now = [
            obj.center.dist_cells
            for obj in objects
            if id_key(obj.id) in self.reference_ids[self.k] and obj.center is not None
        ]
        if seen_now:
            self.ref_last_seen = tick
            if min(seen_now) <= self.config.passed_dist_cells:
                self.ref_close_tick = tick
        return bool(seen_now)

    def _reference_passed(self, tick: int, seen_now: bool) -> bool:
        """The active scene was recognised and its reference, seen close, has been out of
        sight for ``passed_gap_ticks``."""
        config = self.config
        return (
            self.k + 1 < len(self.route.scenes)
            and self.k in self.recognised
            and config.passed_dist_cells > 0
            and self.ref_close_tick is not None
            and not seen_now
            and self.ref_last_seen is not None
            and tick - self.ref_last_seen >= config.passed_gap_ticks
        )


def replay_observations(
    route: Route,
    observations: Observations,
    scene_config: SceneConfig,
    config: ReplayConfig,
    explain: bool = False,
    progress: Callable[[int], None] | None = None,
) -> ReplayResult:
    """Follow ``route`` over prepared observations (see the module docstring).

    Args:
        route: a direct or reverse route with at least one scene.
        observations: from :func:`prepare_observations`.
        scene_config: scales and matcher settings.
        config: how the route is followed.
        explain: put every relation the matcher checked into ``reasons`` (slower), not
            only its verdict sentences.
        progress: called with the number of ticks done since the last call (every
            ``PROGRESS_EVERY`` ticks and at the end).
    """
    scenes = route.scenes
    count = len(scenes)
    if count == 0:
        raise ReplayError("the route has no scenes; there is nothing to replay.")
    follower = _Follower(
        route=route,
        scene_config=scene_config,
        config=config,
        explain=explain,
        expected=_expected_gaps(route),
        reference_ids=[{id_key(obj.id) for obj in scene.reference.objects} for scene in scenes],
        progress_tick=observations.ticks[0],
    )
    goal = _GoalWatch(route, config, observations)
    timeline: list[TickRecord] = []
    for tick, compass, objects in zip(
        observations.ticks, observations.compass_deg, observations.objects, strict=True
    ):
        verdict, score, next_score, reasons = follower.step(tick, _nan_to_none(compass), objects)
        if goal.reached(tick, objects, reasons, stopped=follower.stopped):
            verdict = Verdict.REACHED_GOAL
            follower.stopped = True
        timeline.append(
            TickRecord(tick, follower.k, score, next_score, verdict, " | ".join(reasons))
        )
        if progress is not None and len(timeline) % PROGRESS_EVERY == 0:
            progress(PROGRESS_EVERY)
        if follower.stopped:
            break

    if progress is not None:
        progress(len(timeline) % PROGRESS_EVERY)
    followed = route_followed(route, follower.recognised, follower.losses, goal.tick)
    if goal.tick is not None:
        ending = Ending.REACHED_GOAL
    elif not follower.on_track:
        ending = Ending.LOST
    else:
        ending = Ending.RUN_ENDED
    return ReplayResult(
        scene_count=count,
        timeline=tuple(timeline),
        recognised=tuple(Recognition(s, t) for s, t in sorted(follower.recognised.items())),
        ending=ending,
        goal_tick=goal.tick,
        goal_how=goal.how,
        losses=tuple(follower.losses),
        followed=followed,
    )


class _GoalWatch:
    """Whether the goal is reached: an object of its kind within ``goal_dist_cells``, or
    the run's goal event, once the animat has been away from it (a route home does not end
    at the start on the base)."""

    def __init__(self, route: Route, config: ReplayConfig, observations: Observations) -> None:
        self.kind = route.goal.value
        self.event = GOAL_EVENTS[route.goal]
        self.event_ticks = (
            observations.goal_event_ticks.get(self.event, ()) if config.goal_events else ()
        )
        self.dist_cells = config.goal_dist_cells
        self.last_tick = observations.ticks[-1]
        self.previous_tick: int | None = None
        self.been_away = False
        self.tick: int | None = None
        self.how: str | None = None

    def reached(
        self, tick: int, objects: Sequence[SceneObject], reasons: list[str], stopped: bool
    ) -> bool:
        """Check ``tick`` (adding the reason when reached); not once the replay stopped."""
        close = [
            obj.center.dist_cells
            for obj in objects
            if obj.kind.value == self.kind
            and obj.center is not None
            and obj.center.dist_cells <= self.dist_cells
        ]
        lower = -math.inf if self.previous_tick is None else self.previous_tick
        upper = math.inf if tick == self.last_tick else tick
        event_hit = any(lower < t <= upper for t in self.event_ticks)
        reached = not stopped and ((bool(close) and self.been_away) or event_hit)
        if reached:
            self.tick = tick
            if close and self.been_away:
                self.how = "sighting"
                reasons.append(
                    f"goal ({self.kind}) seen {min(close):.1f} cells away (<= {self.dist_cells:g})"
                )
            else:
                self.how = "event"
                reasons.append(f"goal ({self.kind}) reached: the run logged {self.event}")
        if not close:
            self.been_away = True
        self.previous_tick = tick
        return reached


def last_route_scene(route: Route) -> int | None:
    """Index of the route's last scene whose reference is a landmark (not the goal object
    itself: the resource of a direct route's goal scene, the base of a reverse route's base
    scene); ``None`` when every scene is a goal scene."""
    for index in range(len(route.scenes) - 1, -1, -1):
        if route.scenes[index].reference.bypass is not Bypass.NONE:
            return index
    return None


def route_followed(
    route: Route, recognised: Mapping[int, int], losses: Sequence[Loss], goal_tick: int | None
) -> bool:
    """Whether the route was followed to its goal: the goal was reached (``goal_tick``), the
    route's last non-goal scene was recognised before it (``recognised``: scene -> first
    tick), and no loss came after that recognition. A route of goal scenes only is followed
    when the goal was reached without any loss."""
    if goal_tick is None:
        return False
    last = last_route_scene(route)
    if last is None:
        return not losses
    tick = recognised.get(last)
    return tick is not None and tick <= goal_tick and all(loss.tick <= tick for loss in losses)


def replay_route(
    route: Route,
    run: Run,
    scene_config: SceneConfig,
    config: ReplayConfig,
    explain: bool = False,
    progress: Callable[[int], None] | None = None,
) -> ReplayResult:
    """Follow ``route`` over the whole of ``run``; select a leg first with :func:`select_frames`."""
    observations = prepare_observations(run)
    return replay_observations(route, observations, scene_config, config, explain, progress)


def outcome_document(result: ReplayResult) -> dict[str, Any]:
    """The result part of ``outcome.json`` (the caller adds route, run and settings)."""
    ticks = [r.tick for r in result.timeline]
    return {
        "followed": result.followed,
        "reached_goal": result.reached_goal,
        "ending": result.ending.value,
        "goal_tick": result.goal_tick,
        "goal_how": result.goal_how,
        "scenes": result.scene_count,
        "scenes_recognised": result.scenes_recognised,
        "recognised": [{"scene": r.scene, "tick": r.tick} for r in result.recognised],
        "lost": None
        if result.lost is None
        else {"scene": result.lost.scene, "tick": result.lost.tick, "why": result.lost.why},
        "losses": [{"scene": x.scene, "tick": x.tick} for x in result.losses],
        "ticks_replayed": len(ticks),
        "first_tick": ticks[0] if ticks else None,
        "last_tick": ticks[-1] if ticks else None,
    }
