"""Fixtures of the ingest tests (defined in tests/factories/ingest.py)."""

from tests.factories.ingest import marker_truth, run_factory, world_run  # noqa: F401
