"""Regenerate the robot-like example: ``python scripts/make_robot_example.py`` (writes
``data/samples/robot-corner/``).

The hand-laid ``corner`` recording of ``tests/factories/robot_runs.py`` (a robot driven
north past landmark 3, through a turn on the move to the east, and east past landmark 5 to
the resource; no events or passes, a noisy compass, and the positions and yaw of its
odometry, so that the report draws the map and places the landmarks) as a run directory
(``run/``), the route ``routetools scene build`` makes of it (``run/route.json``, also
``route.json``), ``routetools scene show`` of that route (``scene-show.txt``) and the run's
report (``report/``: the map with the route's scenes, references and bypass sides). The
same bytes every time.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "data" / "samples" / "robot-corner"


def main() -> None:
    sys.path.insert(0, str(ROOT))
    from routetools.io.routefile import dumps_route
    from routetools.io.rundir import write_run
    from routetools.scene import default_scene_config
    from routetools.scene.build import build_route
    from tests.factories.robot_runs import corner

    robot = corner(odometry=True)
    route = build_route(robot.run, default_scene_config())
    text = dumps_route(route)
    if OUT.exists():
        shutil.rmtree(OUT)
    OUT.mkdir(parents=True)
    write_run(OUT / "run", robot.run, extra_files={"route.json": text})
    (OUT / "route.json").write_text(text, encoding="utf-8")
    # run from the example's folder with relative paths: the report names its source "run",
    # not the checkout it was made in
    cli = [sys.executable, "-m", "routetools.cli.main"]
    show = subprocess.run(
        [*cli, "scene", "show", "route.json", "--plain"],
        check=True,
        capture_output=True,
        text=True,
        cwd=OUT,
    )
    (OUT / "scene-show.txt").write_text(show.stdout, encoding="utf-8")
    subprocess.run([*cli, "report", "run", "-o", "report", "--format", "png"], check=True, cwd=OUT)


if __name__ == "__main__":
    main()
