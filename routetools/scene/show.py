"""A route as a readable table: scenes, ticks, headings, landmarks, categories, reference."""

from __future__ import annotations

from rich.table import Table

from routetools.model import Route
from routetools.scene.config import SceneConfig
from routetools.scene.observe import landmark_bearing, landmark_label


def route_rows(route: Route, config: SceneConfig) -> list[tuple[str, ...]]:
    """One row per landmark: scene, ticks, heading, compass, landmark, ids, direction,
    distance, reference (the scene columns are filled on the scene's first row only)."""
    rows: list[tuple[str, ...]] = []
    for s_index, scene in enumerate(route.scenes):
        for l_index, landmark in enumerate(scene.landmarks):
            where = landmark_bearing(landmark)
            if where is None:
                direction = distance = "-"
            else:
                direction = f"{config.direction_category(where.dir_deg)} ({where.dir_deg:+.0f})"
                distance = f"{config.distance_category(where.dist_cells)} ({where.dist_cells:.1f})"
            kinds = sorted({obj.kind.value for obj in landmark.objects})
            ids = landmark_label(landmark)
            if kinds != ["landmark"]:
                ids += f" {'/'.join(kinds)}"
            reference = "" if landmark.bypass is None else f"REF bypass {landmark.bypass.value}"
            first = l_index == 0
            rows.append(
                (
                    str(s_index) if first else "",
                    f"{scene.t_start_tick}-{scene.t_end_tick}" if first else "",
                    f"{scene.heading_deg:.1f}" if first else "",
                    f"{scene.compass_deg:.1f}" if first else "",
                    str(l_index),
                    ids,
                    direction,
                    distance,
                    reference,
                )
            )
    return rows


COLUMNS = (
    "scene",
    "ticks",
    "heading",
    "compass",
    "lm",
    "ids",
    "direction (deg)",
    "distance (cells)",
    "reference",
)


def format_route_table(route: Route, config: SceneConfig) -> Table:
    """A rich table of the route (print it with a rich console)."""
    table = Table(
        title=f"{route.kind.value} route to the {route.goal.value}: {len(route.scenes)} scenes",
        show_lines=False,
    )
    for name in COLUMNS:
        right = name in ("scene", "heading", "compass", "lm")
        table.add_column(name, justify="right" if right else "left")
    previous_scene = None
    for row in route_rows(route, config):
        if row[0] and previous_scene is not None:
            table.add_section()
        if row[0]:
            previous_scene = row[0]
        table.add_row(*row)
    return table


def format_route_text(route: Route, config: SceneConfig) -> str:
    """The same table as plain tab-separated text (for scripts and tests)."""
    lines = ["\t".join(COLUMNS)]
    lines += ["\t".join(row) for row in route_rows(route, config)]
    return "\n".join(lines) + "\n"
