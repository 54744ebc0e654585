"""Fixtures of the report tests (defined in tests/factories/)."""

from tests.factories.figures import drawn  # noqa: F401
from tests.factories.report import experiment_dir, sim_like_run  # noqa: F401
from tests.factories.simdata import sim  # noqa: F401
