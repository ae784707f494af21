"""Robot scenes: a robot, its obstacles and a query, as OMPL sees them (a state space, a validity test, a start and goal).

A scene implements :class:`RobotScene`, the interface ``ptr-ompl bench --robot KIND``
plans on; the example scripts and notebooks use the same scenes.

* :mod:`.panda`: :class:`~ptr_ompl.robots.panda.PandaScene`, the Franka Panda of
  ``pybullet_data`` before a table and a shelf, checked by pybullet (the ``arm``
  extra: ``pip install 'ptr-ompl[arm]'``).

Nothing here is imported by ``import ptr_ompl``: a scene loads its physics or
collision library when it is built.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from ompl import base as ob

__all__ = ["RobotScene"]


@runtime_checkable
class RobotScene(Protocol):
    """What a robot scene offers a planning script or the bench.

    ``kind`` is its name on the command line (``"panda"``), ``space_name`` a
    short description of its state space, ``units`` the unit of its
    coordinates (``"rad"``) and ``planner_range`` the range its planners use
    (None: OMPL's default, a fifth of the space's extent).
    """

    kind: str
    space_name: str
    units: str
    planner_range: float | None

    def make_space(self) -> ob.StateSpace:
        """A new state space with the robot's limits as bounds."""
        ...

    def make_state_test(self) -> Callable[[ob.State], bool]:
        """The validity test of one state: True when the robot is free of obstacles and of itself."""
        ...

    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """The query's start and goal, as values of the space's coordinates."""
        ...

    def tip_xy(self, rows: np.ndarray) -> np.ndarray:
        """The end effector's ``(n, 2)`` x, y for the ``(n, dim)`` configurations ``rows`` (for plots)."""
        ...
