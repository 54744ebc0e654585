"""The animat's control system as transition tables (three levels, as in the paper).

Level 1, basic automata: ``move``, ``turn``, ``stop``, ``service``.
Level 2, meta-automata: ``go_around_landmark``, ``go_around_obstacle``, ``search_landmark``,
``turn_to_heading``, ``rest``, and per profile ``move_on_heading`` and ``go_to_goal``
(``paper``) or ``move_on_bearing`` (``odometry``).
Level 3, the meta-meta-automaton ``forage``: scout, homing and forager behaviour.

Each profile is its own table set: :data:`PAPER_AUTOMATA` (the paper's animat: locator,
compass, timer and range finders) and :data:`ODOMETRY_AUTOMATA` (the extension with path
integration). :func:`ablated` takes parts out of either for the ablations. The tables name
conditions and actions; the profile's controller (:mod:`routetools.sim.paper`,
:mod:`routetools.sim.pathint`) defines them. Changing behaviour means editing these rows,
not the engine.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from routetools.sim.automata import (
    ANY_STATE,
    SAME_STATE,
    Automaton,
    Level,
    RowTag,
    StateTag,
    Transition,
)
from routetools.sim.choices import Ablation, Profile, SearchMode

T = Transition
_BY_SCENES = frozenset({RowTag.BY_SCENES})


def _fallback(*states: str) -> tuple[tuple[str, StateTag], ...]:
    """``states`` tagged as the behaviour's fallback states."""
    return tuple((state, StateTag.FALLBACK) for state in states)


# -- level 1 ---------------------------------------------------------------------------

MOVE = Automaton(
    name="move",
    level=Level.BASIC,
    initial="move",
    finals=(),
    transitions=(
        T("move", "blocked", "bumped", ("halt",)),
        T("move", "always", SAME_STATE, ("forward",)),
        T("bumped", "!blocked", "move", ("forward",)),
        T("bumped", "always", SAME_STATE, ("turn_aside",)),
    ),
    description="Steer towards the desired heading while moving forward.",
)
TURN = Automaton(
    name="turn",
    level=Level.BASIC,
    initial="turn",
    finals=(),
    transitions=(T("turn", "always", SAME_STATE, ("turn",)),),
    description="Turn on the spot towards the desired heading.",
)
STOP = Automaton(
    name="stop",
    level=Level.BASIC,
    initial="stop",
    finals=(),
    transitions=(T("stop", "always", SAME_STATE, ("halt",)),),
    description="Stand still.",
)
SERVICE = Automaton(
    name="service",
    level=Level.BASIC,
    initial="service",
    finals=(),
    transitions=(T("service", "always", SAME_STATE, ("halt", "count_rest")),),
    description="Stand still and do service work (unloading, resting).",
)

# -- level 2 ---------------------------------------------------------------------------

MOVE_ON_BEARING = Automaton(  # odometry profile
    name="move_on_bearing",
    level=Level.META,
    initial="steer",
    finals=("done", "failed"),
    transitions=(
        T("steer", "goal_reached", "done", ("basic:stop",)),
        T("steer", "timeout", "failed", ("basic:stop",)),
        T("steer", "always", SAME_STATE, ("aim_goal", "basic:move")),
    ),
    description="Move on the bearing of a goal (base, resource, place, home vector).",
)
GO_AROUND_BY_TRACK = Automaton(  # odometry profile
    name="go_around_landmark",
    level=Level.META,
    initial="approach",
    finals=("done", "failed"),
    transitions=(
        T("approach", "abeam", "depart", ("hold_heading", "basic:move")),
        T("approach", "timeout", "failed", ("basic:stop",)),
        T("approach", "always", SAME_STATE, ("track", "aim_tangent", "basic:move")),
        T("depart", "departed", "done", ("basic:stop",)),
        T("depart", "timeout", "failed", ("basic:stop",)),
        T("depart", "always", SAME_STATE, ("basic:move",)),
    ),
    description="Approach the reference landmark on its bypass side, pass it, move clear.",
)
GO_AROUND_OBSTACLE = Automaton(
    name="go_around_obstacle",
    level=Level.META,
    initial="choose",
    finals=("done", "failed"),
    transitions=(
        T("choose", "always", "turn_away", ("choose_side", "aim_away", "basic:turn")),
        T("turn_away", "turned_too_far", "failed", ("basic:stop",)),
        T("turn_away", "path_clear", "sidestep", ("hold_heading", "basic:move")),
        T("turn_away", "always", SAME_STATE, ("aim_away", "basic:turn")),
        T("sidestep", "obstacle_close", "turn_away", ("aim_away", "basic:turn")),
        T("sidestep", "sidestep_done", "done", ("basic:stop",)),
        T("sidestep", "always", SAME_STATE, ("basic:move",)),
    ),
    description="Turn away from what blocks the way, side-step, hand back.",
)
SEARCH_LANDMARK = Automaton(
    name="search_landmark",
    level=Level.META,
    initial="scan",
    finals=("done", "failed"),
    transitions=(
        T("scan", "target_in_view", "done", ("keep_target", "basic:stop")),
        T("scan", "full_turn", "failed", ("basic:stop",)),
        T("scan", "always", SAME_STATE, ("aim_scan", "basic:turn")),
    ),
    description="Turn on the spot until the searched landmark or scene is in view.",
)
TURN_TO_HEADING = Automaton(
    name="turn_to_heading",
    level=Level.META,
    initial="turning",
    finals=("done",),
    transitions=(
        T("turning", "aligned", "done", ("basic:stop",)),
        T("turning", "always", SAME_STATE, ("aim_heading", "basic:turn")),
    ),
    description="Turn on the spot to a compass heading.",
)
REST = Automaton(
    name="rest",
    level=Level.META,
    initial="resting",
    finals=("done",),
    transitions=(
        T("resting", "rest_over", "done", ("basic:stop",)),
        T("resting", "always", SAME_STATE, ("basic:service",)),
    ),
    description="Rest at the base before a new search.",
)


# the paper profile's meta-automata: steered by what is in view, timed by the tick counter
MOVE_ON_HEADING = Automaton(
    name="move_on_heading",
    level=Level.META,
    initial="turning",
    finals=("done",),
    transitions=(
        T("turning", "aligned", "go", ("leg_go", "aim_heading", "basic:move")),
        T("turning", "always", SAME_STATE, ("aim_heading", "basic:turn")),
        T("go", "leg_over", "done", ("basic:stop",)),
        T("go", "always", SAME_STATE, ("aim_heading", "basic:move")),
    ),
    description="Turn to a compass heading, then move on it for a number of ticks (the timer).",
)
GO_AROUND_BY_VIEW = Automaton(
    name="go_around_landmark",
    level=Level.META,
    initial="approach",
    finals=("done", "failed"),
    transitions=(
        T("approach", "reference_passed", "depart", ("hold_heading", "basic:move")),
        T("approach", "reference_lost", "failed", ("basic:stop",)),
        T("approach", "timeout", "failed", ("basic:stop",)),
        T("approach", "always", SAME_STATE, ("follow_reference", "aim_bypass", "basic:move")),
        T("depart", "departed", "done", ("basic:stop",)),
        T("depart", "always", SAME_STATE, ("basic:move",)),
    ),
    description=(
        "Keep the reference landmark on its bypass side by its bearing in view until it "
        "leaves the view on that side, then move clear."
    ),
)
GO_TO_GOAL = Automaton(
    name="go_to_goal",
    level=Level.META,
    initial="steer",
    finals=("done", "failed"),
    transitions=(
        T("steer", "goal_contact", "done", ("basic:stop",)),
        T("steer", "goal_out_of_sight", "failed", ("basic:stop",)),
        T("steer", "timeout", "failed", ("basic:stop",)),
        T("steer", "always", SAME_STATE, ("aim_goal", "basic:move")),
    ),
    description="Move on the bearing of the base or resource in view until touching it.",
)

# -- level 3 ---------------------------------------------------------------------------
# Both profiles' behaviour is built from the row builders below: each takes what differs
# between the profiles (a profile's moves, its own rows) and returns the rows of one part of
# the behaviour, in the order they are tried.


@dataclass(frozen=True, slots=True)
class _Moves:
    """How a profile's behaviour starts what both profiles' rows do: homing, going to the
    base or the resource in view, the next scene of the reverse route, the fallback."""

    home: tuple[str, ...]
    """The actions that begin a homing pass."""
    homing_start: str
    """The behaviour state a homing pass begins in (and each reverse scene's approach)."""
    to_scene: tuple[str, ...]
    """The actions that head for the reverse route's next scene (from ``homing_start``)."""
    to_base: tuple[str, ...]
    """The actions that go to the base in view."""
    to_resource: tuple[str, ...]
    """The actions that go to the resource in view."""
    fallback_start: str
    """The first state of homing without the route."""
    to_fallback: tuple[str, ...]
    """The actions that enter it."""
    route_end: str
    """Where homing goes when the reverse route has no scene left, or the base it was
    going to is out of view again."""
    to_route_end: tuple[str, ...]
    """The actions that go there."""


_REACHED_BASE = ("event:reached_base", "end_pass")
_GO_AROUND = ("start:go_around_landmark", "budget:around")
_OBSTACLE_AHEAD = T(
    ANY_STATE,
    "running:move&!running:go_around_obstacle&obstacle_close",
    SAME_STATE,
    ("push:go_around_obstacle",),
)
"""Moving, and not already going around an obstacle, something solid is close ahead: go
around it (in any behaviour state)."""


def _scan(mode: SearchMode) -> tuple[str, ...]:
    """The actions that scan on the spot for what ``mode`` says."""
    return (f"set_search:{mode}", "reset:scan", "start:search_landmark")


def _search_failed(moves: _Moves, state: str, condition: str) -> Transition:
    """In ``state``, when ``condition`` holds, the search has failed: the pass ends, homing
    begins."""
    return T(state, condition, moves.homing_start, ("event:search_failed", "end_pass", *moves.home))


def _rejoin(state: str) -> Transition:
    """Lost in ``state``, a later scene of the reverse route matches: go around its
    reference, back on the route."""
    return T(
        state,
        "later_back_scene_matched",
        "homing_go",
        ("keep_match:later", "follow_match", *_GO_AROUND),
        tags=_BY_SCENES,
    )


def _homing_guard(moves: _Moves, states: tuple[str, ...]) -> tuple[Transition, ...]:
    """In each homing state: on the base -> arrived; the base in view -> go to it."""
    rows: list[Transition] = []
    for state in states:
        rows.append(T(state, "at_base", "at_base", _REACHED_BASE))
        rows.append(T(state, "base_seen", "homing_final", moves.to_base))
    return tuple(rows)


def _scout(
    moves: _Moves, relax: tuple[Transition, ...] = (), leave: tuple[str, ...] = ()
) -> tuple[Transition, ...]:
    """The scout: memorise a scene per segment, go around its reference, look for the
    resource; ``relax`` are the profile's rows for a failed scan before it gives up,
    ``leave`` its actions on leaving a reference."""
    return (
        T(
            "scout_look",
            "resource_seen",
            "scout_to_resource",
            ("memorise_scene", *moves.to_resource),
        ),
        _search_failed(moves, "scout_look", "search_too_long"),
        T("scout_look", "reference_available", "scout_go", ("memorise_scene", *_GO_AROUND)),
        T("scout_look", "always", "scout_scan", _scan(SearchMode.NEW)),
        T("scout_scan", "resource_seen", "scout_look", ()),
        T("scout_scan", "sub_done", "scout_look", ()),
        *relax,
        _search_failed(moves, "scout_scan", "sub_failed"),
        T("scout_go", "resource_seen", "scout_look", ("close_scene", *leave)),
        T("scout_go", "sub_finished", "scout_look", ("close_scene", *leave)),
        T(
            "scout_to_resource",
            "at_resource",
            moves.homing_start,
            ("close_scene", "found", "event:reached_resource", "end_pass", *moves.home),
        ),
        T("scout_to_resource", "sub_finished", "scout_look", ("close_scene",)),
    )


def _homing_by_scenes(
    moves: _Moves, probe_start: tuple[Transition, ...] = (), probe: tuple[Transition, ...] = ()
) -> tuple[Transition, ...]:
    """Homing by the reverse route's scenes: facing a scene's compass reading, match it (or
    the next) or scan for it, then go around its reference landmark; a full scan that fails
    is lost (the profile's ``probe_start`` rows first, its probe state's ``probe`` rows
    after)."""
    return (
        T("homing_orient", "sub_finished", "homing_match", ()),
        T(
            "homing_match",
            "!back_route_left",
            moves.route_end,
            ("event:route_end", *moves.to_route_end),
        ),
        T(
            "homing_match",
            "back_scene_matched",
            "homing_go",
            ("keep_match:near", "follow_match", *_GO_AROUND),
            tags=_BY_SCENES,
        ),
        T("homing_match", "always", "homing_scan", _scan(SearchMode.BACK)),
        T("homing_scan", "sub_done", "homing_go", ("follow_match", *_GO_AROUND)),
        *probe_start,
        T("homing_scan", "sub_failed", moves.fallback_start, ("lost", *moves.to_fallback)),
        *probe,
        T("homing_go", "sub_done", moves.homing_start, moves.to_scene),
        T("homing_go", "sub_failed", "homing_scan", _scan(SearchMode.BACK)),
    )


def _homing_final(moves: _Moves) -> tuple[Transition, ...]:
    """Going to the base in view: arrived, or it is out of view again."""
    return (
        T("homing_final", "at_base", "at_base", _REACHED_BASE),
        T("homing_final", "sub_finished", moves.route_end, moves.to_route_end),
    )


def _base_rows() -> tuple[Transition, ...]:
    """At the base: finish, repeat the route, or rest and search again."""
    return (
        T("at_base", "task_done", "finished", ("finish",)),
        T(
            "at_base",
            "route_known",
            "forager_orient",
            ("begin_pass:forager", "start:turn_to_heading"),
        ),
        T("at_base", "always", "resting", ("reset:rest", "start:rest")),
        T(
            "resting",
            "sub_finished",
            "scout_orient",
            ("begin_pass:scout", "set_heading", "start:turn_to_heading"),
        ),
        T("scout_orient", "sub_finished", "scout_look", ()),
    )


def _forager(
    moves: _Moves, probe: tuple[str, ...], probe_rows: tuple[Transition, ...]
) -> tuple[Transition, ...]:
    """The forager: repeat the direct route scene by scene; lost (within its budget), the
    ``probe`` actions search on for the scene, and the probe state's ``probe_rows`` say
    what then."""
    to_resource = moves.to_resource
    return (
        T("forager_orient", "sub_finished", "forager_match", ()),
        T("forager_match", "resource_seen", "forager_to_resource", to_resource),
        T(
            "forager_match",
            "scene_matched",
            "forager_go",
            ("keep_match:scene", "follow_match", *_GO_AROUND),
        ),
        T("forager_match", "always", "forager_search", _scan(SearchMode.SCENE)),
        T("forager_search", "resource_seen", "forager_to_resource", to_resource),
        T("forager_search", "sub_done", "forager_go", ("follow_match", *_GO_AROUND)),
        T("forager_search", "sub_failed&lost_budget", "forager_probe", ("lost", *probe)),
        _search_failed(moves, "forager_search", "sub_failed"),
        T("forager_probe", "resource_seen", "forager_to_resource", to_resource),
        *probe_rows,
        T("forager_go", "resource_seen", "forager_to_resource", to_resource),
        T("forager_go", "sub_done", "forager_orient", ("next_scene", "start:turn_to_heading")),
        T("forager_go", "sub_failed", "forager_search", _scan(SearchMode.SCENE)),
        T(
            "forager_to_resource",
            "at_resource",
            moves.homing_start,
            ("found", "event:reached_resource", "end_pass", *moves.home),
        ),
        T("forager_to_resource", "sub_finished", "forager_match", ()),
    )


# the paper's animat ----------------------------------------------------------------------
_P_LOOK = _scan(SearchMode.BASE)
_PAPER = _Moves(
    home=("begin_pass:homing", "start_leg:back", "start:move_on_heading"),
    homing_start="homing_leg",
    to_scene=("start_leg:back", "start:move_on_heading"),
    to_base=("set_goal:base", "start:go_to_goal"),
    to_resource=("set_goal:resource", "start:go_to_goal"),
    fallback_start="homing_fallback",
    to_fallback=("start_leg:fallback", "start:move_on_heading"),
    route_end="homing_end",
    to_route_end=_P_LOOK,
)
"""The ``paper`` profile's moves: legs on a heading for a number of ticks, goals by their
bearing in view; at the route's end it scans for the base."""
_P_HOMING_STATES = (
    "homing_leg",
    "homing_orient",
    "homing_match",
    "homing_scan",
    "homing_probe",
    "homing_go",
    "homing_end",
    "homing_fallback",
    "homing_look",
    "homing_onward",
)

PAPER_FORAGE = Automaton(
    name="forage",
    level=Level.BEHAVIOUR,
    initial="scout_look",
    finals=("finished",),
    transitions=(
        _OBSTACLE_AHEAD,
        *_scout(_PAPER, leave=("note_passed",)),
        # homing: the reverse route as the paper computes it. Each scene's leg is walked on
        # the heading the reversal assigns, for its period (by the timer), looking for the
        # scene; at the leg's end the animat turns to the scene's compass reading, matches
        # it, scans for it (or the next), and goes around its reference landmark on the
        # mirrored side. The base scene ends it: the base in view is gone to.
        *_homing_guard(_PAPER, _P_HOMING_STATES),
        T(
            "homing_leg",
            "back_scene_in_leg",
            "homing_go",
            ("keep_match:near", "follow_match", *_GO_AROUND),
            tags=_BY_SCENES,
        ),
        T(
            "homing_leg",
            "sub_finished",
            "homing_orient",
            ("face_back_scene", "start:turn_to_heading"),
        ),
        *_homing_by_scenes(
            _PAPER,
            # not found by a full scan: search for it as a lost ant does, moving a little on
            # the scene's compass bearing and scanning again, before the fallback
            probe_start=(
                T(
                    "homing_scan",
                    "sub_failed&lost_budget",
                    "homing_probe",
                    ("lost", "start_leg:probe_back", "start:move_on_heading"),
                ),
            ),
            probe=(
                T(
                    "homing_probe",
                    "scene_in_probe",
                    "homing_go",
                    ("keep_match:near", "follow_match", *_GO_AROUND),
                ),
                T("homing_probe", "sub_finished", "homing_scan", _scan(SearchMode.BACK)),
            ),
        ),
        T("homing_end", "sub_done", "homing_final", _PAPER.to_base),
        T("homing_end", "sub_failed", "homing_fallback", _PAPER.to_fallback),
        # lost: towards where the base presumably is (the route's compass readings x
        # timers), watching for a later scene of the route; scan there, walk on, scan again
        _rejoin("homing_fallback"),
        T("homing_fallback", "sub_finished", "homing_look", _P_LOOK),
        T("homing_look", "sub_done", "homing_final", _PAPER.to_base),
        T(
            "homing_look",
            "sub_failed&onward_left",
            "homing_onward",
            ("start_leg:onward", "start:move_on_heading"),
        ),
        T("homing_look", "sub_failed", "homing_fallback", _PAPER.to_fallback),
        _rejoin("homing_onward"),
        T("homing_onward", "sub_finished", "homing_look", _P_LOOK),
        *_homing_final(_PAPER),
        *_base_rows(),
        # forager: lost, search for the reference landmark of the current or the next
        # scene: scan, then move on the lost scene's heading for its period and look again
        *_forager(
            _PAPER,
            probe=("start_leg:probe", "start:move_on_heading"),
            probe_rows=(
                T(
                    "forager_probe",
                    "scene_in_probe",
                    "forager_go",
                    ("keep_match:either", "follow_match", *_GO_AROUND),
                ),
                T(
                    "forager_probe",
                    "sub_finished",
                    "forager_orient",
                    ("next_scene", "start:turn_to_heading"),
                ),
            ),
        ),
    ),
    description="Scout, homing and forager behaviour of the paper's animat: the foraging task.",
    state_tags=_fallback("homing_fallback", "homing_look", "homing_onward"),
)

# the odometry extension -------------------------------------------------------------------
_TO_HOME = ("set_goal:home", "start:move_on_bearing", "budget:place")
_ODOMETRY = _Moves(
    home=("begin_pass:homing", "start:turn_to_heading"),
    homing_start="homing_orient",
    to_scene=("next_back_scene", "start:turn_to_heading"),
    to_base=("set_goal:base", "start:move_on_bearing"),
    to_resource=("set_goal:resource", "start:move_on_bearing"),
    fallback_start="homing_vector",
    to_fallback=_TO_HOME,
    route_end="homing_vector",
    to_route_end=_TO_HOME,
)
"""The ``odometry`` profile's moves: goals and places by path integration; without the
route it follows the home vector."""
_O_HOMING_STATES = (
    "homing_orient",
    "homing_match",
    "homing_scan",
    "homing_go",
    "homing_vector",
    "homing_spiral",
)

ODOMETRY_FORAGE = Automaton(
    name="forage",
    level=Level.BEHAVIOUR,
    initial="scout_look",
    finals=("finished",),
    transitions=(
        _OBSTACLE_AHEAD,
        *_scout(
            _ODOMETRY, relax=(T("scout_scan", "sub_failed&can_relax", "scout_look", ("relax",)),)
        ),
        # homing: the reverse route scene by scene (turn to the scene's compass reading,
        # match it, go around its reference landmark); the base scene ends it. Lost (a
        # full scan finds neither the scene nor the next), it heads to where the base
        # should be by path integration and rejoins the route when a later scene matches.
        *_homing_guard(_ODOMETRY, _O_HOMING_STATES),
        *_homing_by_scenes(_ODOMETRY),
        # the fallback: the home vector, watching for a later scene of the route
        _rejoin("homing_vector"),
        T("homing_vector", "sub_finished", "homing_search", _scan(SearchMode.BASE)),
        *_homing_final(_ODOMETRY),
        T("homing_search", "at_base", "at_base", _REACHED_BASE),
        T("homing_search", "sub_done", "homing_final", _ODOMETRY.to_base),
        T(
            "homing_search",
            "sub_failed",
            "homing_spiral",
            ("set_goal:spiral", "start:move_on_bearing", "budget:place"),
        ),
        # not in view from where it should be: a square spiral around that place,
        # scanning for the base at every corner (as a lost ant searches for its nest)
        _rejoin("homing_spiral"),
        T("homing_spiral", "sub_finished", "homing_search", _scan(SearchMode.BASE)),
        *_base_rows(),
        *_forager(
            _ODOMETRY,
            probe=("set_goal:next_place", "start:move_on_bearing", "budget:place"),
            probe_rows=(
                T("forager_probe", "sub_finished", "forager_orient", ("start:turn_to_heading",)),
            ),
        ),
    ),
    description="Scout, homing and forager behaviour with path integration: the foraging task.",
    state_tags=_fallback("homing_vector", "homing_search", "homing_spiral"),
)

_SHARED = (GO_AROUND_OBSTACLE, SEARCH_LANDMARK, TURN_TO_HEADING, REST, MOVE, TURN, STOP, SERVICE)

PAPER_AUTOMATA: dict[str, Automaton] = {
    a.name: a for a in (PAPER_FORAGE, MOVE_ON_HEADING, GO_AROUND_BY_VIEW, GO_TO_GOAL, *_SHARED)
}
"""The ``paper`` profile's automata by name, the behaviour first."""

ODOMETRY_AUTOMATA: dict[str, Automaton] = {
    a.name: a for a in (ODOMETRY_FORAGE, MOVE_ON_BEARING, GO_AROUND_BY_TRACK, *_SHARED)
}
"""The ``odometry`` profile's automata by name, the behaviour first."""

_BOOKKEEPING = frozenset({"event", "found", "end_pass", "close_scene", "begin_pass"})
"""The actions (by name) that record a pass and its events: a homing pass that
``no-reverse-route`` starts on the fallback keeps them and drops the rest."""

_KEPT_WHEN_STRANDED = frozenset({"lost", "event:route_end"})
"""The actions that record why homing is lost: a row that ``no-fallback`` sends to the
stranded state keeps them and drops the rest."""

_MOVES = {Profile.PAPER: _PAPER, Profile.ODOMETRY: _ODOMETRY}
"""Each profile's moves, for the ablations."""


def ablated(
    automata: dict[str, Automaton], profile: Profile, ablation: Ablation
) -> dict[str, Automaton]:
    """The table set ``automata`` of ``profile`` with ``ablation`` applied (a new dict)."""
    if ablation is Ablation.NONE:
        return dict(automata)
    forage = automata["forage"]
    moves = _MOVES[profile]
    rows: list[Transition] = []
    tags = forage.state_tags
    if ablation is Ablation.NO_REVERSE_ROUTE:
        # every homing pass begins with the fallback; no reverse-route scene is followed
        for row in forage.transitions:
            if RowTag.BY_SCENES in row.tags:
                continue
            if row.next_state == moves.homing_start and row.state != row.next_state:
                keep = tuple(a for a in row.actions if a.split(":")[0] in _BOOKKEEPING)
                row = T(row.state, row.condition, moves.fallback_start, (*keep, *moves.to_fallback))
            rows.append(row)
    else:  # Ablation.NO_FALLBACK
        # lost, the animat scans on the spot again and again
        stranded = _scan(SearchMode.BASE)
        for row in forage.transitions:
            if row.next_state == moves.fallback_start and row.state != row.next_state:
                keep = tuple(a for a in row.actions if a in _KEPT_WHEN_STRANDED)
                row = T(row.state, row.condition, "homing_stranded", (*keep, *stranded))
            rows.append(row)
        rows += [
            *_homing_guard(moves, ("homing_stranded",)),
            _rejoin("homing_stranded"),
            T("homing_stranded", "sub_finished", SAME_STATE, stranded),
        ]
        tags += _fallback("homing_stranded")
    return {**automata, "forage": replace(forage, transitions=tuple(rows), state_tags=tags)}
