"""OMPL's KinematicChainBenchmark as a robot scene: ``--robot chain N`` (issue 23, point 7).

The world of OMPL's own demo ``demos/KinematicChainBenchmark.cpp`` (Bryant Gipson and Mark Moll, Rice
University, 2013; read at ompl/ompl commit 054299cb), rebuilt in Python from its description:

* **The chain.** N links of length 1/N, based at the origin, in a compound of N ``SO2StateSpace``
  (weight 1 each, locked; the demo's ``KinematicChainSpace``). Value 0 is the first link's heading,
  value i (i >= 1) link i's turn relative to link i - 1, so link i points along ``q_0 + ... + q_i``.
* **The horn.** ``createHornEnvironment(N, log(N) / N)``: two polylines of N - 1 segments each, the
  walls of a curved tube about the start's curled chain. With ``w = 1 / N`` and ``eps = log(N) / N``,
  one starts at ``(w, -eps)`` with segments ``w (1 + pi eps)`` long, the other at ``(w, eps)`` with
  segments ``w (1 - pi eps)`` long; in both, segment k (k = 1 .. N - 1) points along ``k pi / N``.
* **The validity test** (its ``KinematicChainValidityChecker``): the chain is N + 1 segments, the N
  links and a segment 0.001 long beyond the tip along the last link; a state is valid when no two of
  those segments cross and none crosses a segment of the horn. Every pair is tested, neighbours
  included, with the demo's segment test (:func:`segments_cross`): parallel segments never cross
  (collinear overlaps and a link folded back onto its neighbour included), and a crossing at a
  segment's very end counts or not by the demo's ``FLT_EPSILON`` tolerances; neighbours, which share
  a joint exactly, therefore never cross. The test is the demo's predicate, evaluated in float64
  with the same operations (numpy, vectorized over the pairs): exact, no sampling.
* **The query:** start ``(0, pi/N, ..., pi/N)``, the chain curled inside the horn; goal
  ``(pi - 0.001, 0, ..., 0)``, the chain stretched out to the left.

What differs from the demo, and why:

* **The distance.** The demo's ``KinematicChainSpace::distance`` sums, over the joints, how far each
  joint moves in the plane (times the link length). A Python subclass of ``ob.CompoundStateSpace``
  can override ``distance``, but OMPL's C++ never calls it (measured with the 2.0.1 wheel:
  ``si.distance`` returns the compound's own distance beside a Python override returning 42), so
  here the planners, the motion validator's segment count and the path lengths use the compound's
  distance: the sum of the N joints' turns, in radians. The maximum extent is the compound's
  (N pi) in both, so the resolution's step is the same share of it, but the states a motion is
  tested at differ: the demo's distance weighs a joint by how far the joints beyond it move (a
  turn of the base by ``d`` moves the joints ``(N + 1) d / 2`` in all, a turn of the last joint
  ``d / N``), so it tests motions of the inner joints more densely than here and motions of the
  outer joints less; its planners' range and nearest neighbours use that distance too.
* **The projection.** The demo registers a random projection (``KinematicChainProjector``) for
  its KPIECE, EST and STRIDE runs; RRT and RRTConnect use none, and none is registered here.
* **The planners and their settings.** The demo benchmarks STRIDE, EST, KPIECE1, RRT and PRM for
  60 s each; the bench runs its own planner (``--planner``, stock RRT by default), with OMPL's
  default range and resolution as the demo (``planner_range`` None; resolution 0.01 unless
  ``--resolution`` is given).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from ompl import base as ob

from ..errors import ParameterError
from .base import RobotScene

__all__ = ["KinematicChain", "MAX_LINKS", "MIN_LINKS", "TIP_SEGMENT", "chain_segments", "horn_environment",
           "make_kinematic_chain", "segments_cross"]

MIN_LINKS = 2          # the horn has N - 1 segments per wall and eps = log(N) / N: none at N = 1
MAX_LINKS = 100        # a check tests (N + 1) N / 2 + 2 (N - 1)(N + 1) pairs: about 15,000 at N = 100
TIP_SEGMENT = 0.001    # the demo's short segment beyond the tip, along the last link (absolute length)
_DBL_EPSILON = float(np.finfo(np.float64).eps)
_FLT_EPSILON = float(np.finfo(np.float32).eps)
_BATCH = 2048          # rows per vectorized call of the batch test (bounds its temporaries' memory)


def horn_environment(links):
    """The demo's horn for ``links`` links: a ``(2 (N - 1), 4)`` array of segments ``x0, y0, x1, y1``.

    >>> horn = horn_environment(10)
    >>> horn.shape
    (18, 4)
    >>> horn[0, :2].round(6).tolist(), horn[9, :2].round(6).tolist()      # the walls' first points
    ([0.1, -0.230259], [0.1, 0.230259])
    """
    width, eps = 1.0 / links, math.log(links) / links
    walls = []
    for y0, scale in ((-eps, width * (1.0 + math.pi * eps)), (eps, width * (1.0 - math.pi * eps))):
        x, y, heading = width, y0, 0.0
        for _ in range(links - 1):
            heading += math.pi / links
            x1, y1 = x + math.cos(heading) * scale, y + math.sin(heading) * scale
            walls.append((x, y, x1, y1))
            x, y = x1, y1
    return np.array(walls, dtype=float).reshape(-1, 4)


def chain_segments(rows, link):
    """The chain's N + 1 segments (N links and the tip segment): ``(..., N + 1, 4)`` for ``(..., N)`` values.

    Positions are summed link by link from the base at the origin, in the demo's order of operations.

    >>> chain_segments([0.0, math.pi / 2], 0.5).round(6).tolist()
    [[0.0, 0.0, 0.5, 0.0], [0.5, 0.0, 0.5, 0.5], [0.5, 0.5, 0.5, 0.501]]
    """
    q = np.asarray(rows, dtype=float)
    heading = np.cumsum(q, axis=-1)
    c, s = np.cos(heading), np.sin(heading)
    shape = q.shape[:-1] + (q.shape[-1] + 2,)
    x, y = np.zeros(shape), np.zeros(shape)
    np.cumsum(c * link, axis=-1, out=x[..., 1:-1])
    np.cumsum(s * link, axis=-1, out=y[..., 1:-1])
    x[..., -1] = x[..., -2] + c[..., -1] * TIP_SEGMENT
    y[..., -1] = y[..., -2] + s[..., -1] * TIP_SEGMENT
    return np.stack([x[..., :-1], y[..., :-1], x[..., 1:], y[..., 1:]], axis=-1)


def segments_cross(a, b):
    """Whether segment ``a`` crosses segment ``b`` by the demo's ``intersectionTest`` (broadcast over ``...``).

    ``a`` and ``b`` are ``(..., 4)`` arrays ``x0, y0, x1, y1``. With ``r = a1 - a0``, ``u = b1 - b0``,
    ``d = r x u`` and ``w = a0 - b0``: parallel segments (``|d| < DBL_EPSILON``) never cross;
    otherwise they cross when both numerators ``r x w`` and ``u x w`` lie strictly between 0 and
    ``d`` (on ``d``'s side), with the demo's tolerance of ``FLT_EPSILON`` on each bound.

    >>> bool(segments_cross(np.array([0.0, 0.0, 1.0, 1.0]), np.array([0.0, 1.0, 1.0, 0.0])))
    True
    >>> bool(segments_cross(np.array([0.0, 0.0, 1.0, 0.0]), np.array([0.0, 0.0, 2.0, 0.0])))   # collinear
    False
    >>> bool(segments_cross(np.array([0.0, 0.0, 1.0, 0.0]), np.array([2.0, -1.0, 2.0, 1.0])))
    False
    """
    rx, ry = a[..., 2] - a[..., 0], a[..., 3] - a[..., 1]
    ux, uy = b[..., 2] - b[..., 0], b[..., 3] - b[..., 1]
    denom = rx * uy - ux * ry
    positive = denom > 0
    wx, wy = a[..., 0] - b[..., 0], a[..., 1] - b[..., 1]
    r_numer = rx * wy - ry * wx
    u_numer = ux * wy - uy * wx
    return ((np.abs(denom) >= _DBL_EPSILON)
            & ((r_numer < _FLT_EPSILON) != positive) & ((u_numer < _FLT_EPSILON) != positive)
            & ((r_numer - denom > -_FLT_EPSILON) != positive) & ((u_numer - denom > _FLT_EPSILON) != positive))


class KinematicChain(RobotScene):
    """OMPL's KinematicChainBenchmark world for ``links`` links (module docstring): space, test, query.

    Parameters
    ----------
    links : int
        The number of links N, from ``MIN_LINKS`` to ``MAX_LINKS`` (the demo's issue-23 case: 10).
    """

    units = "rad"               # a path's length is the compound's distance: the sum of the joints' turns
    planner_range = None        # OMPL's default, as in the demo

    def __init__(self, links):
        if isinstance(links, bool) or not isinstance(links, int) or not MIN_LINKS <= links <= MAX_LINKS:
            raise ParameterError(f"chain: the number of links {links!r} must be an integer from {MIN_LINKS} "
                                 f"to {MAX_LINKS}")
        self.links = links
        self.link_length = 1.0 / links
        self.environment = horn_environment(links)
        self.kind = f"chain {links}"
        self.space_name = (f"compound of {links} SO2StateSpace (OMPL's KinematicChainBenchmark: links 1/{links}, "
                           "the horn; distance: the sum of the joints' turns, not the demo's)")
        count = links + 1
        # every pair of the chain's own segments once, and each of them against every horn segment
        self._pairs = np.zeros((count, count + len(self.environment)), dtype=bool)
        self._pairs[:, :count] = np.triu(np.ones((count, count), dtype=bool), 1)
        self._pairs[:, count:] = True

    def __repr__(self):
        return f"KinematicChain({self.links})"

    def valid_rows(self, rows):
        """One boolean per row of ``rows`` (``(n, N)`` joint values): the demo's validity rule."""
        q = np.asarray(rows, dtype=float).reshape(-1, self.links)
        out = np.empty(len(q), dtype=bool)
        for lo in range(0, len(q), _BATCH):
            segments = chain_segments(q[lo:lo + _BATCH], self.link_length)
            horn = np.broadcast_to(self.environment, (len(segments), *self.environment.shape))
            others = np.concatenate([segments, horn], axis=1)
            crossing = segments_cross(segments[:, :, None, :], others[:, None, :, :]) & self._pairs
            out[lo:lo + _BATCH] = ~crossing.any(axis=(1, 2))
        return out

    def tip_xy(self, rows):
        """``(n, 2)`` tip positions (the end of link N) of ``n`` configurations."""
        return chain_segments(np.asarray(rows, dtype=float).reshape(-1, self.links), self.link_length)[:, -1, :2]

    # -- OMPL -----------------------------------------------------------------------------------

    def make_space(self) -> ob.StateSpace:
        """A new compound of N ``ob.SO2StateSpace()``, each of weight 1, locked (the demo's space)."""
        space = ob.CompoundStateSpace()
        for _ in range(self.links):
            space.addSubspace(ob.SO2StateSpace(), 1.0)
        space.lock()
        return space

    def make_state_test(self) -> Callable[[ob.State], bool]:
        """``test(state) -> bool``: the demo's validity rule for a state of a :meth:`make_space` space.

        The joints summed in plain Python floats (as the demo does, link by link), written into one
        buffer of segments whose tail is the horn, then one vectorized :func:`segments_cross` of the
        chain's segments against the buffer: 0.6x the time of building the segments with
        :func:`chain_segments` at each call (least CPU time of 5 runs over 400 states, N = 10).
        """
        index, link, pairs, count = range(self.links), self.link_length, self._pairs, self.links + 1
        cos, sin = math.cos, math.sin
        segments = np.empty((count + len(self.environment), 4))
        segments[count:] = self.environment
        chain, others = segments[:count, None, :], segments[None, :, :]

        def test(state):
            x = y = heading = 0.0
            joints = [0.0, 0.0]
            for i in index:
                heading += state[i].value
                x += cos(heading) * link
                y += sin(heading) * link
                joints += (x, y)
            joints += (x + cos(heading) * TIP_SEGMENT, y + sin(heading) * TIP_SEGMENT)
            p = np.array(joints).reshape(-1, 2)
            segments[:count, :2] = p[:-1]
            segments[:count, 2:] = p[1:]
            return not (segments_cross(chain, others) & pairs).any()

        return test

    def make_batch_test(self) -> Callable[[np.ndarray], np.ndarray]:
        """The same rule for ``(n, N)`` rows at once (:meth:`valid_rows`)."""
        return self.valid_rows

    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """The demo's query: start ``(0, pi/N, ..., pi/N)``, goal ``(pi - 0.001, 0, ..., 0)``."""
        start = (0.0,) + (math.pi / self.links,) * (self.links - 1)
        goal = (math.pi - 0.001,) + (0.0,) * (self.links - 1)
        return start, goal


def make_kinematic_chain(args):
    """The scene of ``--robot chain N``: :class:`KinematicChain` of N links (``args``: ``["N"]``)."""
    if len(args) != 1:
        raise ParameterError(f"--robot chain takes one argument N, the number of links ({MIN_LINKS} to "
                             f"{MAX_LINKS}); got {len(args)}: {list(args)!r}")
    try:
        links = int(str(args[0]).strip())
    except ValueError:
        links = None
    if links is None or not MIN_LINKS <= links <= MAX_LINKS:
        raise ParameterError(f"--robot chain N: N {args[0]!r} must be an integer from {MIN_LINKS} to {MAX_LINKS} "
                             "(the number of links)")
    return KinematicChain(links)
