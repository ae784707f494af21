"""Robots for the bench (issue 16): scenes that give a state space, an exact state test and a query.

Minimal: the framework's ``__init__.py`` (branch bench-robots) replaces this when merged.
"""

from .base import RobotScene
from .planar_arm import PlanarArm, make_planar_arm

__all__ = ["PlanarArm", "RobotScene", "make_planar_arm"]
