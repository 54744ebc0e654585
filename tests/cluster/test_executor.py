"""The executor without a cluster: batches, task order, the local pool, Dask left alone."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from routetools.api import sample_path
from routetools.errors import ClusterError
from routetools.executor import LocalExecutor, batch_sizes, count_where, run_ordered

WORLDS = sample_path("worlds")


@pytest.mark.parametrize(
    ("count", "slots", "min_batch", "expected"),
    [
        (0, 2, 1, []),
        (1, 2, 1, [1]),
        # 20 tasks, 2 slots: 4 batches a slot wanted, so ceil(20 / 8) = 3 a batch -> 7 batches
        (20, 2, 1, [3, 3, 3, 3, 3, 3, 2]),
        # 20 tasks, 8 at least a batch: ceil(20 / 8) = 3 batches of 7, 7, 6
        (20, 2, 8, [7, 7, 6]),
        (5, 100, 1, [1, 1, 1, 1, 1]),
        (5, 2, 16, [5]),
    ],
)
def test_batch_sizes(count, slots, min_batch, expected):
    assert batch_sizes(count, slots, min_batch) == expected


def _square_plus(context: int, task: int) -> int:
    return task * task + context


def _pid(context: None, task: int) -> int:
    import os
    import time

    time.sleep(0.01)
    return os.getpid()


def test_local_pool_results_come_back_in_task_order():
    tasks = list(range(37))
    with LocalExecutor(2) as executor:
        results, where = run_ordered(executor, _square_plus, 5, tasks, min_batch=3)
    assert results == [t * t + 5 for t in tasks]
    assert all(w.startswith("local process ") for w in where)


def test_one_job_runs_in_this_process():
    import os

    with LocalExecutor(1) as executor:
        results, where = run_ordered(executor, _pid, None, [1, 2, 3])
    assert results == [os.getpid()] * 3
    assert set(where) == {"this process"}


_CALLS = [0]


def _pid_and_call(context: None, task: str) -> tuple[int, int]:
    import os

    _CALLS[0] += 1
    return os.getpid(), _CALLS[0]


def test_grouped_batches_keep_a_key_together():
    tasks = [f"{key}{n}" for n in range(4) for key in "ab"]  # a0 b0 a1 b1 ...
    with LocalExecutor(2) as executor:
        results, _ = run_ordered(
            executor, _pid_and_call, None, tasks, min_batch=4, key=lambda task: task[0]
        )
    for key in "ab":
        calls = [r for t, r in zip(tasks, results, strict=True) if t[0] == key]
        # one batch: one process, four calls in a row
        assert len({pid for pid, _ in calls}) == 1
        numbers = [n for _, n in calls]
        assert numbers == list(range(numbers[0], numbers[0] + 4))


def test_count_where():
    assert count_where(["b", "a", "b", "c", "a", "b"]) == "3 on b, 2 on a, 1 on c"


def test_without_dask_the_scheduler_option_says_how_to_install_it(monkeypatch):
    from routetools.executor import DaskExecutor

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    with pytest.raises(ClusterError, match=r"pip install 'routetools\[dask\]'"):
        DaskExecutor("tcp://127.0.0.1:8786")


def test_without_scheduler_dask_is_never_imported(tmp_path):
    """The three commands, run on the local pool in a fresh interpreter, import no Dask."""
    script = textwrap.dedent(f"""
        import json, sys
        from routetools.cli.main import app
        from tests.factories.bags import small_bag

        def run(args):
            try:
                app(args, standalone_mode=False)
            except SystemExit:
                pass

        root = {str(tmp_path)!r}
        world = {str(WORLDS / "cfg03_straight.yaml")!r}
        run(["sim", "experiment", world, "-o", root + "/exp", "--runs", "3", "--ticks", "200",
             "--jobs", "2", "-q"])
        run(["sim", "run", world, "-o", root + "/run", "--ticks", "800", "-q"])
        run(["replay", root + "/run/route.json", root + "/run", "-o", root + "/sweep",
             "--sweep", "delta_cells=4,8", "--jobs", "2", "-q"])
        bag = small_bag(__import__("pathlib").Path(root))
        run(["ingest", "batch", str(bag), root + "/nothing.mcap", "-o", root + "/batch", "-q",
             "--jobs", "2"])
        print(json.dumps(sorted(m for m in sys.modules
                                if m.split(".")[0] in ("dask", "distributed"))))
    """)
    done = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        cwd=Path(__file__).resolve().parents[2],
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    for made in ("exp/results.csv", "sweep/sweep.csv", "batch/manifest.csv", "batch/walk"):
        assert (tmp_path / made).exists(), done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == []
