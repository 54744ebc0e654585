"""Table 1 files and the summary checked against a results.csv counted by hand."""

from __future__ import annotations

import csv
import json

import pytest
from typer.testing import CliRunner

from routetools.cli.main import app
from routetools.errors import ReportError
from routetools.model.outcome import table1
from routetools.report import latex_escape, parse_results, summary_document
from tests.factories.report import RESULT_ROWS, Z, results_csv, wilson_by_quadratic

runner = CliRunner()

# Hand count of RESULT_ROWS (8 runs):
#   full: w1/0, w1/1, w10/1 -> 3 runs, 4 passes, 2 round trips, 0 not returned, 6 returned
#   full_late: w2/0 (6, 3, 3), w2/2 (8, 4, 4) -> 2 runs, passes 6-8, trips 3-4, 0, 7
#   repeat_lost: w1/2 -> 1, 3, 2, 1 not returned, 1 returned
#   repeat_failed_returned: w10/0 -> 1, 3, 2, 0, 2
#   never_found: w2/1 -> 1, 14, 7, 0, 7
# Without never_found: returned 6 + 7 + 1 + 2 = 16 of 16 + 1 = 17 round trips;
# full or full_late: 5 of 7 runs.
EXPECTED_CSV = [
    ["3", "full", "4", "4", "2", "2", "0", "6"],
    ["2", "full_late", "6", "8", "3", "4", "0", "7"],
    ["1", "repeat_lost", "3", "3", "2", "2", "1", "1"],
    ["1", "repeat_failed_returned", "3", "3", "2", "2", "0", "2"],
    ["1", "never_found", "14", "14", "7", "7", "0", "7"],
]


def make_report(experiment_dir, tmp_path, *extra):
    out = tmp_path / "report"
    result = runner.invoke(
        app, ["report", str(experiment_dir), "-o", str(out), "-q", *extra], catch_exceptions=False
    )
    assert result.exit_code == 0, result.output
    return out


def test_table1_csv_matches_the_hand_count(experiment_dir, tmp_path):
    out = make_report(experiment_dir, tmp_path)
    rows = list(csv.reader((out / "table1.csv").open()))
    assert rows[0] == [
        "experiments",
        "category",
        "outcome",
        "passes_min",
        "passes_max",
        "round_trips_min",
        "round_trips_max",
        "not_returned",
        "returned",
    ]
    assert [[r[0], r[1], *r[3:]] for r in rows[1:]] == EXPECTED_CSV
    assert rows[1][2] == "found resource, returned, went a 2nd time, returned"


def test_summary_json_has_fractions_and_wilson_intervals(experiment_dir, tmp_path):
    out = make_report(experiment_dir, tmp_path)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["experiments"] == 8
    rr, fs = summary["return_rate"], summary["full_success_rate"]
    assert (rr["successes"], rr["total"]) == (16, 17)
    assert rr["value"] == pytest.approx(16 / 17)
    low, high = wilson_by_quadratic(16, 17)
    assert rr["ci95_low"] == pytest.approx(low, abs=1e-12)
    assert rr["ci95_high"] == pytest.approx(high, abs=1e-12)
    assert (fs["successes"], fs["total"]) == (5, 7)
    assert fs["value"] == pytest.approx(5 / 7)
    low, high = wilson_by_quadratic(5, 7)
    assert (fs["ci95_low"], fs["ci95_high"]) == (pytest.approx(low), pytest.approx(high))
    assert summary["categories"] == {
        "full": 3,
        "full_late": 2,
        "repeat_lost": 1,
        "repeat_failed_returned": 1,
        "never_found": 1,
    }
    assert summary["worlds"] == 3


def test_table1_tex_is_booktabs_with_the_hand_counted_cells(experiment_dir, tmp_path):
    tex = (make_report(experiment_dir, tmp_path) / "table1.tex").read_text()
    lines = tex.splitlines()
    assert "\\begin{tabularx}{\\linewidth}{r>{\\raggedright\\arraybackslash}Xcccr}" in lines
    for rule in ("\\toprule", "\\midrule", "\\bottomrule", "\\end{tabularx}"):
        assert rule in lines
    assert lines.index("\\toprule") < lines.index("\\midrule") < lines.index("\\bottomrule")
    assert "3 & found resource, returned, went a 2nd time, returned & 4 & 2 & 0 & 6 \\\\" in lines
    assert (
        "2 & found resource not at once, returned, went a 2nd time, returned & 6--8 & "
        "3--4 & 0 & 7 \\\\"
    ) in lines
    assert "% Return rate: 94.1\\% (16/17; 95\\% CI" in tex
    assert "_" not in tex.replace("\\_", "")  # nothing unescaped


def test_table1_md_rows(experiment_dir, tmp_path):
    md = (make_report(experiment_dir, tmp_path) / "table1.md").read_text()
    assert (
        "| 2 | found resource not at once, returned, went a 2nd time, returned "
        "(`full_late`) | 6-8 | 3-4 | 0 | 7 |"
    ) in md
    assert "Return rate: 94.1% (16 of 17 round trips" in md


def test_latex_escape_of_every_special_character():
    assert latex_escape("a_b & 50% #1 {x} $y ~ ^ \\") == (
        "a\\_b \\& 50\\% \\#1 \\{x\\} \\$y \\textasciitilde{} \\textasciicircum{} \\textbackslash{}"
    )


def test_results_parser_reads_the_columns():
    results = parse_results(results_csv(), "results.csv")
    assert len(results) == len(RESULT_ROWS)
    assert results[5].world == "w2" and results[5].passes == 8 and results[5].heading_deg == 144


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("world,run\nw1,0\n", "expected exactly 'world,run,seed"),
        (results_csv([("w1", 0, 1, 0.0, "great", 4, 2, 2, 0, 1)]), "category 'great'"),
        (results_csv([("w1", 0, 1, 0.0, "full", "x", 2, 2, 0, 1)]), "'passes' must hold"),
        (results_csv([("w1", 0, 1, 0.0, "full", 4, 2, 2, 1, 1)]), "exceeds round_trips"),
        ("", "is empty"),
    ],
)
def test_bad_results_are_one_sentence_errors(tmp_path, text, message):
    with pytest.raises(ReportError, match=message):
        parse_results(text, "results.csv")
    exp = tmp_path / "exp"
    exp.mkdir()
    (exp / "results.csv").write_text(text)
    result = runner.invoke(app, ["report", str(exp), "-o", str(tmp_path / "out")])
    assert result.exit_code == 1
    assert result.output.startswith("error: ") and "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


# The paper's 50 simulated experiments (10 layouts x 5 runs), written out by hand so that
# the paper's Table 1 sums come out: 70 + 12 + 5 + 7 = 94 returned and 0 + 0 + 5 + 2 = 7
# not returned round trips outside never_found (94 / 101 = 93%), and 35 + 3 = 38 full
# successes of the 45 runs that are not never_found (84%). Round trips are counted the way
# method.md decides (a repeat_lost run has 2: one returned, one not).
PAPER_GROUPS = [
    # (category, [(passes, round_trips, returned, not_returned), ...])
    ("full", [(4, 2, 2, 0)] * 35),
    ("full_late", [(6, 3, 3, 0), (6, 3, 3, 0), (12, 6, 6, 0)]),
    ("repeat_lost", [(3, 2, 1, 1)] * 5),
    ("repeat_failed_returned", [(10, 5, 4, 1), (8, 4, 3, 1)]),
    (
        "never_found",
        [(14, 7, 7, 0), (48, 24, 24, 0), (40, 20, 19, 1), (40, 20, 19, 1), (36, 18, 18, 0)],
    ),
]


def paper_rows():
    rows = []
    number = 0
    for category, runs in PAPER_GROUPS:
        for passes, trips, returned, lost in runs:
            world, run = f"cfg{number // 5 + 1:02d}", number % 5
            rows.append(
                (world, run, number, 72.0 * run, category, passes, trips, returned, lost, 20000)
            )
            number += 1
    return rows


def test_the_papers_table_1_and_headline_figures(tmp_path):
    rows = paper_rows()
    assert len(rows) == 50
    exp = tmp_path / "paper"
    exp.mkdir()
    (exp / "results.csv").write_text(results_csv(rows))
    out = make_report(exp, tmp_path)
    table = [r for r in csv.reader((out / "table1.csv").open())][1:]
    assert [[r[0], r[1], *r[3:]] for r in table] == [
        ["35", "full", "4", "4", "2", "2", "0", "70"],
        ["3", "full_late", "6", "12", "3", "6", "0", "12"],
        ["5", "repeat_lost", "3", "3", "2", "2", "5", "5"],
        ["2", "repeat_failed_returned", "8", "10", "4", "5", "2", "7"],
        ["5", "never_found", "14", "48", "7", "24", "2", "87"],
    ]
    summary = json.loads((out / "summary.json").read_text())
    rr, fs = summary["return_rate"], summary["full_success_rate"]
    assert (rr["successes"], rr["total"]) == (94, 101)
    assert round(100 * rr["value"]) == 93  # the paper's "about 93%"
    assert (fs["successes"], fs["total"]) == (38, 45)
    assert round(100 * fs["value"]) == 84  # the paper's 84%
    for got, (k, n) in ((rr, (94, 101)), (fs, (38, 45))):
        low, high = wilson_by_quadratic(k, n)
        assert (got["ci95_low"], got["ci95_high"]) == (
            pytest.approx(low, abs=1e-12),
            pytest.approx(high, abs=1e-12),
        )
    assert summary["worlds"] == 10 and summary["experiments"] == 50
    assert summary["round_trips"] == 35 * 2 + 12 + 10 + 9 + 89
    tex = (out / "table1.tex").read_text()
    assert "35 & found resource, returned, went a 2nd time, returned & 4 & 2 & 0 & 70 \\\\" in tex
    assert "% Return rate: 93.1\\% (94/101; 95\\% CI" in tex
    assert "Full-success rate: 84.4% (38 of 45 runs" in (out / "table1.md").read_text()


def test_summary_intervals_at_the_edges(tmp_path):
    """All successes / none: Wilson bounds worked out by hand (z = 1.96): for k = n the
    interval is [n / (n + z^2), 1], for k = 0 it is [0, z^2 / (n + z^2)]."""
    rows = [("w1", r, r, 0.0, "full", 4, 2, 2, 0, 1) for r in range(3)]
    rows += [("w2", r, 10 + r, 0.0, "repeat_lost", 3, 2, 0, 2, 1) for r in range(2)]
    exp = tmp_path / "edge"
    exp.mkdir()
    (exp / "results.csv").write_text(results_csv(rows))
    summary = json.loads((make_report(exp, tmp_path) / "summary.json").read_text())
    rr, fs = summary["return_rate"], summary["full_success_rate"]
    # returned 6 of 6 + 4 round trips; full 3 of 5 runs
    assert (rr["successes"], rr["total"]) == (6, 10)
    assert (fs["successes"], fs["total"]) == (3, 5)
    # The same document as summary.json, without the figure (faster).
    lost = parse_results(results_csv(rows[3:]), "lost.csv")
    rr = summary_document(table1(lost), lost)["return_rate"]
    assert (rr["successes"], rr["total"], rr["value"]) == (0, 4, 0.0)
    assert rr["ci95_low"] == 0.0 and rr["ci95_high"] == pytest.approx(Z * Z / (4 + Z * Z))
    full = parse_results(results_csv(rows[:3]), "full.csv")
    fs = summary_document(table1(full), full)["full_success_rate"]
    assert (fs["successes"], fs["total"]) == (3, 3)
    assert fs["ci95_low"] == pytest.approx(3 / (3 + Z * Z)) and fs["ci95_high"] == 1.0


def test_table1_tex_fits_the_line_when_typeset(experiment_dir, tmp_path):
    """LaTeX (when installed) typesets the table in an article's line width, with no box
    too wide: the long outcome text wraps."""
    import shutil
    import subprocess

    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex is not installed; the table is not typeset")
    report = make_report(experiment_dir, tmp_path)
    (report / "doc.tex").write_text(
        "\\documentclass{article}\\usepackage{booktabs}\\usepackage{tabularx}"
        "\\begin{document}\\noindent\\input{table1.tex}\\end{document}\n",
        encoding="utf-8",
    )
    subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
        cwd=report,
        capture_output=True,
        check=True,
        timeout=120,
    )
    log = (report / "doc.log").read_text(encoding="utf-8", errors="replace")
    assert "Overfull \\hbox" not in log
