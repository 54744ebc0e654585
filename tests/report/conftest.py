"""Fixtures of the report tests (defined in tests/factories/report.py)."""

from tests.factories.report import experiment_dir, sim, sim_like_run  # noqa: F401
