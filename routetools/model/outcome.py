"""Outcomes of foraging runs and the paper's Table 1, counted the way ``method.md`` decides.

A *pass* is one leg (base -> out, or out -> base). A *round trip* is an outbound leg and the
return that follows it, whether or not the outbound leg found the resource; it is
``returned`` when it ended at the base. Pure functions only; files are written elsewhere.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass


class Category(enum.StrEnum):
    """Outcome categories; the first five are the rows of the paper's Table 1."""

    FULL = "full"
    FULL_LATE = "full_late"
    REPEAT_LOST = "repeat_lost"
    REPEAT_FAILED_RETURNED = "repeat_failed_returned"
    NEVER_FOUND = "never_found"
    NOT_RETURNED = "not_returned"
    REPEAT_FOUND_NOT_RETURNED = "repeat_found_not_returned"
    FOUND_ONCE = "found_once"
    LOST_SEARCHING = "lost_searching"


CATEGORY_TEXT: dict[Category, str] = {
    Category.FULL: "found resource, returned, went a 2nd time, returned",
    Category.FULL_LATE: "found resource not at once, returned, went a 2nd time, returned",
    Category.REPEAT_LOST: (
        "found, returned, went again, did not find the resource, did not return"
    ),
    Category.REPEAT_FAILED_RETURNED: "found, returned, 2nd time did not find but returned",
    Category.NEVER_FOUND: "did not find the resource, returned, searched again and again",
    Category.NOT_RETURNED: "found the resource but never got back",
    Category.REPEAT_FOUND_NOT_RETURNED: "found, returned, found again but did not return",
    Category.FOUND_ONCE: "found, returned, no time left to go again",
    Category.LOST_SEARCHING: "did not find the resource and did not return from a search",
}
"""The outcome column of Table 1 for each category."""

PAPER_ROWS: tuple[Category, ...] = (
    Category.FULL,
    Category.FULL_LATE,
    Category.REPEAT_LOST,
    Category.REPEAT_FAILED_RETURNED,
    Category.NEVER_FOUND,
)


@dataclass(frozen=True, slots=True)
class RoundTrip:
    """One outbound leg and the return that follows it.

    ``returned`` is False also when the run ended (ticks ran out) before the return ended.
    """

    found: bool
    returned: bool
    by_route: bool = False
    """The return reached the base without a fallback (scene following, then the base seen)."""
    by_scenes: bool = False
    """The return matched its reverse route's last scene before the base came into view."""


def classify(trips: Sequence[RoundTrip]) -> Category:
    """The outcome category of a run from its round trips, in order.

    The first trip that found the resource and returned is the *task* trip; the trip after
    it is the repeat by the memorised route. Trips before the task trip are failed searches.
    """
    task = next((i for i, trip in enumerate(trips) if trip.found and trip.returned), None)
    if task is None:
        if any(trip.found for trip in trips):
            return Category.NOT_RETURNED
        if all(trip.returned for trip in trips):
            return Category.NEVER_FOUND
        return Category.LOST_SEARCHING
    if task + 1 >= len(trips):
        return Category.FOUND_ONCE
    repeat = trips[task + 1]
    if repeat.found and repeat.returned:
        return Category.FULL if task == 0 else Category.FULL_LATE
    if repeat.found:
        return Category.REPEAT_FOUND_NOT_RETURNED
    if repeat.returned:
        return Category.REPEAT_FAILED_RETURNED
    return Category.REPEAT_LOST


@dataclass(frozen=True, slots=True)
class RunResult:
    """One row of ``results.csv``."""

    world: str
    run: int
    seed: int
    heading_deg: float
    category: Category
    passes: int
    round_trips: int
    returned: int
    not_returned: int
    ticks: int
    profile: str = "paper"
    ablation: str = "none"
    returned_by_route: int = 0
    fallback_ticks: int = 0
    returned_by_scenes: int = 0


RESULT_COLUMNS = (
    "world",
    "run",
    "seed",
    "heading",
    "category",
    "passes",
    "round_trips",
    "returned",
    "not_returned",
    "ticks",
    "profile",
    "ablation",
    "returned_by_route",
    "fallback_ticks",
    "returned_by_scenes",
)
"""Column names of ``results.csv``, in order (``heading`` holds ``heading_deg``)."""


@dataclass(frozen=True, slots=True)
class TableRow:
    """One row of Table 1: a category with its counts over the runs in it."""

    category: Category
    experiments: int
    passes_min: int
    passes_max: int
    round_trips_min: int
    round_trips_max: int
    not_returned: int
    returned: int


@dataclass(frozen=True, slots=True)
class Proportion:
    """A fraction with its 95% Wilson score interval."""

    successes: int
    total: int
    value: float
    ci_low: float
    ci_high: float


@dataclass(frozen=True, slots=True)
class Table1:
    """Table 1 and its two headline figures."""

    rows: tuple[TableRow, ...]
    experiments: int
    return_rate: Proportion
    full_success_rate: Proportion
    route_share: Proportion
    """Returned round trips that came home by the route (no fallback), of those returned."""
    scenes_share: Proportion
    """Returned round trips whose homing matched the reverse route's last scene before the
    base came into view, of those returned."""


def wilson_interval(successes: int, total: int, z: float = 1.959963984540054) -> Proportion:
    """The proportion ``successes / total`` with its Wilson score interval (95% by default).

    With ``total == 0`` the value is NaN and the interval is [0, 1]. The interval always
    contains the value: at ``0/n`` its lower end is exactly 0 and at ``n/n`` its upper end
    exactly 1, as in exact arithmetic (rounding would otherwise leave ``1 - 1e-16`` below 1).
    """
    if total == 0:
        return Proportion(successes, total, math.nan, 0.0, 1.0)
    p = successes / total
    denominator = 1.0 + z * z / total
    centre = (p + z * z / (2 * total)) / denominator
    half = z * math.sqrt(p * (1 - p) / total + z * z / (4 * total * total)) / denominator
    low = 0.0 if successes == 0 else min(p, max(0.0, centre - half))
    high = 1.0 if successes == total else max(p, min(1.0, centre + half))
    return Proportion(successes, total, p, low, high)


def table1(results: Sequence[RunResult]) -> Table1:
    """Aggregate run results into Table 1 (paper rows first, then any other category seen).

    Return rate = sum(returned) / sum(returned + not_returned) over runs not
    ``never_found``; full-success rate = runs ``full`` or ``full_late`` over runs not
    ``never_found``; route share = sum(returned_by_route) / sum(returned) over the same runs,
    and scenes share = sum(returned_by_scenes) / sum(returned).
    """
    seen = {r.category for r in results}
    order = [*PAPER_ROWS, *(c for c in Category if c not in PAPER_ROWS and c in seen)]
    rows = []
    for category in order:
        members = [r for r in results if r.category is category]
        if not members and category not in PAPER_ROWS:
            continue
        rows.append(
            TableRow(
                category=category,
                experiments=len(members),
                passes_min=min((r.passes for r in members), default=0),
                passes_max=max((r.passes for r in members), default=0),
                round_trips_min=min((r.round_trips for r in members), default=0),
                round_trips_max=max((r.round_trips for r in members), default=0),
                not_returned=sum(r.not_returned for r in members),
                returned=sum(r.returned for r in members),
            )
        )
    solvable = [r for r in results if r.category is not Category.NEVER_FOUND]
    returned = sum(r.returned for r in solvable)
    attempted = sum(r.returned + r.not_returned for r in solvable)
    full = sum(r.category in (Category.FULL, Category.FULL_LATE) for r in solvable)
    return Table1(
        rows=tuple(rows),
        experiments=len(results),
        return_rate=wilson_interval(returned, attempted),
        full_success_rate=wilson_interval(full, len(solvable)),
        route_share=wilson_interval(sum(r.returned_by_route for r in solvable), returned),
        scenes_share=wilson_interval(sum(r.returned_by_scenes for r in solvable), returned),
    )


def _span(low: int, high: int) -> str:
    return str(low) if low == high else f"{low}-{high}"


def table1_markdown(table: Table1) -> str:
    """Table 1 as Markdown, with the headline figures below it."""
    lines = [
        "| experiments | outcome | passes | round trips | not returned | returned round trips |",
        "|---|---|---|---|---|---|",
    ]
    for row in table.rows:
        span = row.experiments > 0
        lines.append(
            f"| {row.experiments} | {CATEGORY_TEXT[row.category]} (`{row.category.value}`) | "
            f"{_span(row.passes_min, row.passes_max) if span else '-'} | "
            f"{_span(row.round_trips_min, row.round_trips_max) if span else '-'} | "
            f"{row.not_returned} | {row.returned} |"
        )
    lines.append("")
    lines.append(f"Experiments: {table.experiments}.")
    lines.append(_headline("Return rate", table.return_rate, "round trips", "ended at the base"))
    lines.append(
        _headline("Full-success rate", table.full_success_rate, "runs", "were full or full_late")
    )
    lines.append(
        _headline(
            "Route share",
            table.route_share,
            "returned round trips",
            "came home by the route, without a fallback",
        )
    )
    lines.append(
        _headline(
            "Scenes share",
            table.scenes_share,
            "returned round trips",
            "matched the reverse route's last scene before the base came into view",
        )
    )
    lines.append("(All four leave out the `never_found` runs; intervals are 95% Wilson.)")
    return "\n".join(lines) + "\n"


def _headline(name: str, p: Proportion, of: str, what: str) -> str:
    if p.total == 0:
        return f"{name}: n/a (no {of} to count)."
    return (
        f"{name}: {p.value:.1%} ({p.successes} of {p.total} {of} {what}; "
        f"95% CI {p.ci_low:.1%}-{p.ci_high:.1%})."
    )


@dataclass(frozen=True, slots=True)
class AblationRow:
    """The headline figures of one combination of profile and ablation."""

    profile: str
    ablation: str
    runs: int
    return_rate: Proportion
    full_success_rate: Proportion
    route_share: Proportion
    scenes_share: Proportion


def ablation_table(results: Sequence[RunResult]) -> tuple[AblationRow, ...]:
    """One row per (profile, ablation) in the order they first occur in ``results``, with
    return rate, full-success rate and route share counted as in :func:`table1`."""
    order: list[tuple[str, str]] = []
    for r in results:
        if (r.profile, r.ablation) not in order:
            order.append((r.profile, r.ablation))
    rows = []
    for profile, ablation in order:
        members = [r for r in results if (r.profile, r.ablation) == (profile, ablation)]
        table = table1(members)
        rows.append(
            AblationRow(
                profile,
                ablation,
                len(members),
                table.return_rate,
                table.full_success_rate,
                table.route_share,
                table.scenes_share,
            )
        )
    return tuple(rows)


def proportion_text(p: Proportion) -> str:
    """``value (successes/total; low-high)`` with the 95% Wilson interval, ``n/a`` when
    there is nothing to count."""
    if p.total == 0:
        return "n/a"
    return f"{p.value:.1%} ({p.successes}/{p.total}; {p.ci_low:.1%}-{p.ci_high:.1%})"


def ablation_markdown(rows: Sequence[AblationRow]) -> str:
    """The ablation table as Markdown (each figure with its 95% Wilson interval)."""
    lines = [
        "| profile | ablation | runs | return rate | full success | route share | scenes share |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        lines.append(
            f"| {row.profile} | {row.ablation} | {row.runs} | {proportion_text(row.return_rate)} | "
            f"{proportion_text(row.full_success_rate)} | {proportion_text(row.route_share)} | "
            f"{proportion_text(row.scenes_share)} |"
        )
    lines.append("")
    lines.append(
        "Return rate: returned / all round trips; full success: `full` or `full_late` runs; "
        "route share: returned round trips that came home by the route, without a fallback, "
        "of those returned; scenes share: returned round trips whose homing matched the "
        "reverse route's last scene before the base came into view, of those returned. "
        "All over the runs not `never_found`; intervals are 95% Wilson."
    )
    return "\n".join(lines) + "\n"


HEADLINE_STEMS = ("return_rate", "full_success", "route_share", "scenes_share")
"""The headline proportions of a row of figures, as the stems of their CSV columns."""

PROPORTION_PARTS = ("successes", "total", "value", "ci95_low", "ci95_high")
"""The CSV columns of one proportion, after its stem (``return_rate_successes``, ...)."""

HEADLINE_COLUMNS = tuple(f"{name}_{part}" for name in HEADLINE_STEMS for part in PROPORTION_PARTS)
"""The CSV columns of the headline proportions."""

ABLATION_COLUMNS = ("profile", "ablation", "runs", *HEADLINE_COLUMNS)
"""Column names of ``ablation.csv``."""


def proportion_cells(p: Proportion) -> list[str]:
    """The CSV cells of a proportion, as :data:`PROPORTION_PARTS` (value and interval
    empty when there is nothing to count)."""
    if p.total == 0:
        return [str(p.successes), "0", "", "", ""]
    return [str(p.successes), str(p.total), f"{p.value:.6f}", f"{p.ci_low:.6f}", f"{p.ci_high:.6f}"]


def headline_cells(row: AblationRow) -> list[str]:
    """The CSV cells of a row's headline proportions, as :data:`HEADLINE_COLUMNS`."""
    return [
        cell
        for p in (row.return_rate, row.full_success_rate, row.route_share, row.scenes_share)
        for cell in proportion_cells(p)
    ]


def ablation_csv(rows: Sequence[AblationRow]) -> str:
    """The ablation table as CSV (columns :data:`ABLATION_COLUMNS`; empty value when n/a)."""
    lines = [",".join(ABLATION_COLUMNS)]
    for row in rows:
        lines.append(
            ",".join(
                [
                    row.profile,
                    row.ablation,
                    str(row.runs),
                    *headline_cells(row),
                ]
            )
        )
    return "\n".join(lines) + "\n"
