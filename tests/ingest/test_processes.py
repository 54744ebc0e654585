"""`ingest bag --jobs 2` detects on threads: it starts no process, so none can outlive it."""

from __future__ import annotations

from routetools.render import RenderOptions, render_run

SMALL = RenderOptions(width_px=320, height_px=240)


def test_ingest_with_two_jobs_starts_no_process(tmp_path, run_factory, run_in_own_group):
    bag = tmp_path / "rec.mcap"
    render_run(run_factory(300), bag, SMALL)
    code, most, left = run_in_own_group(
        ["ingest", "bag", str(bag), "-o", str(tmp_path / "run"), "--jobs", "2", "--quiet"]
    )
    assert code == 0
    assert most == 1  # the command alone: no worker, forkserver or resource tracker
    assert left == []
    assert (tmp_path / "run" / "sightings.parquet").is_file()


def test_an_interrupted_ingest_leaves_nothing(tmp_path, run_factory, run_in_own_group):
    bag = tmp_path / "rec.mcap"
    render_run(run_factory(2000), bag, SMALL)
    out = tmp_path / "run"
    # imports take ~0.5 s of CPU, detecting the 2000 frames ~2.5 s more: 1.2 s is mid-way
    code, most, left = run_in_own_group(
        ["ingest", "bag", str(bag), "-o", str(out), "--jobs", "2", "--quiet"],
        interrupt_after_cpu_s=1.2,
    )
    assert code == 130
    assert most == 1
    assert left == []
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["rec.mcap"]
