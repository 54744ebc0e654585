"""Reports for papers: tables, publication-quality figures and one offline HTML page.

Public names: :func:`write_report` (detects experiment / run / replay / sweep
directories), :func:`detect_kind`, the plot functions (each takes ``ax=None`` and returns
the figure), the Table 1 renderers and the shared style.
"""

from routetools.report.core import (
    ReportKind,
    ReportSummary,
    detect_kind,
    parse_formats,
    write_report,
)
from routetools.report.experiment import CATEGORY_COLOURS, plot_ablation, plot_success_by_world
from routetools.report.passes import has_pose
from routetools.report.replayplots import (
    plot_replay,
    plot_replay_map,
    plot_replay_scenes,
    plot_replay_scores,
)
from routetools.report.runmap import plot_run_map
from routetools.report.runseries import plot_compass, plot_sightings, plot_states
from routetools.report.style import FORMATS, OKABE_ITO, PALETTE, figure_style, save_figure
from routetools.report.sweepplots import plot_sweep
from routetools.report.tables import (
    latex_escape,
    parse_results,
    read_results,
    summary_document,
    table1_csv,
    table1_latex,
)

__all__ = [
    "CATEGORY_COLOURS",
    "FORMATS",
    "OKABE_ITO",
    "PALETTE",
    "ReportKind",
    "ReportSummary",
    "detect_kind",
    "figure_style",
    "has_pose",
    "latex_escape",
    "parse_formats",
    "parse_results",
    "plot_ablation",
    "plot_compass",
    "plot_replay",
    "plot_replay_map",
    "plot_replay_scenes",
    "plot_replay_scores",
    "plot_run_map",
    "plot_sightings",
    "plot_states",
    "plot_success_by_world",
    "plot_sweep",
    "read_results",
    "save_figure",
    "summary_document",
    "table1_csv",
    "table1_latex",
    "write_report",
]
