"""Robots in a world, as OMPL sees them: a state space, an exact state test, a start and goal.

The layer above the adapters and the maps, below the post-processors and the
benchmark: ``ptr-ompl bench --robot KIND [ARGS ...]`` plans on these scenes.

* :mod:`.base`: :class:`RobotScene`, the interface every scene implements.
* :mod:`.planar`: ``box W H`` (SE(2)) and ``car dubins|reeds RADIUS`` over a polygon map.
* :mod:`.footprint`: the exact footprint test of a box.
* :mod:`.panda`: :class:`~ptr_ompl.robots.panda.PandaScene`, the Franka Panda of
  ``pybullet_data`` before a table and a shelf, checked by pybullet (the ``arm``
  extra: ``pip install 'ptr-ompl[arm]'``; imported only when the kind is built).
* :mod:`.rigid_body`: :class:`~.rigid_body.RodThroughWindow`, a rod in SE(3) through a window in a wall.
* :mod:`.kinematic_chain`: :class:`~.kinematic_chain.KinematicChain`, ``chain N``: OMPL's
  KinematicChainBenchmark (a planar chain of N links in a compound of N ``SO2StateSpace``, its horn).
* :mod:`.registry`: :data:`ROBOT_KINDS` and :func:`make_robot`.
"""

from .base import RobotScene
from .planar import BoxRobot, CarRobot
from .registry import MAPLESS_KINDS, ROBOT_KINDS, make_robot, needs_map, robot_args

__all__ = ["RobotScene", "BoxRobot", "CarRobot", "ROBOT_KINDS", "MAPLESS_KINDS", "make_robot", "needs_map",
           "robot_args"]
