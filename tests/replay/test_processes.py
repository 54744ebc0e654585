"""No worker process outlives `replay --sweep --jobs 2`."""

from __future__ import annotations

from tests.factories.replay import SAMPLE_ROUTE


def test_no_process_is_left_after_a_sweep_with_two_jobs(
    tmp_path, sample_route, build_following, run_in_own_group
):
    good = build_following(tmp_path / "good", sample_route)
    lost = build_following(
        tmp_path / "lost", sample_route, until_scene=1, elsewhere=True, goal_tick=None
    )
    code, most, left = run_in_own_group(
        [
            "replay",
            str(SAMPLE_ROUTE),
            str(good),
            str(lost),
            "-o",
            str(tmp_path / "sweep"),
            "--sweep",
            "lost_after_ticks=10,60,200",
            "--jobs",
            "2",
            "-q",
        ]
    )
    assert code == 0
    assert most >= 2  # workers did run
    assert left == []
