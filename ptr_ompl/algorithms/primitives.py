"""Shared pieces of the interpolating post-processors: the callables they take and a counting wrapper.

Every function of :mod:`~ptr_ompl.algorithms.midpoint`, :mod:`~ptr_ompl.algorithms.subsequence` and
:mod:`~ptr_ompl.algorithms.vertex_pulling` takes scalar callables: ``can_connect(a, b) -> bool`` (the
straight segment ``a``-``b`` is free), ``interpolate(a, b, t) -> point`` (the point a fraction ``t`` of
the way from ``a`` to ``b``) and ``distance(a, b) -> float``. The steps that test many segments at once
also take optional batched forms, which a vectorized geometry (a polygon map's GEOS calls) answers much
faster: ``connect_many(points, pairs) -> bools`` and ``distance_many(points, pairs) -> floats`` for the
segments ``points[i]``-``points[j]`` of the ``(i, j)`` pairs, and ``interpolate_many(starts, ends,
fractions) -> points``. By default they call the scalar ones in a loop (:func:`connect_each` and
friends). Nothing here imports OMPL: points are opaque objects.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

__all__ = [
    "linear_interpolate",
    "linear_interpolate_many",
    "euclidean_distance_many",
    "connect_each",
    "interpolate_each",
    "distance_each",
    "CountedConnect",
    "Geometry",
    "crosses_example_wall",
    "Point",
]

#: A waypoint of the pure algorithms: any object the caller's callables accept (an OMPL state, an (x, y) tuple).
Point = TypeVar("Point")


# -- callables ------------------------------------------------------------------------------------


def linear_interpolate(a, b, t):
    """The point a fraction ``t`` of the way from ``a`` to ``b`` (coordinate sequences), as a tuple.

    >>> linear_interpolate((0.0, 0.0), (4.0, 2.0), 0.25)
    (1.0, 0.5)
    """
    return tuple(float(x) + t * (float(y) - float(x)) for x, y in zip(a, b))


def linear_interpolate_many(starts, ends, fractions):
    """Batched :func:`linear_interpolate` (coordinate sequences in, a list of tuples out)."""
    if len(starts) == 0:
        return []
    a = np.asarray(starts, dtype=float)
    b = np.asarray(ends, dtype=float)
    t = np.asarray(fractions, dtype=float).reshape(-1, 1)
    return [tuple(row) for row in (a + t * (b - a)).tolist()]


def euclidean_distance_many(points, pairs):
    """Euclidean lengths of the segments ``points[i]``-``points[j]`` (coordinate sequences), as a list."""
    if len(pairs) == 0:
        return []
    xy = np.asarray(points, dtype=float)
    index = np.asarray(pairs, dtype=np.intp)
    return np.sqrt(((xy[index[:, 1]] - xy[index[:, 0]]) ** 2).sum(axis=1)).tolist()


def connect_each(can_connect):
    """A ``connect_many(points, pairs)`` that calls the scalar ``can_connect(a, b)`` once per pair."""

    def connect_many(points, pairs):
        return [bool(can_connect(points[i], points[j])) for i, j in pairs]

    return connect_many


def interpolate_each(interpolate):
    """An ``interpolate_many`` (list out) that calls the scalar ``interpolate(a, b, t)`` once per point."""

    def interpolate_many(starts, ends, fractions):
        return [interpolate(a, b, float(t)) for a, b, t in zip(starts, ends, fractions)]

    return interpolate_many


def distance_each(distance):
    """A ``distance_many(points, pairs)`` that calls the scalar ``distance(a, b)`` once per pair."""

    def distance_many(points, pairs):
        return [float(distance(points[i], points[j])) for i, j in pairs]

    return distance_many



# -- counting ---------------------------------------------------------------------------------------


class CountedConnect:
    """Wraps ``can_connect`` so that every segment test is counted in ``stats`` and asked of ``budget``.

    ``budget`` (a :class:`~ptr_ompl.algorithms.budget.Budget`, or None)
    may refuse a test: it is then answered False (blocked) without running.
    """

    def __init__(self, can_connect, stats, budget=None):
        self._can_connect = can_connect
        self.stats = stats
        self.budget = budget

    def __call__(self, a, b):
        if self.budget is not None and not self.budget.grant(1):
            return False
        self.stats.checks += 1
        self.stats.test_calls += 1
        return bool(self._can_connect(a, b))


class Geometry:
    """The callables of one call, counting every segment test in ``stats``.

    ``budget`` (a :class:`~ptr_ompl.algorithms.budget.Budget`, or None)
    is asked before every test; the tests it refuses (a batch is cut to
    what is left) are answered False (blocked) without running.
    """

    def __init__(self, can_connect, interpolate, distance, connect_many, interpolate_many, distance_many, stats,
                 budget=None):
        self.budget = budget
        self._can_connect = can_connect
        self.interpolate = interpolate
        self.distance = distance
        self._connect_many = connect_many if connect_many is not None else connect_each(can_connect)
        self.interpolate_many = interpolate_many if interpolate_many is not None else interpolate_each(interpolate)
        self.distance_many = distance_many if distance_many is not None else distance_each(distance)
        self.stats = stats

    @property
    def stopped(self):
        """True once the budget refused a test."""
        return self.budget is not None and bool(self.budget.stopped)

    def can_connect(self, a, b):
        if self.budget is not None and not self.budget.grant(1):
            return False
        self.stats.checks += 1
        self.stats.test_calls += 1
        return bool(self._can_connect(a, b))

    def connect_many(self, points, pairs):
        count = len(pairs)
        if count == 0:
            return []
        granted = count if self.budget is None else self.budget.grant(count)
        if granted == 0:
            return [False] * count
        self.stats.test_calls += 1
        self.stats.checks += granted
        result = [bool(x) for x in self._connect_many(points, list(pairs[:granted]))]
        if len(result) != granted:
            raise ValueError(f"connect_many returned {len(result)} results for {granted} segments")
        return result + [False] * (count - granted)

    def reversed(self):
        """The same geometry for the path read backwards: every test, point and length is the forward one.

        In the reversed path a step ``x -> y`` is the path's own motion
        ``y -> x``: ``can_connect(x, y)`` asks ``can_connect(y, x)``,
        ``interpolate(x, y, t)`` is ``interpolate(y, x, 1 - t)`` and
        ``distance(x, y)`` is ``distance(y, x)``. An algorithm that sweeps a
        reversed path with it tests every motion in the path's direction,
        also where ``a -> b`` and ``b -> a`` are different curves. The stats
        and the budget are shared.
        """
        forward = self

        def can_connect(a, b):
            return forward._can_connect(b, a)

        def interpolate(a, b, t):
            return forward.interpolate(b, a, 1.0 - t)

        def distance(a, b):
            return forward.distance(b, a)

        def connect_many(points, pairs):
            return forward._connect_many(points, [(j, i) for i, j in pairs])

        def interpolate_many(starts, ends, fractions):
            return forward.interpolate_many(ends, starts, [1.0 - float(t) for t in fractions])

        def distance_many(points, pairs):
            return forward.distance_many(points, [(j, i) for i, j in pairs])

        return Geometry(can_connect, interpolate, distance, connect_many, interpolate_many, distance_many,
                        self.stats, self.budget)

    def lengths(self, path):
        return [float(d) for d in self.distance_many(path, [(i, i + 1) for i in range(len(path) - 1)])]

    def length(self, path):
        return math.fsum(self.lengths(path)) if len(path) > 1 else 0.0



def crosses_example_wall(a, b):
    """The doctests' obstacle: does segment a-b touch the wall x = 2, 0 <= y <= 4, or go below y = 0?"""
    (ax, ay), (bx, by) = a, b
    if min(ay, by) < 0.0:
        return True
    if ax == bx:
        return ax == 2.0 and max(ay, by) >= 0.0 and min(ay, by) <= 4.0
    if (ax - 2.0) * (bx - 2.0) > 0.0:
        return False
    y = ay + (2.0 - ax) * (by - ay) / (bx - ax)
    return 0.0 <= y <= 4.0

