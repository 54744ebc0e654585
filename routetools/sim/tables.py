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

from dataclasses import replace

from routetools.sim.automata import (
    ANY_STATE,
    SAME_STATE,
    Automaton,
    Level,
    RowTag,
    StateTag,
    Transition,
)
from routetools.sim.choices import ABLATIONS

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

_REACHED_BASE = ("event:reached_base", "end_pass")
_OBSTACLE_AHEAD = T(
    ANY_STATE,
    "running:move&!running:go_around_obstacle&obstacle_close",
    SAME_STATE,
    ("push:go_around_obstacle",),
)
"""Moving, and not already going around an obstacle, something solid is close ahead: go
around it (in any behaviour state)."""
_AT_BASE = T(ANY_STATE, "at_base", "at_base", _REACHED_BASE)


def _homing_guard(states: tuple[str, ...], to_base: tuple[str, ...]) -> tuple[Transition, ...]:
    """In each homing state: on the base -> arrived; the base in view -> go to it."""
    rows: list[Transition] = []
    for state in states:
        rows.append(T(state, "at_base", "at_base", _REACHED_BASE))
        rows.append(T(state, "base_seen", "homing_final", to_base))
    return tuple(rows)


def _base_rows(home_start: tuple[str, ...]) -> tuple[Transition, ...]:
    """At the base: finish, repeat the route, or rest and search again."""
    return (
        T("at_base", "task_done", "finished", ("finish",)),
        T(
            "at_base",
            "route_known",
            "forager_orient",
            ("begin_pass:forager", "start:turn_to_heading"),
        ),
        T(
            "at_base",
            "always",
            "resting",
            (
                "reset:rest",
                "start:rest",
            ),
        ),
        T(
            "resting",
            "sub_finished",
            "scout_orient",
            ("begin_pass:scout", "set_heading", "start:turn_to_heading"),
        ),
        T("scout_orient", "sub_finished", "scout_look", ()),
    )


# the paper's animat ----------------------------------------------------------------------
_P_HOME = ("begin_pass:homing", "start_leg:back", "start:move_on_heading")
_P_TO_BASE = ("set_goal:base", "start:go_to_goal")
_P_TO_RESOURCE = ("set_goal:resource", "start:go_to_goal")
_P_GO = (
    "start:go_around_landmark",
    "budget:around",
)
_P_FALLBACK = ("start_leg:fallback", "start:move_on_heading")
_P_LOOK = ("set_search:base", "reset:scan", "start:search_landmark")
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
        # scout: memorise a scene per segment, go around its reference, look for the resource
        T("scout_look", "resource_seen", "scout_to_resource", ("memorise_scene", *_P_TO_RESOURCE)),
        T(
            "scout_look",
            "search_too_long",
            "homing_leg",
            ("event:search_failed", "end_pass", *_P_HOME),
        ),
        T("scout_look", "reference_available", "scout_go", ("memorise_scene", *_P_GO)),
        T(
            "scout_look",
            "always",
            "scout_scan",
            ("set_search:new", "reset:scan", "start:search_landmark"),
        ),
        T("scout_scan", "resource_seen", "scout_look", ()),
        T("scout_scan", "sub_done", "scout_look", ()),
        T("scout_scan", "sub_failed", "homing_leg", ("event:search_failed", "end_pass", *_P_HOME)),
        T("scout_go", "resource_seen", "scout_look", ("close_scene", "note_passed")),
        T("scout_go", "sub_finished", "scout_look", ("close_scene", "note_passed")),
        T(
            "scout_to_resource",
            "at_resource",
            "homing_leg",
            ("close_scene", "found", "event:reached_resource", "end_pass", *_P_HOME),
        ),
        T("scout_to_resource", "sub_finished", "scout_look", ("close_scene",)),
        # homing: the reverse route as the paper computes it. Each scene's leg is walked on
        # the heading the reversal assigns, for its period (by the timer), looking for the
        # scene; at the leg's end the animat turns to the scene's compass reading, matches
        # it, scans for it (or the next), and goes around its reference landmark on the
        # mirrored side. The base scene ends it: the base in view is gone to.
        *_homing_guard(_P_HOMING_STATES, _P_TO_BASE),
        T(
            "homing_leg",
            "back_scene_in_leg",
            "homing_go",
            ("keep_match:near", "follow_match", *_P_GO),
            tags=_BY_SCENES,
        ),
        T(
            "homing_leg",
            "sub_finished",
            "homing_orient",
            ("face_back_scene", "start:turn_to_heading"),
        ),
        T("homing_orient", "sub_finished", "homing_match", ()),
        T("homing_match", "!back_route_left", "homing_end", ("event:route_end", *_P_LOOK)),
        T(
            "homing_match",
            "back_scene_matched",
            "homing_go",
            ("keep_match:near", "follow_match", *_P_GO),
            tags=_BY_SCENES,
        ),
        T(
            "homing_match",
            "always",
            "homing_scan",
            ("set_search:back", "reset:scan", "start:search_landmark"),
        ),
        T("homing_scan", "sub_done", "homing_go", ("follow_match", *_P_GO)),
        # not found by a full scan: search for it as a lost ant does, moving a little on
        # the scene's compass bearing and scanning again, before the fallback
        T(
            "homing_scan",
            "sub_failed&lost_budget",
            "homing_probe",
            ("lost", "start_leg:probe_back", "start:move_on_heading"),
        ),
        T("homing_scan", "sub_failed", "homing_fallback", ("lost", *_P_FALLBACK)),
        T(
            "homing_probe",
            "scene_in_probe",
            "homing_go",
            ("keep_match:near", "follow_match", *_P_GO),
        ),
        T(
            "homing_probe",
            "sub_finished",
            "homing_scan",
            ("set_search:back", "reset:scan", "start:search_landmark"),
        ),
        T("homing_go", "sub_done", "homing_leg", ("start_leg:back", "start:move_on_heading")),
        T(
            "homing_go",
            "sub_failed",
            "homing_scan",
            ("set_search:back", "reset:scan", "start:search_landmark"),
        ),
        T("homing_end", "sub_done", "homing_final", _P_TO_BASE),
        T("homing_end", "sub_failed", "homing_fallback", _P_FALLBACK),
        # lost: towards where the base presumably is (the route's compass readings x
        # timers), watching for a later scene of the route; scan there, walk on, scan again
        T(
            "homing_fallback",
            "later_back_scene_matched",
            "homing_go",
            ("keep_match:later", "follow_match", *_P_GO),
            tags=_BY_SCENES,
        ),
        T("homing_fallback", "sub_finished", "homing_look", _P_LOOK),
        T("homing_look", "sub_done", "homing_final", _P_TO_BASE),
        T(
            "homing_look",
            "sub_failed&onward_left",
            "homing_onward",
            ("start_leg:onward", "start:move_on_heading"),
        ),
        T("homing_look", "sub_failed", "homing_fallback", _P_FALLBACK),
        T(
            "homing_onward",
            "later_back_scene_matched",
            "homing_go",
            ("keep_match:later", "follow_match", *_P_GO),
            tags=_BY_SCENES,
        ),
        T("homing_onward", "sub_finished", "homing_look", _P_LOOK),
        T("homing_final", "at_base", "at_base", _REACHED_BASE),
        T("homing_final", "sub_finished", "homing_end", _P_LOOK),
        *_base_rows(_P_HOME),
        # forager: repeat the direct route scene by scene; lost, search for the reference
        # landmark of the current or the next scene: scan, then move on the lost scene's
        # heading for its period and look again
        T("forager_orient", "sub_finished", "forager_match", ()),
        T("forager_match", "resource_seen", "forager_to_resource", _P_TO_RESOURCE),
        T(
            "forager_match",
            "scene_matched",
            "forager_go",
            ("keep_match:scene", "follow_match", *_P_GO),
        ),
        T(
            "forager_match",
            "always",
            "forager_search",
            ("set_search:scene", "reset:scan", "start:search_landmark"),
        ),
        T("forager_search", "resource_seen", "forager_to_resource", _P_TO_RESOURCE),
        T("forager_search", "sub_done", "forager_go", ("follow_match", *_P_GO)),
        T(
            "forager_search",
            "sub_failed&lost_budget",
            "forager_probe",
            ("lost", "start_leg:probe", "start:move_on_heading"),
        ),
        T(
            "forager_search",
            "sub_failed",
            "homing_leg",
            ("event:search_failed", "end_pass", *_P_HOME),
        ),
        T("forager_probe", "resource_seen", "forager_to_resource", _P_TO_RESOURCE),
        T(
            "forager_probe",
            "scene_in_probe",
            "forager_go",
            ("keep_match:either", "follow_match", *_P_GO),
        ),
        T(
            "forager_probe",
            "sub_finished",
            "forager_orient",
            ("next_scene", "start:turn_to_heading"),
        ),
        T("forager_go", "resource_seen", "forager_to_resource", _P_TO_RESOURCE),
        T("forager_go", "sub_done", "forager_orient", ("next_scene", "start:turn_to_heading")),
        T(
            "forager_go",
            "sub_failed",
            "forager_search",
            ("set_search:scene", "reset:scan", "start:search_landmark"),
        ),
        T(
            "forager_to_resource",
            "at_resource",
            "homing_leg",
            ("found", "event:reached_resource", "end_pass", *_P_HOME),
        ),
        T("forager_to_resource", "sub_finished", "forager_match", ()),
    ),
    description="Scout, homing and forager behaviour of the paper's animat: the foraging task.",
    state_tags=_fallback("homing_fallback", "homing_look", "homing_onward"),
)

# the odometry extension -------------------------------------------------------------------
_HOME = ("begin_pass:homing", "start:turn_to_heading")
_TO_HOME = ("set_goal:home", "start:move_on_bearing", "budget:place")
_TO_BASE = ("set_goal:base", "start:move_on_bearing")
_TO_RESOURCE = ("set_goal:resource", "start:move_on_bearing")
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
        # scout: memorise a scene per segment, pass its reference, search for the resource
        T("scout_look", "resource_seen", "scout_to_resource", ("memorise_scene", *_TO_RESOURCE)),
        T(
            "scout_look",
            "search_too_long",
            "homing_orient",
            ("event:search_failed", "end_pass", *_HOME),
        ),
        T(
            "scout_look",
            "reference_available",
            "scout_go",
            ("memorise_scene", "start:go_around_landmark", "budget:around"),
        ),
        T(
            "scout_look",
            "always",
            "scout_scan",
            ("set_search:new", "reset:scan", "start:search_landmark"),
        ),
        T("scout_scan", "resource_seen", "scout_look", ()),
        T("scout_scan", "sub_done", "scout_look", ()),
        T("scout_scan", "sub_failed&can_relax", "scout_look", ("relax",)),
        T("scout_scan", "sub_failed", "homing_orient", ("event:search_failed", "end_pass", *_HOME)),
        T("scout_go", "resource_seen", "scout_look", ("close_scene",)),
        T("scout_go", "sub_finished", "scout_look", ("close_scene",)),
        T(
            "scout_to_resource",
            "at_resource",
            "homing_orient",
            ("close_scene", "found", "event:reached_resource", "end_pass", *_HOME),
        ),
        T("scout_to_resource", "sub_finished", "scout_look", ("close_scene",)),
        # homing: the reverse route scene by scene (turn to the scene's compass reading,
        # match it, go around its reference landmark); the base scene ends it. Lost (a
        # full scan finds neither the scene nor the next), it heads to where the base
        # should be by path integration and rejoins the route when a later scene matches.
        *_homing_guard(_O_HOMING_STATES, _TO_BASE),
        T("homing_orient", "sub_finished", "homing_match", ()),
        T("homing_match", "!back_route_left", "homing_vector", ("event:route_end", *_TO_HOME)),
        T(
            "homing_match",
            "back_scene_matched",
            "homing_go",
            ("keep_match:near", "follow_match", "start:go_around_landmark", "budget:around"),
            tags=_BY_SCENES,
        ),
        T(
            "homing_match",
            "always",
            "homing_scan",
            ("set_search:back", "reset:scan", "start:search_landmark"),
        ),
        T(
            "homing_scan",
            "sub_done",
            "homing_go",
            ("follow_match", "start:go_around_landmark", "budget:around"),
        ),
        T("homing_scan", "sub_failed", "homing_vector", ("lost", *_TO_HOME)),
        T("homing_go", "sub_done", "homing_orient", ("next_back_scene", "start:turn_to_heading")),
        T(
            "homing_go",
            "sub_failed",
            "homing_scan",
            ("set_search:back", "reset:scan", "start:search_landmark"),
        ),
        # the fallback: the home vector, watching for a later scene of the route
        T(
            "homing_vector",
            "later_back_scene_matched",
            "homing_go",
            ("keep_match:later", "follow_match", "start:go_around_landmark", "budget:around"),
            tags=_BY_SCENES,
        ),
        T(
            "homing_vector",
            "sub_finished",
            "homing_search",
            ("set_search:base", "reset:scan", "start:search_landmark"),
        ),
        T("homing_final", "at_base", "at_base", _REACHED_BASE),
        T("homing_final", "sub_finished", "homing_vector", _TO_HOME),
        T("homing_search", "at_base", "at_base", _REACHED_BASE),
        T("homing_search", "sub_done", "homing_final", _TO_BASE),
        T(
            "homing_search",
            "sub_failed",
            "homing_spiral",
            ("set_goal:spiral", "start:move_on_bearing", "budget:place"),
        ),
        # not in view from where it should be: a square spiral around that place,
        # scanning for the base at every corner (as a lost ant searches for its nest)
        T(
            "homing_spiral",
            "later_back_scene_matched",
            "homing_go",
            ("keep_match:later", "follow_match", "start:go_around_landmark", "budget:around"),
            tags=_BY_SCENES,
        ),
        T(
            "homing_spiral",
            "sub_finished",
            "homing_search",
            ("set_search:base", "reset:scan", "start:search_landmark"),
        ),
        *_base_rows(_HOME),
        # forager: repeat the direct route scene by scene
        T("forager_orient", "sub_finished", "forager_match", ()),
        T("forager_match", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T(
            "forager_match",
            "scene_matched",
            "forager_go",
            ("keep_match:scene", "follow_match", "start:go_around_landmark", "budget:around"),
        ),
        T(
            "forager_match",
            "always",
            "forager_search",
            ("set_search:scene", "reset:scan", "start:search_landmark"),
        ),
        T("forager_search", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T(
            "forager_search",
            "sub_done",
            "forager_go",
            ("follow_match", "start:go_around_landmark", "budget:around"),
        ),
        T(
            "forager_search",
            "sub_failed&lost_budget",
            "forager_probe",
            ("lost", "set_goal:next_place", "start:move_on_bearing", "budget:place"),
        ),
        T(
            "forager_search",
            "sub_failed",
            "homing_orient",
            ("event:search_failed", "end_pass", *_HOME),
        ),
        T("forager_probe", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T("forager_probe", "sub_finished", "forager_orient", ("start:turn_to_heading",)),
        T("forager_go", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T("forager_go", "sub_done", "forager_orient", ("next_scene", "start:turn_to_heading")),
        T(
            "forager_go",
            "sub_failed",
            "forager_search",
            ("set_search:scene", "reset:scan", "start:search_landmark"),
        ),
        T(
            "forager_to_resource",
            "at_resource",
            "homing_orient",
            ("found", "event:reached_resource", "end_pass", *_HOME),
        ),
        T("forager_to_resource", "sub_finished", "forager_match", ()),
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

_FALLBACK_ENTRY = {"paper": "homing_fallback", "odometry": "homing_vector"}
_FIRST_HOMING = {"paper": "homing_leg", "odometry": "homing_orient"}


def ablated(automata: dict[str, Automaton], profile: str, ablation: str) -> dict[str, Automaton]:
    """The table set ``automata`` of ``profile`` with ``ablation`` applied (a new dict)."""
    if ablation == "none":
        return dict(automata)
    forage = automata["forage"]
    fallback = _FALLBACK_ENTRY[profile]
    rows: list[Transition] = []
    tags = forage.state_tags
    if ablation == "no-reverse-route":
        # every homing pass begins with the fallback; no reverse-route scene is followed
        start = ("start_leg:fallback", "start:move_on_heading") if profile == "paper" else _TO_HOME
        for row in forage.transitions:
            if RowTag.BY_SCENES in row.tags:
                continue
            if row.next_state == _FIRST_HOMING[profile] and row.state != row.next_state:
                keep = tuple(a for a in row.actions if a.split(":")[0] in _BOOKKEEPING)
                row = T(row.state, row.condition, fallback, (*keep, *start))
            rows.append(row)
    elif ablation == "no-fallback":
        # lost, the animat scans on the spot again and again
        stranded = ("set_search:base", "reset:scan", "start:search_landmark")
        for row in forage.transitions:
            if row.next_state in _FALLBACK_ENTRY.values() and row.state != row.next_state:
                keep = tuple(a for a in row.actions if a in ("lost", "event:route_end"))
                row = T(row.state, row.condition, "homing_stranded", (*keep, *stranded))
            rows.append(row)
        rows += [
            T("homing_stranded", "at_base", "at_base", _REACHED_BASE),
            T(
                "homing_stranded",
                "base_seen",
                "homing_final",
                _P_TO_BASE if profile == "paper" else _TO_BASE,
            ),
            T(
                "homing_stranded",
                "later_back_scene_matched",
                "homing_go",
                ("keep_match:later", "follow_match", "start:go_around_landmark", "budget:around"),
                tags=_BY_SCENES,
            ),
            T("homing_stranded", "sub_finished", SAME_STATE, stranded),
        ]
        tags += _fallback("homing_stranded")
    else:
        raise ValueError(f"unknown ablation {ablation!r}; expected one of {', '.join(ABLATIONS)}")
    return {**automata, "forage": replace(forage, transitions=tuple(rows), state_tags=tags)}
