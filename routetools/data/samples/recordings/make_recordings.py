"""Regenerate the two sample recordings: ``python make_recordings.py`` (writes them here).

Simulates one run of the sample world ``cfg09_long_diagonal`` with seed 3 and two passes
(``routetools sim run``), checks that the scout's first pass found the resource and the
homing pass reached the base, and renders each pass as a bare ROS 2 MCAP file with
``routetools sim render --pass N``:

- ``out.mcap``: pass 1, the outbound scout leg from the base to the resource;
- ``back.mcap``: pass 2, the homing leg from the resource back to the base.

Frames are 640x480 mono PNG at zlib level 9 (lossless, and smaller than JPEG for these
flat-shaded frames); every other setting is the renderer's default, so
``routetools ingest bag out.mcap`` needs no options. The output is byte-for-byte the same on
every run of this script with the same routetools version (simulator and renderer).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
WORLD = HERE.parent / "worlds" / "cfg09_long_diagonal.yaml"
SEED = 3
LEGS = {1: "out.mcap", 2: "back.mcap"}


def routetools(*args: str) -> None:
    """Run the project's own command line (``routetools ...``) in a fresh interpreter."""
    code = "import sys; from routetools.cli.main import app; sys.exit(app())"
    subprocess.run([sys.executable, "-c", code, *args], check=True)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        routetools("sim", "run", str(WORLD), "-o", str(run_dir), "--seed", str(SEED),
                   "--passes", "2", "--quiet")
        outcome = json.loads((run_dir / "outcome.json").read_text(encoding="utf-8"))
        first = outcome["trips"][0] if outcome.get("trips") else {}
        if not (first.get("found") and first.get("returned")):
            sys.exit(f"{WORLD.name} seed {SEED}: the first trip did not find the resource and "
                     f"return ({outcome.get('category')}); pick another world or seed.")
        for number, name in LEGS.items():
            routetools("sim", "render", str(run_dir), "-o", str(HERE / name), "--pass",
                       str(number), "--image-format", "png", "--png-compression", "9",
                       "--force", "--quiet")
    print(f"{WORLD.name}, seed {SEED}: {outcome['category']} ({outcome['ticks']} ticks)")


if __name__ == "__main__":
    main()
