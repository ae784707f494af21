"""The Franka Panda before a table and a shelf, checked by pybullet: an arm user's planning problem.

:class:`PandaScene` loads the Panda of ``pybullet_data`` (or any URDF with at
least 7 movable joints) with a fixed base into a pybullet physics server in
DIRECT mode (no window), adds a table and a two-by-two shelf of boxes on it,
and offers what OMPL needs (:class:`~ptr_ompl.robots.RobotScene`):

* the joint space, ``ob.RealVectorStateSpace(7)`` bounded by the URDF's joint limits;
* a validity test: the arm's joints are set, pybullet's collision detection
  runs once, and a state is invalid when a link penetrates the table or the
  shelf, or two links that are not neighbours in the kinematic chain
  penetrate each other (links welded by fixed joints, and the fingers, which
  are held half open, count as one);
* a start and a goal from pybullet's inverse kinematics: the hand in one
  compartment of the shelf and then in the compartment above and across the
  divider, so that the straight joint-space motion between them collides.

The loading, checking and lifetime are :class:`~ptr_ompl.robots.pybullet_arm.PybulletArm`'s,
shared with the MoveIt scenes. The scene owns a pybullet connection: close it
with :meth:`PandaScene.close` or use the scene as a context manager. Needs the ``arm`` extra
(``pip install 'ptr-ompl[arm]'``, pybullet >= 3.2).

The cost of one check: ``python -m ptr_ompl.robots.panda`` prints the mean CPU
time on 2000 uniform random configurations (seed 0): 70-130 us in two runs on
a shared 2-core Xeon (load 6); ``examples/arm_pybullet.py`` prints the wall
time of its own run's calls (seed 0: 170-320 us under that load).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import RobotError
from .moveit_yaml import Pose, Primitive
from .pybullet_arm import DEFAULT_RESOLUTION, PybulletArm, format_q, pybullet_modules

__all__ = ["PandaScene", "OBSTACLES", "QUERIES", "DEFAULT_QUERY", "DEFAULT_RESOLUTION", "HOME"]

ARM_JOINTS = 7
FINGER_OPENING = 0.02              # metres per finger, held fixed (the fingers are not planned)
HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)    # the Panda's ready pose
IK_TOLERANCE = 0.005               # metres between the IK solution's hand and the target
IK_ITERATIONS = 200
IK_REFINEMENTS = 5                 # IK calls per seed, each from the last one's answer

BOARD = 0.01                       # half thickness of every shelf board (metres)
SHELF_X, SHELF_DEPTH = 0.65, 0.15  # centre and half depth of the shelf along x
SHELF_HALF_WIDTH, SHELF_HALF_HEIGHT = 0.40, 0.45
OBSTACLES = {
    # name: boxes as (half extents, centre), metres, in the robot's base frame (z up, the arm faces +x)
    "table": [((0.40, 0.60, 0.02), (0.65, 0.0, -0.02))],
    "shelf": [
        ((SHELF_DEPTH, SHELF_HALF_WIDTH, BOARD), (SHELF_X, 0.0, 0.30)),              # middle board
        ((SHELF_DEPTH, SHELF_HALF_WIDTH, BOARD), (SHELF_X, 0.0, 0.60)),              # upper board
        ((SHELF_DEPTH, SHELF_HALF_WIDTH, BOARD), (SHELF_X, 0.0, 0.90)),              # top
        ((BOARD, SHELF_HALF_WIDTH, SHELF_HALF_HEIGHT), (SHELF_X + SHELF_DEPTH, 0.0, 0.45)),   # back
        ((SHELF_DEPTH, BOARD, SHELF_HALF_HEIGHT), (SHELF_X, SHELF_HALF_WIDTH, 0.45)),  # left side
        ((SHELF_DEPTH, BOARD, SHELF_HALF_HEIGHT), (SHELF_X, -SHELF_HALF_WIDTH, 0.45)),  # right side
        ((SHELF_DEPTH, BOARD, SHELF_HALF_HEIGHT), (SHELF_X, 0.0, 0.45)),               # divider
    ],
}
HAND_FORWARD = (0.0, math.pi / 2, 0.0)     # roll, pitch, yaw of a hand that points along +x
QUERIES = {
    # name: the hand's start and goal positions (metres): at the mouth of a compartment (the shelf starts
    # at x = 0.5), pointing in; a straight joint-space motion between the two collides
    "shelf": ((0.50, -0.20, 0.15), (0.50, 0.20, 0.45)),         # lower right -> upper left
    "shelf_top": ((0.50, 0.20, 0.15), (0.50, -0.20, 0.75)),     # lower left -> top right
    # upper right -> upper left: across the divider only (issue 23's long tail on the arm; at the lower
    # level, z = 0.15, the straight joint-space motion between the IK solutions is free)
    "divider": ((0.50, -0.20, 0.45), (0.50, 0.20, 0.45)),
}
DEFAULT_QUERY = "shelf"


class PandaScene(PybulletArm):
    """The Panda (or the arm of ``urdf``) before a table and a shelf, in a pybullet DIRECT server.

    Parameters
    ----------
    urdf : str or Path, optional
        The robot's URDF; default ``pybullet_data``'s ``franka_panda/panda.urdf``.
        Its first 7 movable joints are planned; the others are held fixed.
    query : str
        A name in :data:`QUERIES`: where the hand starts and ends (solved by IK).
    start, goal : sequence of 7 floats, optional
        Joint values that replace the query's IK solution.
    resolution : float
        The validity checking resolution the scene recommends
        (``si.setStateValidityCheckingResolution``), a fraction of the space's extent.

    Raises
    ------
    RobotError
        ``urdf`` does not exist or pybullet cannot load it, it has fewer than 7
        movable joints, the query is unknown or has no collision-free IK solution,
        or ``start``/``goal`` is outside the joint limits or in collision.
    """

    kind = "panda"
    space_name = "R^7 (Franka Panda joint angles)"

    def __init__(self, urdf: str | Path | None = None, *, query: str = DEFAULT_QUERY,
                 start: Sequence[float] | None = None, goal: Sequence[float] | None = None,
                 resolution: float = DEFAULT_RESOLUTION) -> None:
        pybullet_modules()
        if query not in QUERIES:
            raise RobotError(f"query {query!r} is not one of {sorted(QUERIES)}")
        self.query = query
        # how the command line names it (registry.make_panda's grammar); the default query goes unnamed
        self.kind = "panda" if query == DEFAULT_QUERY else f"panda query={query}"
        self._values = (start, goal)
        super().__init__(urdf, resolution=resolution)

    # -- building ---------------------------------------------------------------------------------

    def _build(self):
        if len(self.movable) < ARM_JOINTS:
            raise RobotError(f"URDF {str(self.urdf)!r} has {len(self.movable)} movable joints; the scene plans {ARM_JOINTS}")
        self._plan(self.movable[:ARM_JOINTS])
        for j in self.movable[ARM_JOINTS:]:      # the fingers: held half open
            self._hold(j, FINGER_OPENING)
        for name, boxes in OBSTACLES.items():
            self._add_obstacle(name, [Primitive("box", tuple(2 * h for h in half), Pose(centre)) for half, centre in boxes])
        start, goal = self._values
        self._start = self._configuration("start", start, QUERIES[self.query][0])
        self._goal = self._configuration("goal", goal, QUERIES[self.query][1])

    def _solve_ik(self, target):
        """Joint values that put the hand at ``target`` pointing into the shelf, collision-free, or None."""
        pb, cid, robot = self._pb, self._client, self._robot
        orientation = pb.getQuaternionFromEuler(HAND_FORWARD)
        low, high = [lo for lo, _ in self.limits], [hi for _, hi in self.limits]
        ranges = [hi - lo for lo, hi in self.limits]
        azimuth = math.atan2(target[1], target[0])
        seeds = [(azimuth, *HOME[1:])] + [(azimuth, a, 0.0, b, 0.0, c, HOME[6])
                                          for a in (-0.5, 0.0, 0.5) for b in (-2.4, -1.6) for c in (1.6, 2.4)]
        for seed in seeds:
            q = seed
            for _ in range(IK_REFINEMENTS):
                self._set(q)
                q = pb.calculateInverseKinematics(robot, self._ee, target, orientation, lowerLimits=low,
                                                  upperLimits=high, jointRanges=ranges, restPoses=list(seed),
                                                  maxNumIterations=IK_ITERATIONS, residualThreshold=1e-6,
                                                  physicsClientId=cid)[:ARM_JOINTS]
            if self.within_limits(q) and self.is_valid(q) \
                    and np.linalg.norm(np.subtract(self.ee_xyz([q])[0], target)) <= IK_TOLERANCE:
                return tuple(float(v) for v in q)
        return None

    def _configuration(self, label, values, target):
        if values is None:
            q = self._solve_ik(target)
            if q is None:
                raise RobotError(f"{label}: no collision-free inverse kinematics solution puts the hand at "
                                 f"{format_q(target)} within {IK_TOLERANCE} m in {self.urdf.name}")
            return q
        q = tuple(float(v) for v in values)
        if len(q) != ARM_JOINTS or not all(math.isfinite(v) for v in q):
            raise RobotError(f"{label} {values!r} must be {ARM_JOINTS} finite joint values")
        if not self.within_limits(q):
            raise RobotError(f"{label} configuration {format_q(q)} lies outside the joint limits of {self.urdf.name}")
        hits = self.collisions(q)
        if hits:
            raise RobotError(f"{label} configuration {format_q(q)} is in collision: {hits[0]}")
        return q

    def obstacle_boxes(self) -> list[tuple[str, tuple[float, float, float], tuple[float, float, float]]]:
        """Every obstacle box as ``(name, half extents, centre)``, for drawing."""
        return [(name, half, centre) for name, boxes in OBSTACLES.items() for half, centre in boxes]


if __name__ == "__main__":
    with PandaScene() as scene:
        start, goal = scene.start_goal()
        print(f"{scene.urdf.name}: joints {scene.joints}, start {format_q(start)}, goal {format_q(goal)}")
        print(f"{scene.seconds_per_check() * 1e6:.1f} us CPU per check (2000 uniform random configurations, seed 0)")
