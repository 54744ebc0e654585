"""Commands that touch no table or image import neither pandas nor numpy nor OpenCV (their
start-up time is measured in benchmarks/bench_ingest.py)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.factories.replay import SAMPLE_ROUTE

HEAVY = ("pandas", "numpy", "cv2", "pyarrow", "matplotlib", "rosbags")


@pytest.mark.parametrize(
    "args",
    [
        ["--help"],
        ["reverse", str(SAMPLE_ROUTE), "-o", "-"],
        ["validate", str(SAMPLE_ROUTE)],
        ["schema", "route"],
        ["scene", "show", str(SAMPLE_ROUTE)],
    ],
    ids=["help", "reverse", "validate", "schema", "scene-show"],
)
def test_light_commands_import_no_heavy_library(args):
    code = (
        "import json, sys\nfrom routetools.cli.main import app\n"
        "try:\n    app(sys.argv[1:])\nexcept SystemExit as end:\n    code = end.code\n"
        f"sys.stderr.write(json.dumps([code, [m for m in {HEAVY!r} if m in sys.modules]]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, check=True
    )
    status, imported = json.loads(out.stderr.strip().splitlines()[-1])
    assert status in (0, None)
    assert imported == []
