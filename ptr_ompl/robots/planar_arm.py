"""A planar arm of N equal links based at a map's start: the bench's ``--robot arm N`` (issue 16).

The arm's state is N joint angles, a compound of N ``ob.SO2StateSpace()``
(each wraps at ±pi, values in ``[-pi, pi)``). Angle 0 is the base joint's,
measured from the world's x axis; angle ``i`` (i >= 1) is link i's turn
*relative to link i - 1* (0: straight on). So link i points along
``theta_i = q_0 + ... + q_i`` and joint ``k`` lies at
``start + L * sum_{i < k} (cos theta_i, sin theta_i)``, with the base at the
map's start point and each link of length ``L = 1.25 |goal - start| / N``: the
stretched arm reaches 1.25 times the distance from start to goal.

A configuration is valid when

* every link lies in the map's free region (closed: touching an obstacle or
  the map's border is free, entering an obstacle or leaving the map is not),
  tested exactly with one GEOS predicate on the arm's polyline;
* no two non-adjacent links meet (closed segments) and no link folds back
  onto its neighbour (a relative angle of exactly ±pi): GEOS's exact
  ``is_simple`` on the same polyline, the tip on the base tested apart.

The query: the start is the arm stretched towards the goal, turned about its
base (steps of half a degree, nearest first) until valid; where no turn of
the stretched arm fits (an arm longer than the map allows), it is bent into
an arc of equal relative angles, ever more curved, and turned again. The goal
is found by damped least-squares inverse kinematics for the tip at the map's
goal, from a fixed set of seeded initial guesses (seed ``IK_SEED``, most of
them laid along the map's shortest path): of the solutions whose arm is valid
and whose tip lies within ``IK_TOLERANCE x reach`` of the goal, the one nearest
the start in joint space is kept. A map with no valid start or goal raises
:class:`~ptr_ompl.errors.StateSpaceError` naming the map and what failed; the
first test is whether the shortest free path to the goal is longer than the
arm (map1 and map4 of the paper: 1444 px for a 224 px arm, 1075 px for 650).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from ompl import base as ob

from ..errors import ParameterError, PathError, StateSpaceError
from ..maps import shortest_path
from .base import RobotScene

__all__ = [
    "self_free",
    "PLANNER_RANGE",
    "IK_SEED",
    "IK_SEEDS",
    "IK_TOLERANCE",
    "MAX_LINKS",
    "MIN_LINKS",
    "REACH_FACTOR",
    "PlanarArm",
    "joint_positions",
    "make_planar_arm",
    "wrap_angles",
]

MIN_LINKS, MAX_LINKS = 1, 10
REACH_FACTOR = 1.25          # the stretched arm's length over |goal - start|
IK_SEED = 0
IK_SEEDS = 2048              # initial guesses for the goal's inverse kinematics
_IK_PATH_SEEDS = 1536        # of which along the map's shortest path, with noise
_IK_NOISE = 1.5              # the largest noise on those, in radians (standard deviation)
IK_TOLERANCE = 1e-9          # the goal tip's distance to world.goal, over the reach
_IK_DAMPING = 0.05           # damped least squares: lambda over the reach
_IK_STEPS = 200
_TURN_STEPS = 720            # base turns tried for the start: half a degree apart
_BENDS = 36                  # arc curvatures tried for the start when the stretched arm fits nowhere


def wrap_angles(angles):
    """``angles`` wrapped into ``[-pi, pi)``, the range of an SO(2) value.

    >>> wrap_angles([math.pi, -math.pi, 3 * math.pi / 2, 0.5]).tolist() == [-math.pi, -math.pi, -math.pi / 2, 0.5]
    True
    """
    wrapped = np.mod(np.asarray(angles, dtype=float) + math.pi, 2 * math.pi) - math.pi
    return np.where(wrapped >= math.pi, -math.pi, wrapped)


def joint_positions(angles, base, link):
    """The arm's joints, base first and tip last: ``(..., N + 1, 2)`` for ``(..., N)`` joint angles.

    >>> joint_positions([0.0, math.pi / 2], (1.0, 1.0), 2.0).round(12).tolist()
    [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0]]
    """
    theta = np.cumsum(np.asarray(angles, dtype=float), axis=-1)
    steps = np.stack([np.cos(theta), np.sin(theta)], axis=-1) * link
    joints = np.cumsum(steps, axis=-2) + np.asarray(base, dtype=float)
    shape = joints.shape[:-2] + (1, 2)
    return np.concatenate([np.broadcast_to(np.asarray(base, dtype=float), shape), joints], axis=-2)


def _nearest_first(count, step):
    """``0, step, -step, 2 step, -2 step, ...`` up to ``+-count x step``."""
    k = np.arange(1, count + 1) * step
    return np.concatenate([[0.0], np.stack([k, -k], axis=1).ravel()])


def self_free(lines, joints):
    """Whether each arm crosses itself nowhere: no two non-adjacent links meet, no link folds onto the next.

    GEOS's ``is_simple`` on the arm's polyline is that rule (checked against a
    pairwise segment test in tests/test_planar_arm.py) except for a closed
    polyline, which it calls simple: the tip on the base is tested apart.
    """
    return shapely.is_simple(lines) & (joints[..., -1, :] != joints[..., 0, :]).any(axis=-1)


PLANNER_RANGE = 0.1        # rad: the planners' range in the joint space (see PlanarArm.__init__)


class PlanarArm(RobotScene):
    """A planar arm of ``links`` equal links based at ``world.start``, tip to reach ``world.goal``.

    Parameters
    ----------
    world : PolygonMap
        The map; the arm's base is its start, the goal tip its goal.
    links : int
        The number of links N, from ``MIN_LINKS`` to ``MAX_LINKS``.

    See the module docstring for the joint angles, the validity rule and the query.
    """

    def __init__(self, world, links):
        if isinstance(links, bool) or not isinstance(links, int) or not MIN_LINKS <= links <= MAX_LINKS:
            raise ParameterError(f"arm: the number of links {links!r} must be an integer from {MIN_LINKS} to {MAX_LINKS}")
        self.world = world
        self.links = links
        self.base = np.array(world.start, dtype=float)
        self.reach = REACH_FACTOR * math.dist(world.start, world.goal)
        self.link_length = self.reach / links
        self.kind = f"arm {links}"
        self.space_name = (f"compound of {links} SO2StateSpace (planar arm, links {REACH_FACTOR:g} x "
                           f"|goal - start| / {links} = {self.link_length:.6g} {world.units})")
        self.units = "rad"            # a path's length is in the joint space (sum of joint turns), not the map
        # OMPL's default range (0.2 x N pi: 4.4 rad at N = 7) made stock RRT solve 0 of 5 seeds on the
        # work cell: start and goal lie ~2 rad apart, so every goal-biased step tries the straight motion,
        # which collides. 0.1 rad: 20/20 (N = 7) and 19/20 (N = 10) in 5 s, seeds 0-19 (0.25: 6/6, 4/6)
        self.planner_range = PLANNER_RANGE
        self._query = None

    def __repr__(self):
        return f"PlanarArm({self.world.name or 'map'!r}, {self.links} links of {self.link_length:.6g} {self.world.units})"

    @property
    def where(self):
        """The map's name for messages."""
        return str(self.world.source) if self.world.source is not None else (self.world.name or "map")

    # -- geometry -------------------------------------------------------------------------------

    def joints(self, angles):
        """The joints (base first, tip last) of configurations: ``(..., N + 1, 2)`` for ``(..., N)`` angles."""
        return joint_positions(angles, self.base, self.link_length)

    def tip_xy(self, rows):
        """``(n, 2)`` tip positions of ``n`` configurations (rows of N joint angles)."""
        return self.joints(np.asarray(rows, dtype=float).reshape(-1, self.links))[:, -1, :]

    def valid_rows(self, rows):
        """One boolean per configuration in ``rows`` (``(n, N)`` finite joint angles): the validity rule."""
        q = np.asarray(rows, dtype=float).reshape(-1, self.links)
        p = self.joints(q)
        segments = np.stack([p[:, :-1], p[:, 1:]], axis=2).reshape(-1, 2, 2)
        ok = self.world.finite_segments_free(segments).reshape(len(q), self.links).all(axis=1)
        ok[ok] = self_free(shapely.linestrings(p[ok]), p[ok])
        return ok

    # -- OMPL -----------------------------------------------------------------------------------

    def make_space(self):
        """A new compound of N ``ob.SO2StateSpace()``, each of weight 1, locked."""
        space = ob.CompoundStateSpace()
        for _ in range(self.links):
            space.addSubspace(ob.SO2StateSpace(), 1.0)
        space.lock()
        return space

    def make_state_test(self):
        """``test(state) -> bool``: the exact validity rule for a state of a :meth:`make_space` space.

        Forward kinematics in plain Python (N <= 10 links: cheaper than numpy's
        per-call overhead), then two GEOS predicates on the arm's polyline:
        inside the free region, and simple.
        """
        idx, link, (bx, by) = range(self.links), self.link_length, self.world.start
        polyline_free = self.world.finite_polyline_free
        cos, sin = math.cos, math.sin
        is_simple, linestring, nan_allow = shapely.lib.is_simple, shapely.lib.linestrings, np.intc(0)

        def test(state):
            x, y, heading = bx, by, 0.0
            joints = [(x, y)]
            for i in idx:
                heading += state[i].value
                x += link * cos(heading)
                y += link * sin(heading)
                joints.append((x, y))
            p = np.array(joints)
            return (bool(polyline_free(p)) and bool(is_simple(linestring(p, nan_allow)))
                    and (x != bx or y != by))

        return test

    def start_goal(self):
        """``(start, goal)``: the query's joint angles (module docstring), found once; StateSpaceError if none."""
        if self._query is None:
            path = self._shortest_path()          # first: it tells when no arm can reach the goal at all
            start = self._find_start()
            self._query = (tuple(start.tolist()), tuple(self._find_goal(start, path).tolist()))
        return self._query

    # -- the query ------------------------------------------------------------------------------

    def _no_arm(self, which, why):
        return StateSpaceError(f"{self.where}: no valid {which} for a planar arm of {self.links} links of "
                               f"{self.link_length:.6g} {self.world.units} based at {self.world.start}: {why}")

    def _shortest_path(self):
        """The map's shortest free path from start to goal; StateSpaceError when it is longer than the reach."""
        try:
            path = np.asarray(shortest_path(self.world), dtype=float)
        except PathError:
            raise self._no_arm("goal", f"no free path leads from the base to the goal {self.world.goal}") from None
        length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
        if length > self.reach:
            raise self._no_arm("goal", f"the shortest free path to the goal {self.world.goal} is {length:.6g} "
                                       f"{self.world.units} long, more than the arm's reach {self.reach:.6g} "
                                       f"({REACH_FACTOR:g} x |goal - start|), and a valid arm is a free path of that length")
        return path

    def _find_start(self):
        heading = math.atan2(self.world.goal[1] - self.base[1], self.world.goal[0] - self.base[0])
        turns = _nearest_first(_TURN_STEPS // 2, 2 * math.pi / _TURN_STEPS)[:_TURN_STEPS]
        bend_limit = 2 * math.pi / self.links if self.links > 1 else 0.0
        bends = _nearest_first(_BENDS, bend_limit / (_BENDS + 1))
        for bend in bends:
            rows = np.full((len(turns), self.links), bend)
            rows[:, 0] = heading + turns
            rows = wrap_angles(rows)
            ok = np.flatnonzero(self.valid_rows(rows))
            if ok.size:
                return rows[ok[0]]
        raise self._no_arm("start", f"the stretched arm, turned, and arcs bent up to {math.degrees(bend_limit):.4g} "
                                    "degrees in all, each collide with an obstacle, leave the map or cross themselves")

    def _along_path(self, path):
        """The arm laid along ``path`` (a polyline from the base to the goal), its joints spread evenly on it."""
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        s = np.linspace(0.0, cum[-1], self.links + 1)
        joints = np.stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])], axis=1)
        step = np.diff(joints, axis=0)
        heading = np.arctan2(step[:, 1], step[:, 0])
        return np.concatenate([heading[:1], np.diff(heading)])

    def _ik_seeds(self, start, path):
        # Random arms seldom thread the gaps of a cluttered map; arms laid along the shortest path
        # (its links shorter than the arm's, the IK then bends the slack in) mostly do.
        rng = np.random.default_rng(IK_SEED)
        noise = np.linspace(0.0, _IK_NOISE, _IK_PATH_SEEDS)[:, None] * rng.standard_normal((_IK_PATH_SEEDS, self.links))
        guided = self._along_path(path) + noise
        others = IK_SEEDS - 1 - _IK_PATH_SEEDS
        spread = np.linspace(0.1, math.pi, others)[:, None]
        rows = rng.uniform(-1.0, 1.0, (others, self.links)) * spread
        rows[:, 0] = rng.uniform(-math.pi, math.pi, others)
        return wrap_angles(np.vstack([start, guided, rows]))

    def _solve_ik(self, q):
        """Damped least squares, batched over the rows of ``q``; then Gauss-Newton steps to polish."""
        goal, link = np.asarray(self.world.goal, dtype=float), self.link_length
        for step in range(_IK_STEPS):
            damping = (_IK_DAMPING * self.reach) ** 2 if step < _IK_STEPS - 20 else (1e-9 * self.reach) ** 2
            theta = np.cumsum(q, axis=1)
            c, s = np.cos(theta), np.sin(theta)
            ex = goal[0] - self.base[0] - link * c.sum(axis=1)
            ey = goal[1] - self.base[1] - link * s.sum(axis=1)
            jx = -link * np.cumsum(s[:, ::-1], axis=1)[:, ::-1]     # d tip_x / d q_i
            jy = link * np.cumsum(c[:, ::-1], axis=1)[:, ::-1]
            a, b, d = (jx * jx).sum(1) + damping, (jx * jy).sum(1), (jy * jy).sum(1) + damping
            det = a * d - b * b
            y0, y1 = (d * ex - b * ey) / det, (a * ey - b * ex) / det
            q = q + jx * y0[:, None] + jy * y1[:, None]
        return wrap_angles(q)

    def _find_goal(self, start, path):
        q = self._solve_ik(self._ik_seeds(start, path))
        reached = np.linalg.norm(self.tip_xy(q) - np.asarray(self.world.goal), axis=1) <= IK_TOLERANCE * self.reach
        candidates = np.flatnonzero(reached)
        ok = candidates[self.valid_rows(q[candidates])] if candidates.size else candidates
        if ok.size:
            # the valid arm nearest the start (OMPL's distance: the sum of the joints' turns), first in seed order
            turns = np.abs(wrap_angles(q[ok] - start)).sum(axis=1)
            return q[ok[np.argmin(turns)]]
        raise self._no_arm("goal", f"inverse kinematics for the tip at {self.world.goal} from {IK_SEEDS} initial "
                                   f"guesses (seed {IK_SEED}) reached it from {candidates.size}, and each of those "
                                   "arms collides with an obstacle, leaves the map or crosses itself")


def make_planar_arm(world, args):
    """The scene of ``--robot arm N``: a :class:`PlanarArm` of N links in ``world``, its query found.

    ``args`` is the list of the robot's arguments, ``["N"]``. Raises
    ParameterError for a bad N and StateSpaceError when the map has no valid
    start or goal configuration.
    """
    if len(args) != 1:
        raise ParameterError(f"--robot arm takes one argument N, the number of links ({MIN_LINKS} to {MAX_LINKS}); "
                             f"got {len(args)}: {list(args)!r}")
    text = str(args[0]).strip()
    try:
        links = int(text)
    except ValueError:
        links = None
    if links is None or not MIN_LINKS <= links <= MAX_LINKS:
        raise ParameterError(f"--robot arm N: N {args[0]!r} must be an integer from {MIN_LINKS} to {MAX_LINKS} "
                             "(the number of links)")
    arm = PlanarArm(world, links)
    arm.start_goal()
    return arm
