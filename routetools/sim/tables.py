"""The animat's control system as transition tables (three levels, as in the paper).

Level 1, basic automata: ``move``, ``turn``, ``stop``, ``service``.
Level 2, meta-automata: ``move_on_bearing``, ``go_around_landmark``, ``go_around_obstacle``,
``search_landmark``, ``turn_to_heading``, ``rest``.
Level 3, the meta-meta-automaton ``forage``: scout, homing and forager behaviour.

The tables name conditions and actions; :mod:`routetools.sim.controller` defines them.
Changing behaviour means editing these rows, not the engine.
"""

from __future__ import annotations

from dataclasses import replace

from routetools.sim.automata import ANY_STATE, SAME_STATE, Automaton, Level, Transition

T = Transition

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
        T("bumped", "always", SAME_STATE, ("turn",)),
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

MOVE_ON_BEARING = Automaton(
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
GO_AROUND_LANDMARK = Automaton(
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
        T("scan", "target_in_view", "done", ("basic:stop",)),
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

# -- level 3 ---------------------------------------------------------------------------

_HOME = ("begin_pass:homing", "start:turn_to_heading")
_TO_HOME = ("set_goal:home", "start:move_on_bearing")
_TO_BASE = ("set_goal:base", "start:move_on_bearing")
_REACHED_BASE = ("event:reached_base", "end_pass")
_TO_RESOURCE = ("set_goal:resource", "start:move_on_bearing")

FORAGE = Automaton(
    name="forage",
    level=Level.BEHAVIOUR,
    initial="scout_look",
    finals=("finished",),
    transitions=(
        T(ANY_STATE, "obstacle_ahead", SAME_STATE, ("push:go_around_obstacle",)),
        # scout: memorise a scene per segment, pass its reference, search for the resource
        T("scout_look", "resource_seen", "scout_to_resource", ("memorise_scene", *_TO_RESOURCE)),
        T("scout_look", "search_too_long", "homing_orient",
          ("event:search_failed", "end_pass", *_HOME)),
        T("scout_look", "reference_available", "scout_go",
          ("memorise_scene", "start:go_around_landmark")),
        T("scout_look", "always", "scout_scan", ("set_search:new", "start:search_landmark")),
        T("scout_scan", "resource_seen", "scout_look", ()),
        T("scout_scan", "sub_done", "scout_look", ()),
        T("scout_scan", "sub_failed&can_relax", "scout_look", ("relax",)),
        T("scout_scan", "sub_failed", "homing_orient", ("event:search_failed", "end_pass", *_HOME)),
        T("scout_go", "resource_seen", "scout_look", ("close_scene",)),
        T("scout_go", "sub_finished", "scout_look", ("close_scene",)),
        T("scout_to_resource", "at_resource", "homing_orient",
          ("close_scene", "event:reached_resource", "end_pass", *_HOME)),
        T("scout_to_resource", "sub_finished", "scout_look", ("close_scene",)),
        # homing: the reverse route scene by scene (turn to the scene's compass reading,
        # match it, go around its reference landmark); the base scene ends it. Lost (a
        # full scan finds neither the scene nor the next), it heads to where the base
        # should be by path integration and rejoins the route when a later scene matches.
        T("homing_orient", "at_base", "at_base", _REACHED_BASE),
        T("homing_orient", "base_seen", "homing_final", _TO_BASE),
        T("homing_orient", "sub_finished", "homing_match", ()),
        T("homing_match", "at_base", "at_base", _REACHED_BASE),
        T("homing_match", "base_seen", "homing_final", _TO_BASE),
        T("homing_match", "!back_route_left", "homing_vector",
          ("event:route_end", *_TO_HOME)),
        T("homing_match", "back_scene_matched", "homing_go",
          ("note_match", "start:go_around_landmark")),
        T("homing_match", "always", "homing_scan", ("set_search:back", "start:search_landmark")),
        T("homing_scan", "at_base", "at_base", _REACHED_BASE),
        T("homing_scan", "base_seen", "homing_final", _TO_BASE),
        T("homing_scan", "sub_done", "homing_go", ("note_match", "start:go_around_landmark")),
        T("homing_scan", "sub_failed", "homing_vector", ("event:lost", *_TO_HOME)),
        T("homing_go", "at_base", "at_base", _REACHED_BASE),
        T("homing_go", "base_seen", "homing_final", _TO_BASE),
        T("homing_go", "sub_done", "homing_orient", ("next_back_scene", "start:turn_to_heading")),
        T("homing_go", "sub_failed", "homing_scan", ("set_search:back", "start:search_landmark")),
        # the fallback: the home vector, watching for a later scene of the route
        T("homing_vector", "at_base", "at_base", _REACHED_BASE),
        T("homing_vector", "base_seen", "homing_final", _TO_BASE),
        T("homing_vector", "later_back_scene_matched", "homing_go",
          ("note_match", "start:go_around_landmark")),
        T("homing_vector", "sub_finished", "homing_search",
          ("set_search:base", "start:search_landmark")),
        T("homing_final", "at_base", "at_base", _REACHED_BASE),
        T("homing_final", "sub_finished", "homing_vector", _TO_HOME),
        T("homing_search", "at_base", "at_base", _REACHED_BASE),
        T("homing_search", "sub_done", "homing_final", _TO_BASE),
        T("homing_search", "sub_failed", "homing_spiral",
          ("set_goal:spiral", "start:move_on_bearing")),
        # not in view from where it should be: a square spiral around that place,
        # scanning for the base at every corner (as a lost ant searches for its nest)
        T("homing_spiral", "at_base", "at_base", _REACHED_BASE),
        T("homing_spiral", "base_seen", "homing_final", _TO_BASE),
        T("homing_spiral", "later_back_scene_matched", "homing_go",
          ("note_match", "start:go_around_landmark")),
        T("homing_spiral", "sub_finished", "homing_search",
          ("set_search:base", "start:search_landmark")),
        # at the base: finish, repeat the route, or rest and search again
        T("at_base", "task_done", "finished", ("finish",)),
        T("at_base", "route_known", "forager_orient",
          ("begin_pass:forager", "start:turn_to_heading")),
        T("at_base", "always", "resting", ("start:rest",)),
        T("resting", "sub_finished", "scout_orient",
          ("begin_pass:scout", "set_heading:search", "start:turn_to_heading")),
        T("scout_orient", "sub_finished", "scout_look", ()),
        # forager: repeat the direct route scene by scene
        T("forager_orient", "sub_finished", "forager_match", ()),
        T("forager_match", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T("forager_match", "scene_matched", "forager_go",
          ("event:scene_matched", "start:go_around_landmark")),
        T("forager_match", "always", "forager_search",
          ("set_search:scene", "start:search_landmark")),
        T("forager_search", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T("forager_search", "sub_done", "forager_go",
          ("event:scene_matched", "start:go_around_landmark")),
        T("forager_search", "sub_failed&lost_budget", "forager_probe",
          ("event:lost", "set_goal:next_place", "start:move_on_bearing")),
        T("forager_search", "sub_failed", "homing_orient",
          ("event:search_failed", "end_pass", *_HOME)),
        T("forager_probe", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T("forager_probe", "sub_finished", "forager_orient", ("start:turn_to_heading",)),
        T("forager_go", "resource_seen", "forager_to_resource", _TO_RESOURCE),
        T("forager_go", "sub_done", "forager_orient", ("next_scene", "start:turn_to_heading")),
        T("forager_go", "sub_failed", "forager_search",
          ("set_search:scene", "start:search_landmark")),
        T("forager_to_resource", "at_resource", "homing_orient",
          ("event:reached_resource", "end_pass", *_HOME)),
        T("forager_to_resource", "sub_finished", "forager_match", ()),
    ),
    description="Scout, homing and forager behaviour: the foraging task.",
)

AUTOMATA: dict[str, Automaton] = {
    a.name: a
    for a in (
        FORAGE,
        MOVE_ON_BEARING,
        GO_AROUND_LANDMARK,
        GO_AROUND_OBSTACLE,
        SEARCH_LANDMARK,
        TURN_TO_HEADING,
        REST,
        MOVE,
        TURN,
        STOP,
        SERVICE,
    )
}
"""Every automaton by name, the behaviour first."""


def without_reverse_route() -> dict[str, Automaton]:
    """An ablation: the shipped tables with homing's reverse-route rows taken out.

    After its first turn the homing animat then goes by the home vector only (and the base
    in view, and the spiral search), which measures what the reverse route contributes
    (``benchmarks/bench_sim.py``).
    """
    rows = []
    for row in FORAGE.transitions:
        if row.state == "homing_orient" and row.condition == "sub_finished":
            row = Transition(row.state, row.condition, "homing_vector",
                             ("set_goal:home", "start:move_on_bearing"))
        if "back_scene" not in row.condition:
            rows.append(row)
    return {**AUTOMATA, "forage": replace(FORAGE, transitions=tuple(rows))}
