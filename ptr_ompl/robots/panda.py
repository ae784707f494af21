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

The scene owns a pybullet connection: close it with :meth:`PandaScene.close`
or use the scene as a context manager. Needs the ``arm`` extra
(``pip install 'ptr-ompl[arm]'``, pybullet >= 3.2).

The cost of one check: ``python -m ptr_ompl.robots.panda`` prints the mean CPU
time on 2000 uniform random configurations (seed 0): 70-130 us in two runs on
a shared 2-core Xeon (load 6); ``examples/arm_pybullet.py`` prints the wall
time of its own run's calls (seed 0: 170-320 us under that load).
"""

from __future__ import annotations

import math
import time
from xml.etree import ElementTree
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from ompl import base as ob

from ..errors import RobotError
from .base import RobotScene

__all__ = ["PandaScene", "OBSTACLES", "QUERIES", "DEFAULT_QUERY", "DEFAULT_RESOLUTION", "HOME"]

ARM_JOINTS = 7
EE_LINK = "panda_grasptarget"      # the point between the fingertips; another URDF: its last link
FINGER_OPENING = 0.02              # metres per finger, held fixed (the fingers are not planned)
HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)    # the Panda's ready pose
# OMPL's default resolution (0.01 of the extent 13.4 rad: 0.134 rad) moves the hand 7-8 cm between two
# checked states when one of joints 1-4 moves alone at the start pose (more when several move), more
# than a shelf board is thick (2 cm); 0.005 halves that.
DEFAULT_RESOLUTION = 0.005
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


def _pybullet():
    try:
        import pybullet
        import pybullet_data
    except ImportError:
        raise RobotError("the Panda scene needs pybullet: pip install 'ptr-ompl[arm]'") from None
    return pybullet, pybullet_data


def _check_urdf(path):
    """RobotError unless ``path`` is an XML file whose root is ``<robot>`` (pybullet would print its parser's errors)."""
    if not path.is_file():
        raise RobotError(f"URDF {str(path)!r}: no such file")
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError, UnicodeDecodeError) as error:
        raise RobotError(f"URDF {str(path)!r} is not readable XML ({error})") from None
    if root.tag != "robot":
        raise RobotError(f"URDF {str(path)!r}: its root element is <{root.tag}>, not <robot>")


def _format(values):
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"


class _Closed:
    """Stands for pybullet in a closed scene: any use raises RobotError (the client id may be reused)."""

    def __getattr__(self, name):
        raise RobotError("the Panda scene is closed (its pybullet connection was disconnected)")


class PandaScene(RobotScene):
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
    units = "rad"
    planner_range = None

    def __init__(self, urdf: str | Path | None = None, *, query: str = DEFAULT_QUERY,
                 start: Sequence[float] | None = None, goal: Sequence[float] | None = None,
                 resolution: float = DEFAULT_RESOLUTION) -> None:
        pb, pybullet_data = _pybullet()
        if query not in QUERIES:
            raise RobotError(f"query {query!r} is not one of {sorted(QUERIES)}")
        self.urdf = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf" if urdf is None else Path(urdf)
        _check_urdf(self.urdf)
        self.query = query
        # how the command line names it (registry.make_panda's grammar); the default query goes unnamed
        self.kind = "panda" if query == DEFAULT_QUERY else f"panda query={query}"
        self.resolution = float(resolution)
        self._pb = pb
        self._client = pb.connect(pb.DIRECT)
        try:
            self._load(pb)
            self._start = self._configuration("start", start, QUERIES[query][0])
            self._goal = self._configuration("goal", goal, QUERIES[query][1])
        except BaseException:
            self.close()
            raise

    # -- building ---------------------------------------------------------------------------------

    def _load(self, pb):
        cid = self._client
        try:
            self._robot = pb.loadURDF(str(self.urdf), useFixedBase=True, flags=pb.URDF_USE_SELF_COLLISION,
                                      physicsClientId=cid)
        except pb.error:
            raise RobotError(f"URDF {str(self.urdf)!r}: pybullet cannot load it") from None
        infos = [pb.getJointInfo(self._robot, j, physicsClientId=cid) for j in range(pb.getNumJoints(self._robot, physicsClientId=cid))]
        movable = [info[0] for info in infos if info[2] in (pb.JOINT_REVOLUTE, pb.JOINT_PRISMATIC)]
        if len(movable) < ARM_JOINTS:
            raise RobotError(f"URDF {str(self.urdf)!r} has {len(movable)} movable joints; the scene plans {ARM_JOINTS}")
        self.joints = movable[:ARM_JOINTS]
        limits = []
        for j in self.joints:
            low, high = infos[j][8], infos[j][9]
            if not low < high:          # a continuous joint: URDF gives no limits
                low, high = -math.pi, math.pi
            limits.append((low, high))
        self.limits = tuple(limits)
        names = [info[12].decode() for info in infos]
        self._ee = names.index(EE_LINK) if EE_LINK in names else len(infos) - 1
        for j in movable[ARM_JOINTS:]:      # the fingers: held half open
            pb.resetJointState(self._robot, j, FINGER_OPENING, physicsClientId=cid)
        self._groups = self._rigid_groups(infos)
        self._obstacles = {}
        for name, boxes in OBSTACLES.items():
            shape = pb.createCollisionShapeArray([pb.GEOM_BOX] * len(boxes), halfExtents=[b[0] for b in boxes],
                                                 collisionFramePositions=[b[1] for b in boxes], physicsClientId=cid)
            self._obstacles[pb.createMultiBody(0, shape, physicsClientId=cid)] = name

    def _rigid_groups(self, infos):
        """Each link's rigid body: the index of the nearest planned joint's link at or above it (-1: the base).

        Links that move together (welded by fixed joints, or moved by a joint
        held fixed) form one body; a body touching itself or its neighbour in
        the chain is not a collision.
        """
        planned = set(self.joints)
        group = {-1: -1}
        for j, info in enumerate(infos):        # URDF order: a parent comes before its children
            group[j] = j if j in planned else group[info[16]]
        parent = {g: group[infos[g][16]] for g in set(group.values()) if g >= 0}
        self._adjacent = {(g, p) for g, p in parent.items()} | {(p, g) for g, p in parent.items()}
        return group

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
            if self._within_limits(q) and self.is_valid(q) \
                    and np.linalg.norm(np.subtract(self.ee_xyz([q])[0], target)) <= IK_TOLERANCE:
                return tuple(float(v) for v in q)
        return None

    def _configuration(self, label, values, target):
        if values is None:
            q = self._solve_ik(target)
            if q is None:
                raise RobotError(f"{label}: no collision-free inverse kinematics solution puts the hand at "
                                 f"{_format(target)} within {IK_TOLERANCE} m in {self.urdf.name}")
            return q
        q = tuple(float(v) for v in values)
        if len(q) != ARM_JOINTS or not all(math.isfinite(v) for v in q):
            raise RobotError(f"{label} {values!r} must be {ARM_JOINTS} finite joint values")
        if not self._within_limits(q):
            raise RobotError(f"{label} configuration {_format(q)} lies outside the joint limits of {self.urdf.name}")
        hits = self.collisions(q)
        if hits:
            raise RobotError(f"{label} configuration {_format(q)} is in collision: {hits[0]}")
        return q

    def _within_limits(self, q):
        return all(lo <= v <= hi for v, (lo, hi) in zip(q, self.limits))

    # -- checking ---------------------------------------------------------------------------------

    def _set(self, q):
        self._pb.resetJointStatesMultiDof(self._robot, self.joints, [[v] for v in q], physicsClientId=self._client)

    def _contacts(self, q):
        """The penetrating contacts at ``q`` that count: ``(other body, link, other link, depth)``."""
        pb, cid, robot = self._pb, self._client, self._robot
        self._set(q)
        pb.performCollisionDetection(physicsClientId=cid)
        found = []
        for contact in pb.getContactPoints(bodyA=robot, physicsClientId=cid):
            depth = contact[8]
            if depth >= 0.0:        # pybullet also reports pairs within its contact margin
                continue
            other, link, other_link = contact[2], contact[3], contact[4]
            if other == robot:
                a, b = self._groups[link], self._groups[other_link]
                if a == b or (a, b) in self._adjacent:
                    continue
            found.append((other, link, other_link, depth))
        return found

    def is_valid(self, q: Sequence[float]) -> bool:
        """True when the arm at joint values ``q`` penetrates neither an obstacle nor itself."""
        return not self._contacts(q)

    def collisions(self, q: Sequence[float]) -> list[str]:
        """What the arm at ``q`` collides with, in words (an empty list when it is free)."""
        pb, cid = self._pb, self._client

        def link_name(link):
            return "base" if link < 0 else pb.getJointInfo(self._robot, link, physicsClientId=cid)[12].decode()

        words = []
        for other, link, other_link, depth in self._contacts(q):
            what = self._obstacles.get(other, "itself") if other != self._robot else f"its link {link_name(other_link)}"
            words.append(f"link {link_name(link)} penetrates {what} by {-depth * 1000:.1f} mm")
        return words

    # -- the RobotScene interface -----------------------------------------------------------------

    def make_space(self) -> ob.StateSpace:
        """A new ``RealVectorStateSpace(7)`` bounded by the joint limits."""
        space = ob.RealVectorStateSpace(ARM_JOINTS)
        bounds = ob.RealVectorBounds(ARM_JOINTS)
        for i, (lo, hi) in enumerate(self.limits):
            bounds.setLow(i, lo)
            bounds.setHigh(i, hi)
        space.setBounds(bounds)
        return space

    def make_state_test(self) -> Callable[[ob.State], bool]:
        """``test(state) -> bool``: :meth:`is_valid` of a state of :meth:`make_space`'s space."""
        contacts = self._contacts

        def test(state):
            return not contacts(state[0:ARM_JOINTS])

        return test

    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """The start and goal joint values (checked free of collision)."""
        return self._start, self._goal

    def ee_xyz(self, rows: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        """The hand's ``(n, 3)`` positions (metres) for the ``(n, 7)`` joint values ``rows``."""
        pb, cid = self._pb, self._client
        out = []
        for q in np.asarray(rows, dtype=float).reshape(-1, ARM_JOINTS):
            self._set(q)
            out.append(pb.getLinkState(self._robot, self._ee, computeForwardKinematics=True, physicsClientId=cid)[4])
        return np.array(out, dtype=float).reshape(-1, 3)

    def tip_xy(self, rows: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        """The hand's ``(n, 2)`` x, y (metres), for plots."""
        return self.ee_xyz(rows)[:, :2]

    def obstacle_boxes(self) -> list[tuple[str, tuple[float, float, float], tuple[float, float, float]]]:
        """Every obstacle box as ``(name, half extents, centre)``, for drawing."""
        return [(name, half, centre) for name, boxes in OBSTACLES.items() for half, centre in boxes]

    def seconds_per_check(self, samples: int = 2000, *, seed: int = 0) -> float:
        """Mean CPU seconds of one :meth:`is_valid` call on ``samples`` uniform random configurations.

        CPU time (``time.process_time``), so that other load on a shared machine
        does not count. Random configurations collide more often, and deeper,
        than a planner's: each contact costs pybullet time, so this is an upper
        figure for a planning run.
        """
        rng = np.random.default_rng(seed)
        low, high = np.array(self.limits).T
        rows = rng.uniform(low, high, size=(samples, ARM_JOINTS))
        t0 = time.process_time()
        for q in rows:
            self.is_valid(q)
        return (time.process_time() - t0) / samples

    # -- lifetime ---------------------------------------------------------------------------------

    def close(self) -> None:
        """Disconnect from the physics server; safe to call twice. A closed scene raises RobotError when used."""
        pb = self._pb
        if isinstance(pb, _Closed):
            return
        self._pb = _Closed()
        if pb.isConnected(self._client):
            pb.disconnect(self._client)

    def __enter__(self) -> PandaScene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


if __name__ == "__main__":
    with PandaScene() as scene:
        start, goal = scene.start_goal()
        print(f"{scene.urdf.name}: joints {scene.joints}, start {_format(start)}, goal {_format(goal)}")
        print(f"{scene.seconds_per_check() * 1e6:.1f} us CPU per check (2000 uniform random configurations, seed 0)")
