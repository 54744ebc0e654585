"""Outcome categories and Table 1 against hand-counted runs."""

from __future__ import annotations

import math

import pytest

from routetools.model.outcome import (
    Category,
    RoundTrip,
    RunResult,
    classify,
    table1,
    table1_markdown,
    wilson_interval,
)


@pytest.mark.parametrize(
    ("trips", "category"),
    [
        ([(1, 1), (1, 1)], Category.FULL),
        ([(0, 1), (0, 1), (1, 1), (1, 1)], Category.FULL_LATE),
        ([(1, 1), (0, 0)], Category.REPEAT_LOST),
        ([(1, 1), (0, 1)], Category.REPEAT_FAILED_RETURNED),
        ([(0, 1)] * 9, Category.NEVER_FOUND),
        ([(1, 0)], Category.NOT_RETURNED),
        ([(0, 1), (1, 0)], Category.NOT_RETURNED),
        ([(1, 1), (1, 0)], Category.REPEAT_FOUND_NOT_RETURNED),
        ([(1, 1)], Category.FOUND_ONCE),
        ([(0, 1), (0, 0)], Category.LOST_SEARCHING),
    ],
)
def test_classify(trips, category):
    assert classify([RoundTrip(bool(f), bool(r)) for f, r in trips]) is category


def row(category, passes, round_trips, returned, not_returned, run=0):
    return RunResult("w", run, 0, 0.0, category, passes, round_trips, returned, not_returned, 1)


def test_table1_hand_counted():
    results = [
        row(Category.FULL, 4, 2, 2, 0),
        row(Category.FULL, 4, 2, 2, 0),
        row(Category.FULL_LATE, 8, 4, 4, 0),
        row(Category.REPEAT_LOST, 4, 2, 1, 1),
        row(Category.REPEAT_FAILED_RETURNED, 4, 2, 2, 0),
        row(Category.NEVER_FOUND, 20, 10, 9, 1),
        row(Category.NOT_RETURNED, 2, 1, 0, 1),
    ]
    table = table1(results)
    by = {r.category: r for r in table.rows}
    assert [r.category for r in table.rows][:5] == [
        Category.FULL,
        Category.FULL_LATE,
        Category.REPEAT_LOST,
        Category.REPEAT_FAILED_RETURNED,
        Category.NEVER_FOUND,
    ]
    assert by[Category.FULL].experiments == 2 and by[Category.FULL].returned == 4
    assert (by[Category.NEVER_FOUND].passes_min, by[Category.NEVER_FOUND].passes_max) == (20, 20)
    assert by[Category.NOT_RETURNED].not_returned == 1
    # by hand over the 6 runs that are not never_found: returned 2+2+4+1+2+0 = 11,
    # attempted 11 + (1 + 1) = 13; full or full_late: 3 of 6.
    assert (table.return_rate.successes, table.return_rate.total) == (11, 13)
    assert (table.full_success_rate.successes, table.full_success_rate.total) == (3, 6)
    text = table1_markdown(table)
    assert (
        "| 2 | found resource, returned, went a 2nd time, returned (`full`) | 4 | 2 | 0 | 4 |"
        in text
    )
    assert "Return rate: 84.6% (11 of 13 round trips" in text
    # four rates are written above the note that says what they leave out
    assert text.count("rate: ") + text.count("share: ") == 4
    assert "(All four leave out the `never_found` runs" in text and "Both" not in text


def test_return_rate_counts_the_trips_with_a_known_outcome_not_all_round_trips():
    # results rows read from a table may record an outcome for fewer trips than were made:
    # the return rate's denominator is returned + not_returned, not round_trips
    results = [
        row(Category.FULL, 4, 3, 2, 0),  # 3 round trips, 2 with a known outcome
        row(Category.NOT_RETURNED, 6, 3, 1, 1, run=1),  # 3 round trips, 2 known
        row(Category.NEVER_FOUND, 10, 5, 4, 0, run=2),  # left out of the rate
    ]
    table = table1(results)
    # by hand: returned 2 + 1 = 3 of 2 + (1 + 1) = 4 known outcomes (not of 3 + 3 = 6 trips)
    assert (table.return_rate.successes, table.return_rate.total) == (3, 4)
    assert table.return_rate.value == 0.75
    low, high = wilson_by_quadratic(3, 4)
    assert (table.return_rate.ci_low, table.return_rate.ci_high) == (
        pytest.approx(low, abs=1e-12),
        pytest.approx(high, abs=1e-12),
    )
    assert "Return rate: 75.0% (3 of 4 round trips" in table1_markdown(table)


def wilson_by_quadratic(k, n, z=1.959963984540054):
    """Independent form: the roots p of (p - k/n)^2 = z^2 p (1 - p) / n."""
    phat = k / n
    a = 1 + z * z / n
    b = -(2 * phat + z * z / n)
    c = phat * phat
    disc = math.sqrt(b * b - 4 * a * c)
    return (-b - disc) / (2 * a), (-b + disc) / (2 * a)


@pytest.mark.parametrize(("k", "n"), [(94, 101), (38, 45), (0, 10), (10, 10), (1, 2)])
def test_wilson_matches_quadratic_form(k, n):
    got = wilson_interval(k, n)
    low, high = wilson_by_quadratic(k, n)
    assert got.value == pytest.approx(k / n)
    assert got.ci_low == pytest.approx(max(low, 0.0), abs=1e-12)
    assert got.ci_high == pytest.approx(min(high, 1.0), abs=1e-12)


def test_wilson_contains_the_rate_at_the_ends():
    """0/n and n/n: the interval ends exactly at 0 and 1 (by the quadratic form, the roots
    are 0 and z^2 / (n + z^2) for k = 0, and n / (n + z^2) and 1 for k = n); rounding used
    to leave 41/41's upper end at 1 - 1e-16, below the rate."""
    z2 = 1.959963984540054**2
    for n in range(1, 201):
        none, every = wilson_interval(0, n), wilson_interval(n, n)
        assert (none.ci_low, every.ci_high) == (0.0, 1.0)
        assert none.ci_high == pytest.approx(z2 / (n + z2), rel=1e-12)
        assert every.ci_low == pytest.approx(n / (n + z2), rel=1e-12)
        for k in range(n + 1):
            p = wilson_interval(k, n)
            assert p.ci_low <= p.value <= p.ci_high


def test_wilson_empty():
    p = wilson_interval(0, 0)
    assert math.isnan(p.value) and (p.ci_low, p.ci_high) == (0.0, 1.0)


def test_ablation_table_by_hand():
    from routetools.model.outcome import ablation_csv, ablation_markdown, ablation_table

    def run(category, returned, not_returned, by_route, profile="paper", ablation="none"):
        return RunResult(
            world="w",
            run=0,
            seed=1,
            heading_deg=0.0,
            category=Category(category),
            passes=4,
            round_trips=returned + not_returned,
            returned=returned,
            not_returned=not_returned,
            ticks=100,
            profile=profile,
            ablation=ablation,
            returned_by_route=by_route,
        )

    results = [
        run("full", 2, 0, 2),
        run("full_late", 3, 1, 1),
        run("never_found", 9, 0, 9),
        run("repeat_lost", 1, 1, 0, ablation="no-fallback"),
    ]
    first, second = ablation_table(results)
    assert (first.profile, first.ablation, first.runs) == ("paper", "none", 3)
    # never_found runs left out: 5 of 6 trips returned, 2 of 2 runs full, 3 of 5 by route
    assert (first.return_rate.successes, first.return_rate.total) == (5, 6)
    assert (first.full_success_rate.successes, first.full_success_rate.total) == (2, 2)
    assert (first.route_share.successes, first.route_share.total) == (3, 5)
    # Wilson 95% for 5/6, worked by hand: centre (5/6 + z^2/12) / (1 + z^2/6) = 0.7032,
    # half-width 1.96 sqrt(5/216 + z^2/144) / (1 + z^2/6) = 0.2667
    assert first.return_rate.ci_low == pytest.approx(0.4365, abs=5e-4)
    assert first.return_rate.ci_high == pytest.approx(0.9699, abs=5e-4)
    assert (second.ablation, second.return_rate.successes, second.return_rate.total) == (
        "no-fallback",
        1,
        2,
    )
    text = ablation_markdown((first, second))
    assert "| paper | none | 3 | 83.3% (5/6; 43.6%-97.0%) | 100.0% (2/2;" in text
    lines = ablation_csv((first, second)).splitlines()
    assert lines[0].startswith("profile,ablation,runs,return_rate_successes,return_rate_total")
    assert lines[1].startswith("paper,none,3,5,6,0.833333,0.436")
