"""What a robot scene offers the bench: its state space, an exact state test, a start and goal, its drawn point.

``ptr-ompl bench --robot KIND [ARGS ...]`` plans on a :class:`RobotScene`
(:mod:`ptr_ompl.benchmark.setups`): every trial builds an ``og.SimpleSetup``
on :meth:`~RobotScene.make_space`, behind a counting wrapper of
:meth:`~RobotScene.make_state_test`, with OMPL's ``DiscreteMotionValidator``
testing motions. A scene says nothing about the post-processors: they only
see ``si``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence

import numpy as np
from ompl import base as ob

__all__ = ["RobotScene"]


class RobotScene(ABC):
    """A robot in a world: its state space, an exact state test, start and goal.

    Attributes
    ----------
    kind : str
        How the command line names it, e.g. ``"car dubins 20"``, ``"arm 7"``, ``"box 20 10"``.
    space_name : str
        The state space, for the results page, e.g. ``"DubinsStateSpace (turning radius 20 px)"``.
    units : str
        The world's length unit (``"px"``, ``"m"``).
    planner_range : float or None
        The planner's range in the space's distance; None keeps OMPL's default.
    map_lengths : bool
        True when a path's length in the space is a length in the map's units (a box's or a car's centre):
        the map's optimum and taut string, ``ropeShortcutPath``'s delta of half a map step then mean
        something. False (the default): those columns stay empty and OMPL's defaults apply.
    """

    kind: str
    space_name: str
    units: str
    planner_range: float | None
    map_lengths: bool = False

    @abstractmethod
    def make_space(self) -> ob.StateSpace:
        """A NEW space with bounds set (called once per ``si``; re-checks build their own)."""

    @abstractmethod
    def make_state_test(self) -> Callable[[ob.State], bool]:
        """The exact test for states of a :meth:`make_space` space."""

    @abstractmethod
    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """Start and goal as values in :func:`~ptr_ompl.adapters.spaces.state_writer` order."""

    def make_batch_test(self) -> Callable[[np.ndarray], np.ndarray] | None:
        """Optional: the state test for ``(n, dim)`` rows of values at once (a bool array); None: none.

        The bench's fine re-checks (``valid_exact``, ``collides_10x``) test tens of thousands of states
        per path; where a scene offers this, they gather the states OMPL's discrete validator would test
        and call it once, with the same answers as the state test one state at a time.
        """
        return None

    def tip_xy(self, rows: np.ndarray) -> np.ndarray:
        """``(n, 2)`` points to draw for ``(n, dim)`` rows of state values (here: the first two values)."""
        return np.asarray(rows, dtype=float)[:, :2]
