"""``export tum``: a run's trajectory in the TUM format that evo reads (``evo_traj tum``).

One line per frame with a pose: ``t x y z qx qy qz qw``, separated by single spaces, after
one ``#`` comment line naming the columns and the run. ``t`` is the frame's ``t_ns`` in
seconds (written exactly, nine decimals); ``x``, ``y`` are metres east and north (cells times
``cell_m``), ``z`` is 0; the quaternion is the pure yaw rotation of the heading in ROS's ENU
convention (counter-clockwise from east: a compass-style ``yaw_deg`` of 0, north, is an ENU
yaw of 90 degrees, ``qz = qw = sqrt(1/2)``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from routetools.errors import ExportError
from routetools.model.run import Run

TUM_COLUMNS = "timestamp tx ty tz qx qy qz qw"


def _seconds(t_ns: int) -> str:
    sign = "-" if t_ns < 0 else ""
    whole, part = divmod(abs(int(t_ns)), 1_000_000_000)
    return f"{sign}{whole}.{part:09d}"


def tum_text(run: Run) -> str:
    """The TUM trajectory of ``run`` (frames whose ``x``, ``y`` or ``yaw_deg`` is unknown
    are left out).

    Raises:
        ExportError: the run has no pose columns, or no frame with a pose.
    """
    from routetools.ingest.heading import compass_to_enu_yaw_deg, yaw_quaternion

    frames = run.frames
    where = run.path or "the run"
    if not {"x", "y", "yaw_deg"} <= set(frames.columns):
        raise ExportError(
            f"{where} has no pose (frames.parquet lacks x, y or yaw_deg), so it "
            "has no trajectory; ingest a recording with odometry."
        )
    stamps = frames["t_ns"].to_numpy(dtype=np.int64)
    pose = frames[["x", "y", "yaw_deg"]].to_numpy(dtype=float)
    known = np.isfinite(pose).all(axis=1)
    if not known.any():
        raise ExportError(
            f"{where} has no frame with a known pose (x, y, yaw_deg); there "
            "is no trajectory to write."
        )
    cell_m = run.cell_m
    lines = [f"# {TUM_COLUMNS} (routetools export tum of {run.path or 'a run'}; metres, ENU yaw)"]
    for t_ns, (x, y, yaw) in zip(stamps[known], pose[known], strict=True):
        qx, qy, qz, qw = yaw_quaternion(compass_to_enu_yaw_deg(float(yaw)))
        lines.append(
            f"{_seconds(int(t_ns))} {x * cell_m:.6f} {y * cell_m:.6f} 0.000000 "
            f"{qx:.9f} {qy:.9f} {qz:.9f} {qw:.9f}"
        )
    return "\n".join(lines) + "\n"


def write_tum(run: Run, out_path: Path, force: bool = False) -> int:
    """Write the TUM trajectory of ``run`` to ``out_path`` atomically; returns the poses
    written."""
    from routetools.io.files import write_file_atomic

    text = tum_text(run)
    write_file_atomic(Path(out_path), text, force=force)
    return text.count("\n") - 1
