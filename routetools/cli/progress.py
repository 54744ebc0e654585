"""The rate column of the progress bars (imported with rich, only by commands that show one)."""

from __future__ import annotations

from rich.progress import ProgressColumn, Task
from rich.text import Text


class RateColumn(ProgressColumn):
    """Items done per second since the task started (its ``unit`` field, or the bar's)."""

    def __init__(self, unit: str) -> None:
        super().__init__()
        self.unit = unit

    def render(self, task: Task) -> Text:
        """``123 frames/s``, or ``-`` before anything is done."""
        unit = task.fields.get("unit", self.unit)
        elapsed = (task.finished_time if task.finished else task.elapsed) or 0.0
        if not task.completed or elapsed <= 0:
            return Text(f"- {unit}/s")
        rate = task.completed / elapsed
        return Text(f"{rate:.0f} {unit}/s" if rate >= 10 else f"{rate:.2g} {unit}/s")
