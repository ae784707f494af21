"""An arm from a URDF in a pybullet DIRECT server, checked by pybullet's collision detection: what the arm scenes share.

:class:`PybulletArm` loads a URDF with a fixed base at the origin (without its
visual elements, :func:`~ptr_ompl.robots.urdf.collision_urdf`), plans some of
its movable joints and holds the others, adds obstacles made of boxes,
spheres and cylinders, and offers what OMPL needs
(:class:`~ptr_ompl.robots.RobotScene`):

* the joint space, ``ob.RealVectorStateSpace(n)`` bounded by the URDF's joint
  limits (a continuous joint: ``[-pi, pi]``);
* a validity test: the planned joints are set, pybullet's collision detection
  runs once, and a state is invalid when a link penetrates an obstacle, or two
  links penetrate each other that the self-collision rule does not exempt.
  The rule is an SRDF's ``disable_collisions`` pairs when the scene has one,
  else the scene's own: links that move together (welded by fixed joints, or
  moved by a joint held fixed) form one body, and a body touching itself or
  its neighbour in the chain is not a collision.

Subclasses (:class:`~ptr_ompl.robots.panda.PandaScene`,
:class:`~ptr_ompl.robots.moveit_scene.MoveItScene`) choose the joints, the
obstacles, the start and the goal in :meth:`PybulletArm._build`. A scene owns
a pybullet connection: close it with :meth:`~PybulletArm.close` or use it as
a context manager. Needs the ``arm`` extra (``pip install 'ptr-ompl[arm]'``,
pybullet >= 3.2).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, Self

import numpy as np

from ompl import base as ob

from ..errors import RobotError
from .base import RobotScene
from .moveit_yaml import Primitive
from .urdf import Srdf, check_urdf, collision_urdf, read_srdf, urdf_joints

__all__ = ["PybulletArm", "DEFAULT_RESOLUTION", "EE_LINK", "pybullet_modules", "format_q"]

EE_LINK = "panda_grasptarget"      # the point between the fingertips; another URDF: its last link
# OMPL's default resolution (0.01 of the extent 13.4 rad: 0.134 rad) moves the Panda's hand 7-8 cm between
# two checked states when one of joints 1-4 moves alone at the ready pose (more when several move), more
# than a shelf board is thick (2 cm); 0.005 halves that.
DEFAULT_RESOLUTION = 0.005


def pybullet_modules() -> tuple[Any, Any]:
    """``(pybullet, pybullet_data)``, or RobotError naming the extra that brings them."""
    try:
        import pybullet
        import pybullet_data
    except ImportError:
        raise RobotError("the Panda scene needs pybullet: pip install 'ptr-ompl[arm]'") from None
    return pybullet, pybullet_data


def format_q(values: Iterable[float]) -> str:
    """Joint values for a message: ``(0.1, -0.785, ...)``."""
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"


class _Closed:
    """Stands for pybullet in a closed scene: any use raises RobotError (the client id may be reused)."""

    def __getattr__(self, name):
        raise RobotError("the Panda scene is closed (its pybullet connection was disconnected)")


class PybulletArm(RobotScene):
    """A URDF's arm in a pybullet DIRECT server (see the module's docstring); subclasses fill :meth:`_build`.

    Attributes set while loading: ``urdf`` (the file), ``urdf_joints`` (its joints as
    :class:`~ptr_ompl.robots.urdf.UrdfJoint`), ``srdf`` (an :class:`~ptr_ompl.robots.urdf.Srdf` or None),
    ``resolution``, ``joint_index`` (a joint's name -> its pybullet index), ``movable`` (the movable joints'
    indices), ``link_names`` (a link's index -> its name; -1: the base), and once :meth:`_plan` ran, ``joints``
    (the planned joints' indices, in the state's order), ``limits`` (their ``(low, high)``), ``joint_names``.
    """

    units = "rad"
    planner_range = None
    _start: tuple[float, ...]
    _goal: tuple[float, ...]

    def __init__(self, urdf: str | Path | None = None, *, srdf: str | Path | None = None,
                 resolution: float = DEFAULT_RESOLUTION) -> None:
        pb, pybullet_data = pybullet_modules()
        self.urdf = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf" if urdf is None else Path(urdf)
        root = check_urdf(self.urdf)
        self.urdf_joints = urdf_joints(root)
        self.srdf: Srdf | None = None if srdf is None else read_srdf(srdf)
        self.resolution = float(resolution)
        self._pb = pb
        self._client = pb.connect(pb.DIRECT)
        try:
            self._load_robot(pb, root)
            self._build()
        except BaseException:
            self.close()
            raise

    def _build(self) -> None:
        """Choose the planned joints (:meth:`_plan`), hold the others, add obstacles, set ``_start``/``_goal``."""
        raise NotImplementedError

    # -- loading ----------------------------------------------------------------------------------

    def _load_robot(self, pb, root):
        cid = self._client
        with collision_urdf(self.urdf, root) as copy:
            try:
                self._robot = pb.loadURDF(str(copy), useFixedBase=True, flags=pb.URDF_USE_SELF_COLLISION,
                                          physicsClientId=cid)
            except pb.error:
                raise RobotError(f"URDF {str(self.urdf)!r}: pybullet cannot load it") from None
        self._infos = [pb.getJointInfo(self._robot, j, physicsClientId=cid)
                       for j in range(pb.getNumJoints(self._robot, physicsClientId=cid))]
        self.link_names = {-1: pb.getBodyInfo(self._robot, physicsClientId=cid)[0].decode(),
                           **{info[0]: info[12].decode() for info in self._infos}}
        self.joint_index = {info[1].decode(): info[0] for info in self._infos}
        self.movable = [info[0] for info in self._infos if info[2] in (pb.JOINT_REVOLUTE, pb.JOINT_PRISMATIC)]
        names = [info[12].decode() for info in self._infos]
        self._ee = names.index(EE_LINK) if EE_LINK in names else len(self._infos) - 1
        self._obstacles: dict[int, str] = {}

    def _plan(self, joints: Sequence[int]) -> None:
        """Plan the joints ``joints`` (pybullet indices, in this order); set the self-collision rule."""
        self.joints = list(joints)
        self.joint_names = tuple(self.joint_name(j) for j in self.joints)
        self.limits = tuple(self.joint_limits(j) for j in self.joints)
        self._exempt = self._srdf_pairs() if self.srdf is not None else self._rigid_pairs()

    def joint_name(self, j: int) -> str:
        """The URDF's name of joint ``j`` (a pybullet index)."""
        return self._infos[j][1].decode()

    def joint_limits(self, j: int) -> tuple[float, float]:
        """The URDF's ``(lower, upper)`` limits of joint ``j`` (a continuous joint, which has none: ``(-pi, pi)``)."""
        low, high = self._infos[j][8], self._infos[j][9]
        return (low, high) if low < high else (-math.pi, math.pi)

    def _hold(self, j: int, value: float) -> None:
        """Hold joint ``j`` (not planned) at ``value``."""
        self._pb.resetJointState(self._robot, j, value, physicsClientId=self._client)

    def _rigid_pairs(self):
        """The scene's own rule: link pairs in one rigid body, or in neighbouring bodies of the chain."""
        planned = set(self.joints)
        group = {-1: -1}
        for j, info in enumerate(self._infos):        # URDF order: a parent comes before its children
            group[j] = j if j in planned else group[info[16]]
        parent = {g: group[self._infos[g][16]] for g in set(group.values()) if g >= 0}
        adjacent = {(g, p) for g, p in parent.items()} | {(p, g) for g, p in parent.items()}
        return {(a, b) for a in group for b in group if group[a] == group[b] or (group[a], group[b]) in adjacent}

    def _srdf_pairs(self):
        """The SRDF's rule: the link pairs its ``disable_collisions`` names (and a link with itself)."""
        srdf = self.srdf
        assert srdf is not None
        names = self.link_names
        return {(a, b) for a in names for b in names if a == b or not srdf.allows(names[a], names[b])}

    def _add_obstacle(self, name: str, solids: Sequence[Primitive]) -> None:
        """One fixed body named ``name`` made of ``solids`` (poses in the robot's base frame)."""
        pb, cid = self._pb, self._client
        kinds = {"box": pb.GEOM_BOX, "sphere": pb.GEOM_SPHERE, "cylinder": pb.GEOM_CYLINDER}
        shapes = [kinds[s.shape] for s in solids]
        radii = [s.dimensions[0] if s.shape == "sphere" else s.dimensions[1] if s.shape == "cylinder" else 0.0
                 for s in solids]
        half = [[d / 2 for d in s.dimensions] if s.shape == "box" else [0.0, 0.0, 0.0] for s in solids]
        lengths = [s.dimensions[0] if s.shape == "cylinder" else 0.0 for s in solids]
        extra = {} if all(s.shape == "box" for s in solids) else {"radii": radii, "lengths": lengths}
        shape = pb.createCollisionShapeArray(shapes, halfExtents=half, collisionFramePositions=[s.pose.position for s in solids],
                                             collisionFrameOrientations=[s.pose.orientation for s in solids],
                                             physicsClientId=cid, **extra)
        if shape < 0:
            raise RobotError(f"pybullet cannot build obstacle {name!r}")
        self._obstacles[pb.createMultiBody(0, shape, physicsClientId=cid)] = name

    def within_limits(self, q: Sequence[float]) -> bool:
        """True when every planned joint value lies within its limits."""
        return all(lo <= v <= hi for v, (lo, hi) in zip(q, self.limits))

    # -- checking ---------------------------------------------------------------------------------

    def _set(self, q):
        self._pb.resetJointStatesMultiDof(self._robot, self.joints, [[v] for v in q], physicsClientId=self._client)

    def _contacts(self, q):
        """The penetrating contacts at ``q`` that count: ``(other body, link, other link, depth)``."""
        pb, cid, robot, exempt = self._pb, self._client, self._robot, self._exempt
        self._set(q)
        pb.performCollisionDetection(physicsClientId=cid)
        found = []
        for contact in pb.getContactPoints(bodyA=robot, physicsClientId=cid):
            depth = contact[8]
            if depth >= 0.0:        # pybullet also reports pairs within its contact margin
                continue
            other, link, other_link = contact[2], contact[3], contact[4]
            if other == robot and (link, other_link) in exempt:
                continue
            found.append((other, link, other_link, depth))
        return found

    def is_valid(self, q: Sequence[float]) -> bool:
        """True when the arm at joint values ``q`` penetrates neither an obstacle nor itself."""
        return not self._contacts(q)

    def collisions(self, q: Sequence[float]) -> list[str]:
        """What the arm at ``q`` collides with, in words (an empty list when it is free)."""
        words = []
        for other, link, other_link, depth in self._contacts(q):
            what = self._obstacles.get(other, "itself") if other != self._robot else f"its link {self.link_names[other_link]}"
            words.append(f"link {self.link_names[link]} penetrates {what} by {-depth * 1000:.1f} mm")
        return words

    # -- the RobotScene interface -----------------------------------------------------------------

    def make_space(self) -> ob.StateSpace:
        """A new ``RealVectorStateSpace(n)`` over the planned joints, bounded by their limits."""
        space = ob.RealVectorStateSpace(len(self.joints))
        bounds = ob.RealVectorBounds(len(self.joints))
        for i, (lo, hi) in enumerate(self.limits):
            bounds.setLow(i, lo)
            bounds.setHigh(i, hi)
        space.setBounds(bounds)
        return space

    def make_state_test(self) -> Callable[[ob.State], bool]:
        """``test(state) -> bool``: :meth:`is_valid` of a state of :meth:`make_space`'s space."""
        contacts, n = self._contacts, len(self.joints)

        def test(state):
            return not contacts(state[0:n])

        return test

    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """The start and goal joint values."""
        return self._start, self._goal

    def ee_xyz(self, rows: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        """The hand's ``(n, 3)`` positions (metres) for the ``(n, dim)`` joint values ``rows``."""
        pb, cid = self._pb, self._client
        out = []
        for q in np.asarray(rows, dtype=float).reshape(-1, len(self.joints)):
            self._set(q)
            out.append(pb.getLinkState(self._robot, self._ee, computeForwardKinematics=True, physicsClientId=cid)[4])
        return np.array(out, dtype=float).reshape(-1, 3)

    def tip_xy(self, rows: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
        """The hand's ``(n, 2)`` x, y (metres), for plots."""
        return self.ee_xyz(rows)[:, :2]

    def seconds_per_check(self, samples: int = 2000, *, seed: int = 0) -> float:
        """Mean CPU seconds of one :meth:`is_valid` call on ``samples`` uniform random configurations.

        CPU time (``time.process_time``), so that other load on a shared machine
        does not count. Random configurations collide more often, and deeper,
        than a planner's: each contact costs pybullet time, so this is an upper
        figure for a planning run.
        """
        rng = np.random.default_rng(seed)
        low, high = np.array(self.limits).T
        rows = rng.uniform(low, high, size=(samples, len(self.joints)))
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

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
