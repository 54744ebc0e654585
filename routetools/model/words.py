"""Words for counts in messages (no records here: the command line imports it at start)."""

from __future__ import annotations


def counted(count: int, noun: str) -> str:
    """``count`` and ``noun``, plural unless the count is 1: ``1 run``, ``2 runs``, ``4
    passes`` (``noun`` is a regular English noun: its plural adds ``s``, or ``es`` after s,
    x, ch and sh)."""
    if count == 1:
        return f"{count} {noun}"
    return f"{count} {noun}{'es' if noun.endswith(('s', 'x', 'ch', 'sh')) else 's'}"
