"""Small real bags for the batch-ingest tests: a simulated run rendered by routetools."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from routetools.api import sample_path
from routetools.cli.main import app

WORLDS = sample_path("worlds")
STRAIGHT = WORLDS / "cfg03_straight.yaml"


def small_bag(root: Path, name: str = "walk", ticks: int = 40, seed: int = 0) -> Path:
    """A ROS 2 MCAP bag of ``ticks`` 160 x 120 frames of the straight sample world, with
    markers in view (a run of the simulator, rendered)."""
    runner = CliRunner()
    run = root / f".{name}-run"
    bag = root / f"{name}.mcap"
    for args in (
        [
            "sim",
            "run",
            str(STRAIGHT),
            "-o",
            str(run),
            "--ticks",
            str(ticks),
            "--seed",
            str(seed),
            "--quiet",
        ],
        ["sim", "render", str(run), "-o", str(bag), "--size", "160x120", "--quiet"],
    ):
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.output
    return bag
