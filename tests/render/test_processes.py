"""`sim render` starts no process that outlives it (it renders in its own process)."""

from __future__ import annotations

from routetools.io.rundir import write_run


def test_no_process_is_left_after_sim_render(tmp_path, walk_run, run_in_own_group):
    run_dir = tmp_path / "simrun"
    write_run(run_dir, walk_run)
    out = tmp_path / "rec.mcap"
    code, _, left = run_in_own_group(
        ["sim", "render", str(run_dir), "-o", str(out), "--size", "320x240", "--quiet"]
    )
    assert code == 0 and out.is_file()
    assert left == []
