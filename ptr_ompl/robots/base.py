"""What a robot scene offers the bench: a state space, an exact state test, a query and the robot's tip.

A minimal version of the interface of issue 16 (the bench's ``--robot KIND
[ARGS]``), written so that :mod:`ptr_ompl.robots.planar_arm` imports; the
framework's own ``base.py`` replaces it when the branches are merged.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence

import numpy as np
from ompl import base as ob

__all__ = ["RobotScene"]


class RobotScene(ABC):
    """A robot in a map: how to build its space, test its states, and where its query and tip are.

    Attributes
    ----------
    kind : str
        The robot as the bench names it, e.g. ``"arm 7"``.
    space_name : str
        One line describing the state space, for tables.
    units : str
        The world's length unit (``world.units``).
    planner_range : float or None
        The planners' range in the space's distance; None keeps OMPL's default.
    """

    kind: str
    space_name: str
    units: str
    planner_range: float | None

    @abstractmethod
    def make_space(self) -> ob.StateSpace:
        """A new state space each call."""

    @abstractmethod
    def make_state_test(self) -> Callable[[ob.State], bool]:
        """The exact validity test for states of a :meth:`make_space` space."""

    @abstractmethod
    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """The query's start and goal states as value sequences."""

    @abstractmethod
    def tip_xy(self, rows: np.ndarray) -> np.ndarray:
        """``(n, 2)`` positions in the world of the robot's tip for ``n`` rows of state values."""
