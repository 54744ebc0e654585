"""How reverse scenes are made: the paper's mirrored view, or the predicted one.

A method is a record: :class:`Mirror` has no parameters; :class:`Predicted` carries the
animat's speed, view and range and the facing's turn that its dead reckoning needs, so
no option of one method reaches the other. :func:`method_named` makes one from the name
a command line, a configuration file or the simulator's options give.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import ClassVar, TypeAlias

from routetools.errors import Param, ReverseError

DEFAULT_SPEED_CELLS_PER_TICK = 0.5
"""The simulator's calibrated animat speed (the world format's default): the default of
``predicted``'s dead reckoning."""


class ReverseMethod(enum.StrEnum):
    """The names of the reverse methods (``meta.reverse.method`` of a reverse route)."""

    MIRROR = "mirror"
    PREDICTED = "predicted"


@dataclass(frozen=True, slots=True)
class Mirror:
    """The paper's reverse method: each reverse scene is its direct scene mirrored left to
    right, bypass sides swapped, compass turned by 180 degrees."""

    name: ClassVar[ReverseMethod] = ReverseMethod.MIRROR


@dataclass(frozen=True, slots=True)
class Predicted:
    """The reverse method beyond the paper: each reverse scene is the view expected where
    its reverse segment starts (see :mod:`routetools.reverse.core`).

    Raises:
        ReverseError: a parameter out of its range (``parameter`` names it).
    """

    speed_cells_per_tick: float = DEFAULT_SPEED_CELLS_PER_TICK
    """The animat's speed, which turns the segments' periods into distances."""
    fov_deg: float = 120.0
    """The field of view; landmarks expected outside it are dropped."""
    range_cells: float = 60.0
    """The locator's range; landmarks expected farther are dropped, and when the reference
    is, the view is predicted from where, along the reverse segment, it first comes within
    range."""
    max_turn_deg: float = 30.0
    """How far the expected facing may turn from the reverse segment's heading towards the
    reference (the scene matcher's default compass tolerance)."""

    name: ClassVar[ReverseMethod] = ReverseMethod.PREDICTED

    def __post_init__(self) -> None:
        speed = self.speed_cells_per_tick
        if not (speed > 0 and math.isfinite(speed)):
            raise ReverseError(
                Param("speed_cells_per_tick"),
                f" must be a number of cells per tick > 0, got {speed!r}.",
            )
        if not 0 < self.fov_deg <= 360:
            raise ReverseError(
                Param("fov_deg"), f" must be in (0, 360] degrees, got {self.fov_deg!r}."
            )
        if not self.range_cells > 0:
            raise ReverseError(
                Param("range_cells"), f" must be a number of cells > 0, got {self.range_cells!r}."
            )
        if not 0 <= self.max_turn_deg <= 180:
            raise ReverseError(
                Param("max_turn_deg"),
                f" must be in [0, 180] degrees, got {self.max_turn_deg!r}.",
            )


Method: TypeAlias = Mirror | Predicted
"""A reverse method, with the parameters that only it takes."""


def method_named(name: str, **predicted: float) -> Method:
    """The reverse method called ``name`` (``mirror`` or ``predicted``); ``predicted`` are
    :class:`Predicted`'s parameters by keyword, used by that method only (the edges that
    read a method's name have the animat's speed, view and range whichever it is).

    Raises:
        ReverseError: ``name`` is no method (``parameter`` is ``method``), or a predicted
            parameter is out of its range.
    """
    if name == ReverseMethod.MIRROR:
        return Mirror()
    if name == ReverseMethod.PREDICTED:
        return Predicted(**predicted)
    raise ReverseError(
        Param("method"), f" must be one of {', '.join(ReverseMethod)}, got {name!r}."
    )
