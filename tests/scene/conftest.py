"""Fixtures of the scene tests (defined in tests/factories/scene.py)."""

from tests.factories.scene import lshape, write_lshape  # noqa: F401
