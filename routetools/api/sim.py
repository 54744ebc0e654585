"""The simulator's use cases: a run, its rendered recording, an experiment, a sensitivity
study."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from routetools.api._common import (
    PathLike,
    check_output_path,
    load_world,
    run_of,
)
from routetools.errors import Param, SimError
from routetools.reverse.method import ReverseMethod
from routetools.sim.choices import Ablation, Profile, check_choice, choices_of

if TYPE_CHECKING:
    import pandas as pd

    from routetools.executor import Executor
    from routetools.model import Run
    from routetools.model.outcome import RunResult, Table1
    from routetools.model.world import World
    from routetools.render import RenderOptions, RenderSummary
    from routetools.sim.config import SimOptions
    from routetools.sim.experiment import Combination
    from routetools.sim.sensitivity import SensitivityStudy
    from routetools.sim.simulate import SimResult


def simulate(
    world: World | PathLike,
    seed: int = 0,
    profile: Profile | str = Profile.PAPER,
    *,
    heading_deg: float = 0.0,
    ticks: int = 20000,
    passes: int = 4,
    ablation: Ablation | str = Ablation.NONE,
    reverse_method: ReverseMethod | str = ReverseMethod.MIRROR,
    noise_scale: float = 1.0,
    displace_cells: float = 0.0,
    base_view_cells: float | None = None,
    record: bool = True,
    out_dir: PathLike | None = None,
    force: bool = False,
) -> SimResult:
    """Simulate one foraging run, as ``routetools sim run``.

    The result has the ``outcome`` (category, passes, round trips...), the scout's
    ``direct`` route and homing's ``back`` route, and (with ``record``) the tables:
    ``result.to_run()`` is the run.

    Args:
        world: a world, or the path of its file.
        seed: the seed of everything random.
        profile: the animat, ``paper`` or ``odometry`` (a :class:`Profile` or its name; so
            are ``ablation`` and ``reverse_method``, an :class:`Ablation` and a
            :class:`~routetools.reverse.ReverseMethod`).
        heading_deg: the start heading, degrees clockwise from north.
        ticks: the most ticks the run lasts.
        passes: the passes of the task once a route is memorised.
        ablation: what homing leaves out: ``none``, ``no-reverse-route``, ``no-fallback``.
        reverse_method: homing's reverse route, ``mirror`` or ``predicted``.
        noise_scale: multiplies every error of the robot error model (1: the default
            model; 0: the ideal animat; ``docs/sim.md``).
        displace_cells: at the resource, before homing, carry the animat this far in a
            random direction (seeded); it is not told.
        base_view_cells: see the base only from this near (cells; ``None``: as its marker
            through the camera model).
        record: keep the frames, sightings and events (always, with ``out_dir``).
        out_dir: write the run directory there.
        force: replace an existing ``out_dir`` that routetools wrote.

    Raises:
        SimError: a bad option (``parameter`` names it) or an unusable world.
        FileFormatError, ValidationError: ``world`` is a path to no valid world file.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.sim.config import SimOptions
    from routetools.sim.experiment import write_sim_run
    from routetools.sim.simulate import simulate as run_simulation

    options = SimOptions(
        seed=seed,
        heading_deg=heading_deg % 360.0,
        ticks=ticks,
        passes=passes,
        record=record or out_dir is not None,
        profile=check_choice("profile", profile, Profile),
        ablation=check_choice("ablation", ablation, Ablation),
        reverse_method=check_choice("reverse method", reverse_method, ReverseMethod),
        noise_scale=noise_scale,
        displace_cells=displace_cells,
        base_view_cells=base_view_cells,
    )
    check_output_path(out_dir, force, [world])
    loaded = load_world(world) if isinstance(world, str | os.PathLike) else world
    result = run_simulation(loaded, options)
    if out_dir is not None:
        source = os.fspath(world) if isinstance(world, str | os.PathLike) else None
        write_sim_run(Path(out_dir), result, source, force=force)
    return result


def render_run(
    run: Run | PathLike,
    out_path: PathLike,
    options: RenderOptions | None = None,
    *,
    pass_number: int | None = None,
    force: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> RenderSummary:
    """Render a simulated run's camera frames (ArUco markers on the landmarks, the resource
    and the base) into a real bag, as ``routetools sim render``.

    Args:
        run: a simulated run (its ``meta.world``), or the path of its directory.
        out_path: the bag: ``X.mcap`` (ROS 2 MCAP), ``X.db3`` or a directory (ROS 2
            SQLite), ``X.bag`` (ROS 1), as ``options.bag_format`` says.
        options: a :class:`~routetools.render.RenderOptions` (image size, field of view,
            dictionary, marker size, image and bag format...; ``None``: the defaults).
        pass_number: render only the frames of this pass (the run's ``pass`` column).
        force: replace an existing ``out_path`` that routetools wrote.
        progress: called as ``progress(done, total)`` as frames are rendered.

    Raises:
        SimError: a run without a world, or without that pass.
        RunFormatError: ``run`` is a path that is no readable run directory.
        OutputExistsError: ``out_path`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.render import render_run as render
    from routetools.render import select_pass

    check_output_path(out_path, force, [run])
    loaded = run_of(run)
    if pass_number is not None:
        loaded = select_pass(loaded, pass_number)
    return render(loaded, Path(out_path), options, force=force, progress=progress)


@dataclass(frozen=True, slots=True)
class Experiment:
    """The runs of an experiment (every world, ``runs`` headings each, per combination of
    profile and ablation) and the paper's Table 1 of them."""

    rows: tuple[RunResult, ...]
    """One result per run, by combination, world and run."""
    combinations: tuple[tuple[str, str], ...]
    """The (profile, ablation) pairs run; the first is the headline."""
    out_dir: Path | None = None
    where: tuple[str, ...] = ()
    """Which worker ran each run, as :attr:`rows` (``routetools.executor``)."""

    @property
    def results(self) -> pd.DataFrame:
        """``results.csv`` as a table: one row per run, its columns
        (:data:`routetools.model.outcome.RESULT_COLUMNS`)."""
        import pandas as pd

        from routetools.model.outcome import RESULT_COLUMNS, RunResult

        names = [f.name for f in dataclasses.fields(RunResult)]
        return pd.DataFrame(
            [[getattr(r, n) for n in names] for r in self.rows], columns=list(RESULT_COLUMNS)
        ).assign(category=[r.category.value for r in self.rows])

    def _members(self, profile: str | None, ablation: str | None) -> list[RunResult]:
        head_profile, head_ablation = self.combinations[0]
        wanted = (profile or head_profile, ablation or head_ablation)
        if wanted not in self.combinations:
            raise SimError(
                f"the experiment ran no profile {wanted[0]!r} with ablation "
                f"{wanted[1]!r}; it ran "
                f"{', '.join(f'{p}/{a}' for p, a in self.combinations)}."
            )
        return [r for r in self.rows if (r.profile, r.ablation) == wanted]

    def table1(self, profile: str | None = None, ablation: str | None = None) -> Table1:
        """The paper's Table 1 (rows, return rate, full-success rate, route share) of one
        combination: by default the first (the headline, as ``table1.md``)."""
        from routetools.model.outcome import table1

        return table1(self._members(profile, ablation))

    def summary(self, profile: str | None = None, ablation: str | None = None) -> dict[str, Any]:
        """The headline figures of one combination (default: the first) as ``report``'s
        ``summary.json`` has them, plus ``profile``, ``ablation`` and, per combination,
        its return rate, full-success rate and route share (``combinations``)."""
        from routetools.model.outcome import table1
        from routetools.report.tables import summary_document

        members = self._members(profile, ablation)
        first = members[0] if members else None
        document = {
            "profile": first.profile if first else (profile or self.combinations[0][0]),
            "ablation": first.ablation if first else (ablation or self.combinations[0][1]),
            **summary_document(table1(members), members),
        }
        document["combinations"] = []
        for p, a in self.combinations:
            rows = [r for r in self.rows if (r.profile, r.ablation) == (p, a)]
            figures = summary_document(table1(rows), rows)
            document["combinations"].append(
                {
                    "profile": p,
                    "ablation": a,
                    "runs": len(rows),
                    **{
                        k: figures[k]
                        for k in ("return_rate", "full_success_rate", "route_share", "scenes_share")
                    },
                }
            )
        return document


def run_experiment(
    worlds: Iterable[World | PathLike] | World | PathLike,
    runs: int = 5,
    profile: Profile | str | Sequence[Profile | str] = Profile.PAPER,
    jobs: int | None = None,
    *,
    ablation: Ablation | str | Sequence[Ablation | str] = Ablation.NONE,
    seed: int = 0,
    ticks: int = 20000,
    passes: int = 4,
    reverse_method: ReverseMethod | str = ReverseMethod.MIRROR,
    noise_scale: float = 1.0,
    displace_cells: float = 0.0,
    base_view_cells: float | None = None,
    out_dir: PathLike | None = None,
    keep_runs: bool = False,
    force: bool = False,
    on_progress: Callable[[int, int], None] | None = None,
    executor: Executor | None = None,
) -> Experiment:
    """Run the paper's experiment, as ``routetools sim experiment``: every world ``runs``
    times (evenly spaced start headings) per profile and ablation.

    Args:
        worlds: the worlds, or paths of their files (one, or several).
        runs: runs per world (at least 1), with evenly spaced start headings.
        profile: the profiles: one (a :class:`Profile` or its name), a comma-separated
            list or a list.
        jobs: worker processes (default: every CPU).
        ablation: the ablations of homing, as ``profile``.
        seed, ticks, passes, reverse_method: as :func:`simulate`'s.
        noise_scale, displace_cells, base_view_cells: as :func:`simulate`'s.
        out_dir: write the experiment directory (results.csv, table1.md, ablation.md...).
        keep_runs: also write every run directory under ``out_dir/runs/``.
        force: replace an existing ``out_dir`` that routetools wrote.
        on_progress: called as ``on_progress(done, total)`` as runs finish.
        executor: run on this executor (``routetools.executor``) instead of a local pool.

    Raises:
        SimError: no world, no profile or ablation, an unknown one, fewer than one run, or
            a bad option.
        FileFormatError, ValidationError: a path to no valid world file.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.sim.config import SimOptions

    worlds, combinations = _experiment_plan(worlds, profile, ablation, runs)
    check_output_path(out_dir, force, list(worlds))
    loaded, files = _loaded(worlds)
    options = SimOptions(
        seed=seed,
        ticks=ticks,
        passes=passes,
        record=False,
        profile=combinations[0][0],
        ablation=combinations[0][1],
        reverse_method=check_choice("reverse method", reverse_method, ReverseMethod),
        noise_scale=noise_scale,
        displace_cells=displace_cells,
        base_view_cells=base_view_cells,
    )
    return _experiment(
        out_dir,
        loaded,
        files,
        options,
        runs,
        jobs,
        keep_runs,
        force,
        on_progress,
        combinations,
        executor,
    )


def run_sensitivity(
    worlds: Iterable[World | PathLike] | World | PathLike,
    out_dir: PathLike,
    sweeps: Sequence[str] | Mapping[str, Sequence[float]],
    *,
    ablation: Ablation | str | Sequence[Ablation | str] = Ablation.NONE,
    runs: int = 5,
    ticks: int = 20000,
    passes: int = 4,
    seed: int = 0,
    profile: Profile | str = Profile.PAPER,
    reverse_method: ReverseMethod | str = ReverseMethod.MIRROR,
    noise_scale: float = 1.0,
    displace_cells: float = 0.0,
    base_view_cells: float | None = None,
    jobs: int | None = None,
    force: bool = False,
    on_progress: Callable[[int, int], None] | None = None,
    executor: Executor | None = None,
) -> SensitivityStudy:
    """Run a sensitivity study, as ``routetools sim sensitivity``, and write its directory:
    the experiment over the product of the swept values, every ablation at every grid point
    over every world ``runs`` times on the same seeds. Returns the study (its ``rows()``
    are ``sensitivity.csv``'s).

    Args:
        worlds: the worlds, or paths of their files (one, or several).
        out_dir: the study directory to write.
        sweeps: ``KEY=V1,V2,...`` strings or a ``{key: values}`` mapping; keys:
            ``noise_scale``, ``displace_cells``, ``base_view_cells``, any field of
            ``RobotErrors``, ``ControlConfig`` or ``AnimatConfig`` (``docs/sim.md``).
        ablation: the ablations run at every grid point: a name, a comma-separated list
            or a list.
        runs: runs per world, with evenly spaced start headings.
        ticks, passes, seed, profile, reverse_method: as :func:`simulate`'s.
        noise_scale, displace_cells, base_view_cells: as :func:`simulate`'s, for the keys
            not swept.
        jobs: worker processes (default: every CPU).
        force: replace an existing ``out_dir`` that routetools wrote.
        on_progress: called as ``on_progress(done, total)`` as runs finish.
        executor: run on this executor (``routetools.executor``) instead of a local pool.

    Raises:
        SimError: a bad sweep, setting, world list or ablation.
        FileFormatError, ValidationError: a path to no valid world file.
        OutputExistsError: ``out_dir`` exists and ``force`` is not given, or it is an input.
    """
    from routetools.sim.config import SimOptions
    from routetools.sim.sensitivity import grid, write_sensitivity

    worlds = _world_list(worlds)
    ablations = choices_of("ablation", ablation, Ablation)
    grid_of = _sweep_grid(sweeps)
    options = SimOptions(
        seed=seed,
        ticks=ticks,
        passes=passes,
        record=False,
        profile=check_choice("profile", profile, Profile),
        reverse_method=check_choice("reverse method", reverse_method, ReverseMethod),
        noise_scale=noise_scale,
        displace_cells=displace_cells,
        base_view_cells=base_view_cells,
    )
    check_output_path(out_dir, force, list(worlds))
    loaded, files = _loaded(worlds)
    total = len(grid(grid_of)) * len(ablations) * len(loaded) * runs
    return write_sensitivity(
        Path(out_dir),
        loaded,
        files,
        options,
        grid_of,
        ablations,
        runs,
        jobs=jobs,
        force=force,
        on_done=_on_done(on_progress, total),
        executor=executor,
    )


def _world_list(worlds: Iterable[World | PathLike] | World | PathLike) -> list[World | PathLike]:
    """The worlds of an experiment or a study as a list: ``worlds`` itself when it is one."""
    from routetools.model.world import World

    return [worlds] if isinstance(worlds, str | os.PathLike | World) else list(worlds)


def _loaded(worlds: Sequence[World | PathLike]) -> tuple[list[World], list[str | None]]:
    """The worlds, each read when it is a path, and each one's file (``None``: given as a
    world)."""
    loaded = [load_world(w) if isinstance(w, str | os.PathLike) else w for w in worlds]
    files = [os.fspath(w) if isinstance(w, str | os.PathLike) else None for w in worlds]
    return loaded, files


def _on_done(
    on_progress: Callable[[int, int], None] | None, total: int
) -> Callable[[int], None] | None:
    """``on_progress`` as the stages call it, ``on_done(done)``, with the ``total`` of runs."""
    return None if on_progress is None else (lambda done: on_progress(done, total))


def _experiment_plan(
    worlds: Iterable[World | PathLike] | World | PathLike,
    profile: Profile | str | Sequence[Profile | str],
    ablation: Ablation | str | Sequence[Ablation | str],
    runs: int,
) -> tuple[list[World | PathLike], list[Combination]]:
    """:func:`run_experiment`'s worlds and its (profile, ablation) combinations, checked.

    Raises:
        SimError: no world, no profile or ablation, an unknown one, or fewer than one run.
    """
    from routetools.sim.experiment import check_runs

    worlds = _world_list(worlds)
    profiles = choices_of("profile", profile, Profile)
    ablations = choices_of("ablation", ablation, Ablation)
    check_runs(runs)
    if not worlds:
        raise SimError("an experiment needs at least one world.")
    return worlds, [(p, a) for p in profiles for a in ablations]


def _experiment(
    out_dir: PathLike | None,
    worlds: Sequence[World],
    files: Sequence[str | None],
    options: SimOptions,
    runs: int,
    jobs: int | None,
    keep_runs: bool,
    force: bool,
    on_progress: Callable[[int, int], None] | None,
    combinations: Sequence[Combination],
    executor: Executor | None,
) -> Experiment:
    """Run :func:`run_experiment`'s runs (and write its directory when ``out_dir`` is
    given): the :class:`Experiment` of them."""
    from routetools.sim.experiment import run_experiment as run
    from routetools.sim.experiment import write_experiment

    on_done = _on_done(on_progress, len(worlds) * runs * len(combinations))
    if out_dir is None:
        result = run(
            worlds,
            options,
            runs=runs,
            jobs=jobs,
            world_files=files,
            on_done=on_done,
            combinations=combinations,
            executor=executor,
        )
    else:
        result = write_experiment(
            Path(out_dir),
            worlds,
            files,
            options,
            runs=runs,
            jobs=jobs,
            keep_runs=keep_runs,
            force=force,
            on_done=on_done,
            combinations=combinations,
            executor=executor,
        )
    return Experiment(
        result.results,
        tuple(combinations),
        None if out_dir is None else Path(out_dir),
        result.where,
    )


def _sweep_grid(
    sweeps: Sequence[str] | Mapping[str, Sequence[float]],
) -> dict[str, tuple[float, ...]]:
    """A study's swept values by key, from ``KEY=V1,V2,...`` strings or a mapping.

    Raises:
        SimError: a bad sweep, or none.
    """
    from routetools.sim.sensitivity import parse_sweeps

    grid_of = (
        parse_sweeps(list(sweeps))
        if not isinstance(sweeps, Mapping)
        else {k: tuple(float(v) for v in vs) for k, vs in sweeps.items()}
    )
    if not grid_of:
        raise SimError(Param("sweeps"), " needs at least one KEY=V1,V2,... to sweep.")
    return grid_of
