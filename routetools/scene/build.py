"""Building a direct route from a recorded or simulated run."""

from __future__ import annotations

from routetools.scene.reference import choose_reference

__all__ = ["choose_reference"]
