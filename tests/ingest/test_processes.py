"""No worker, forkserver or resource-tracker process outlives `ingest bag --jobs 2`."""

from __future__ import annotations

from routetools.render import RenderOptions, render_run


def test_no_process_is_left_after_ingest_with_two_jobs(tmp_path, run_factory, run_in_own_group):
    bag = tmp_path / "rec.mcap"
    render_run(run_factory(40), bag, RenderOptions(width_px=320, height_px=240))
    # --start makes the frame count unknown in advance, so the pool is started however
    # short the recording is
    code, most, left = run_in_own_group(
        [
            "ingest",
            "bag",
            str(bag),
            "-o",
            str(tmp_path / "run"),
            "--jobs",
            "2",
            "--start",
            "0",
            "--quiet",
        ]
    )
    assert code == 0
    assert most >= 3  # the command, and at least the forkserver and a worker, did run
    assert left == []


def test_no_process_is_left_after_an_interrupted_ingest(tmp_path, run_factory, run_in_own_group):
    bag = tmp_path / "rec.mcap"
    render_run(run_factory(600), bag, RenderOptions(width_px=320, height_px=240))
    out = tmp_path / "run"
    code, most, left = run_in_own_group(
        ["ingest", "bag", str(bag), "-o", str(out), "--jobs", "2", "--quiet"], interrupt_at=4
    )
    assert most >= 4  # the command, the forkserver and two workers were up when interrupted
    assert code != 0
    assert left == []
    assert not out.exists()
