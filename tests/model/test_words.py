"""Counts in words."""

from __future__ import annotations

from routetools.model.words import counted


def test_counts_are_plural_unless_one():
    assert [counted(n, "figure") for n in (0, 1, 2)] == ["0 figures", "1 figure", "2 figures"]
    assert [counted(n, "pass") for n in (1, 4)] == ["1 pass", "4 passes"]
    assert counted(1, "run") == "1 run" and counted(3, "box") == "3 boxes"
