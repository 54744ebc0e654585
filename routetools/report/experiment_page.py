"""The report pages of an experiment (Table 1, the ablation, success by world) and of a
sensitivity study (its table and figure)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from routetools.errors import ReportError
from routetools.io.files import dump_json
from routetools.model.words import counted
from routetools.report.html import Page
from routetools.report.page_parts import ReportWriter, read_json

if TYPE_CHECKING:
    from routetools.model.outcome import AblationRow, Table1

__all__ = ["experiment_page", "sensitivity_page"]


def experiment_page(path: Path, writer: ReportWriter) -> Page:
    """The report of an experiment directory: Table 1, the ablation, success by world."""
    from routetools.model.outcome import (
        ablation_csv,
        ablation_markdown,
        ablation_table,
        table1,
        table1_markdown,
    )
    from routetools.report.experiment import plot_ablation, plot_success_by_world
    from routetools.report.tables import (
        read_results,
        summary_document,
        table1_csv,
        table1_latex,
    )

    every = read_results(path / "results.csv")
    if not every:
        raise ReportError(f"{path / 'results.csv'} has no runs; there is nothing to report.")
    ablations = ablation_table(every)
    # Table 1 and the headline figures are those of the first combination (as written
    # by sim experiment); the ablation table compares them all
    first = (ablations[0].profile, ablations[0].ablation)
    results = [r for r in every if (r.profile, r.ablation) == first]
    table = table1(results)
    writer.text("ablation.md", ablation_markdown(ablations))
    writer.text("ablation.csv", ablation_csv(ablations))
    writer.text("table1.md", table1_markdown(table))
    writer.text("table1.csv", table1_csv(table))
    writer.text("table1.tex", table1_latex(table))
    summary = summary_document(table, results)
    writer.text("summary.json", dump_json(summary))

    page = Page(f"Experiment report: {writer.shown.name}")
    page.paragraph(
        f"Source: {writer.shown}. {counted(table.experiments, 'run')} in "
        f"{counted(summary['worlds'], 'world')}, profile {first[0]}, ablation {first[1]}"
        + (
            f" (of {len(every)} runs in {len(ablations)} combinations)."
            if len(ablations) > 1
            else "."
        )
    )
    _table1_sections(page, table)
    _ablation_section(page, ablations)
    writer.figure(
        page,
        "ablation",
        "Return rate, full success and route share per profile and ablation (95% Wilson intervals)",
        lambda: plot_ablation(ablations),
    )
    page.heading("Success by world")
    writer.figure(
        page,
        "success_by_world",
        "Outcome categories per world",
        lambda: plot_success_by_world(results),
    )
    meta_path = path / "meta.json"
    if meta_path.is_file():
        meta = read_json(meta_path, "experiment meta")
        page.heading("Experiment settings (meta.json)")
        page.parts.append(
            "<pre>" + _escape(json.dumps(meta, indent=2, ensure_ascii=False)) + "</pre>"
        )
    return page


def _span(low: int, high: int) -> str:
    return str(low) if low == high else f"{low}-{high}"


def _escape(text: str) -> str:
    import html

    return html.escape(text)


def sensitivity_page(path: Path, writer: ReportWriter) -> Page:
    """The report of a sensitivity study: its table and figure."""
    from routetools.model.outcome import proportion_text
    from routetools.report.sensitivity import plot_sensitivity, proportion_of, read_sensitivity

    keys, rows = read_sensitivity(path / "sensitivity.csv")
    page = Page(f"Sensitivity study {writer.shown}")
    page.paragraph(
        f"{len(rows)} rows: every grid point of {', '.join(keys)} per ablation; each rate "
        "with its 95% Wilson interval and the two-sided Fisher exact p against ablation "
        "none at the same grid point (same worlds and seeds)."
    )

    def rate(row: dict[str, str], stem: str) -> str:
        return proportion_text(proportion_of(row, stem))

    def p(text: str) -> str:
        return f"{float(text):.3g}" if text else "-"

    page.heading("Table")
    page.table(
        (*keys, "ablation", "runs", "return rate", "p", "full success", "p", "scenes share"),
        [
            (
                *(row[k] for k in keys),
                row["ablation"],
                row["runs"],
                rate(row, "return_rate"),
                p(row["return_rate_fisher_p"]),
                rate(row, "full_success"),
                p(row["full_success_fisher_p"]),
                rate(row, "scenes_share"),
            )
            for row in rows
        ],
    )
    page.paragraph("Also as sensitivity.csv and sensitivity.md in the study's directory.")
    writer.figure(
        page,
        "sensitivity",
        f"Return rate and full success against {keys[0]}, one line per ablation (95% "
        "Wilson bands); dashed: the paper's 93% and 84%",
        lambda: plot_sensitivity(keys, rows),
    )
    return page


def _table1_sections(page: Page, table: Table1) -> None:
    """The headline figures and Table 1."""
    from routetools.model.outcome import CATEGORY_TEXT

    page.heading("Headline figures")
    rows = []
    for name, p in (
        ("return rate", table.return_rate),
        ("full-success rate", table.full_success_rate),
        ("route share", table.route_share),
        ("scenes share", table.scenes_share),
    ):
        value = "n/a" if p.total == 0 else f"{p.value:.1%}"
        interval = "n/a" if p.total == 0 else f"{p.ci_low:.1%} - {p.ci_high:.1%}"
        rows.append((name, value, p.successes, p.total, interval))
    page.table(("figure", "value", "successes", "of", "95% CI (Wilson)"), rows)
    page.paragraph(
        "All leave out never_found runs. Return rate: returned round trips over round "
        "trips that returned or not; full-success rate: runs full or full_late; route "
        "share: returned round trips that came home by the route (no fallback) over "
        "returned round trips; scenes share: returned round trips whose homing matched the "
        "reverse route's last scene before the base came into view, over returned round "
        "trips."
    )
    page.heading("Table 1")
    page.table(
        ("experiments", "outcome", "passes", "round trips", "not returned", "returned round trips"),
        [
            (
                row.experiments,
                f"{CATEGORY_TEXT[row.category]} ({row.category.value})",
                _span(row.passes_min, row.passes_max) if row.experiments else "-",
                _span(row.round_trips_min, row.round_trips_max) if row.experiments else "-",
                row.not_returned,
                row.returned,
            )
            for row in table.rows
        ],
    )
    page.paragraph("Also as table1.md, table1.csv and table1.tex (booktabs, ready to \\input).")


def _ablation_section(page: Page, ablations: Sequence[AblationRow]) -> None:
    """The ablation table: the rates of every profile and ablation."""
    from routetools.model.outcome import proportion_text

    page.heading("Ablation")
    page.table(
        (
            "profile",
            "ablation",
            "runs",
            "return rate",
            "full success",
            "route share",
            "scenes share",
        ),
        [
            (
                row.profile,
                row.ablation,
                row.runs,
                *(
                    proportion_text(p)
                    for p in (
                        row.return_rate,
                        row.full_success_rate,
                        row.route_share,
                        row.scenes_share,
                    )
                ),
            )
            for row in ablations
        ],
    )
    page.paragraph("Also as ablation.md and ablation.csv; intervals are 95% Wilson.")
