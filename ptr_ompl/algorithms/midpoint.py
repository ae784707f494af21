"""Midpoint and bidirectional interpolation: PTR that moves waypoints onto their legs, as pure functions.

* :func:`midpoint_interpolation`: *post triangular processing of midpoint
  interpolation* (Kang, Lim & Jung, Applied Sciences 11(18):8483, 2021). Where
  PTR's shortcut from a waypoint to the one two ahead is blocked, the parent in
  between is replaced by two points on its legs, as far from it as a free
  connecting segment allows (first the legs' midpoints, then halving the
  distance to the parent).
* :func:`bidirectional_interpolation`: the same pass run forward and backward
  along the path (Jung et al., Sensors 21(21):7425, 2021).

Every step replaces a piece of the path by a piece that is no longer (by the
triangle inequality in a metric space, by comparing lengths in any other) and
whose new segments were all tested in the path's direction, so the results
are valid and never longer than the input. The callables are those of
:mod:`ptr_ompl.algorithms.primitives`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import math

from .budget import Budget
from .options import check_fraction, check_int, check_positive, check_tolerance
from .primitives import CountedConnect, Point, crosses_example_wall, linear_interpolate  # noqa: F401 (doctests)
from .stats import Stats

__all__ = [
    "DEFAULT_MIDPOINT_FRACTION",
    "DEFAULT_MIDPOINT_TOLERANCE",
    "DEFAULT_MAX_PASSES",
    "midpoint_interpolation",
    "bidirectional_interpolation",
]

# Midpoint interpolation halves the distance to the parent until it is below
# this fraction of the longer leg (1/2, 1/4, ..., 1/64 of the leg: six tries).
DEFAULT_MIDPOINT_FRACTION = 1.0 / 64.0
# Passes of the midpoint methods stop when one shortens the path by less than
# this share of its length, or after this many passes (on a curved optimum,
# such as corners rounded by a clearance, every pass finds smaller corners).
DEFAULT_MIDPOINT_TOLERANCE = 1e-4
DEFAULT_MAX_PASSES = 100


def _halvings(a, v, b, distance, resolution, fraction):
    """How many interpolation points to try on the legs ``a -> v`` and ``v -> b``: 1/2, 1/4, ... of each leg."""
    if resolution is None:
        return max(1, math.floor(-math.log2(fraction) + 1e-9))     # the last try is >= fraction
    longest = max(float(distance(v, b)), float(distance(a, v)))
    if not longest > resolution:
        return 0
    # the k-th try lies longest / 2**k from the parent; stop once that is below the resolution
    return max(1, math.floor(math.log2(longest / resolution)))


class _Space:
    """The callables of one run and the two rules that depend on the space (see :func:`midpoint_interpolation`)."""

    def __init__(self, can_connect, interpolate, distance, symmetric, metric):
        self.can_connect, self.interpolate, self.distance = can_connect, interpolate, distance
        self.symmetric, self.metric = symmetric, metric

    def before(self, a, v, share):
        """The point ``share`` of the leg ``a -> v`` away from ``v``, on the motion ``a -> v`` itself."""
        if self.symmetric:
            return self.interpolate(v, a, share)
        return self.interpolate(a, v, 1.0 - share)

    def no_longer(self, old, new):
        """Whether the piece ``new`` is no longer than ``old`` (always, by the triangle inequality, in a metric space)."""
        if self.metric:
            return True
        d = self.distance
        return math.fsum(d(x, y) for x, y in zip(new[:-1], new[1:])) <= math.fsum(
            d(x, y) for x, y in zip(old[:-1], old[1:]))


def _interpolation_pass(path, space, resolution, fraction, stats, budget, backward=False):
    """One pass of Kang, Lim & Jung's method over ``path`` (a list, changed in place); True if it changed.

    The pass moves its focus from start to goal, or (``backward``) from goal
    to start; either way every triple is ``a -> v -> b`` in the path's
    order and every motion is tested in that direction. Stops where
    ``budget`` refused a test: every change so far was tested.
    """
    can_connect = space.can_connect
    changed = False
    i = len(path) - 2 if backward else 1          # the vertex v in the middle of the triple
    while 1 <= i < len(path) - 1 and not budget.stopped:
        a, v, b = path[i - 1], path[i], path[i + 1]
        if space.no_longer((a, v, b), (a, b)) and can_connect(a, b):
            del path[i]                           # PTR: rewire child -> ancestor
            stats.removed += 1
            changed = True
            if backward:
                i -= 1                            # the focus stays: its next parent is a
            continue
        replaced = False
        for k in range(1, _halvings(a, v, b, space.distance, resolution, fraction) + 1):
            share = 0.5 ** k
            p, q = space.before(a, v, share), space.interpolate(v, b, share)
            # the leg on the focus' side first, as the paper's pass meets them
            first, second = ((q, b), (a, p)) if backward else ((a, p), (q, b))
            # p and q lie on free legs, but rounding can move them off by an ulp: test all three
            if (space.no_longer((a, v, b), (a, p, q, b)) and can_connect(p, q) and can_connect(*first)
                    and can_connect(*second)):
                path[i:i + 1] = [p, q]
                stats.removed += 1
                stats.inserted += 2
                changed = True
                replaced = True
                break
        # the focus moves one point on: forward to p (the next triple is p -> q -> b); backward to q,
        # so the next triple is a -> p -> q, whose middle p took v's place
        if not backward:
            i += 1
        elif not replaced:
            i -= 1
    return changed


def _run_passes(points, can_connect, interpolate, distance, resolution, fraction, tolerance, max_passes,
                max_checks, max_time, stats, both_ways, symmetric, metric, budget=None):
    """The passes of the midpoint methods: forward only, or alternately forward and backward."""
    resolution = check_positive(resolution, "resolution", allow_none=True)
    fraction = check_fraction(fraction, "fraction")
    tolerance = check_tolerance(tolerance)
    max_passes = check_int(max_passes, "max_passes", 1)
    stats = stats if stats is not None else Stats()
    budget = Budget(max_checks, max_time) if budget is None else budget
    path = list(points)
    space = _Space(CountedConnect(can_connect, stats, budget), interpolate, distance, bool(symmetric), bool(metric))

    def length():
        return math.fsum(float(distance(a, b)) for a, b in zip(path[:-1], path[1:]))

    current = length() if tolerance > 0.0 else 0.0
    quiet = 0                                   # passes in a row that changed (next to) nothing
    forward = True
    while len(path) >= 3 and stats.passes < max_passes and quiet < (2 if both_ways else 1) and not budget.stopped:
        stats.passes += 1
        changed = _interpolation_pass(path, space, resolution, fraction, stats, budget, backward=not forward)
        if changed and tolerance > 0.0:
            previous, current = current, length()
            changed = previous - current > tolerance * previous
        quiet = 0 if changed else quiet + 1
        forward = not forward if both_ways else True
    stats.stopped = budget.stopped
    return path


def midpoint_interpolation(points: Sequence[Point], can_connect: Callable[[Point, Point], bool],
                           interpolate: Callable[[Point, Point, float], Point] = linear_interpolate,
                           distance: Callable[..., float] = math.dist, *,
                           resolution: float | None = None, fraction: float = DEFAULT_MIDPOINT_FRACTION,
                           tolerance: float = DEFAULT_MIDPOINT_TOLERANCE, max_passes: int = DEFAULT_MAX_PASSES,
                           max_checks: int | None = None, max_time: float | None = None,
                           stats: Stats | None = None, symmetric: bool = True, metric: bool = True,
                           budget: Budget | None = None) -> list[Point]:
    """Shorten a path by post triangular processing of midpoint interpolation; return the new points.

    The method of Kang, Lim & Jung (Applied Sciences 11(18):8483, 2021). A pass
    moves a focus ``t`` along the path. If the segment from ``child = R[t]``
    to ``ancestor = R[t+2]`` is free, the ``parent`` between them is deleted
    (PTR) and the focus stays. Otherwise the parent is replaced by two
    interpolation points, ``p`` on the leg toward the child and ``q`` on the
    leg toward the ancestor, both the same fraction of their leg away from the
    parent: the legs' midpoints first, then halving the distance to the parent
    (1/2, 1/4, 1/8, ...) until the first free segment ``p``-``q``, or until
    the distance drops below the resolution (the parent then stays). The
    focus then moves one point on. Passes repeat until one changes nothing,
    or shortens the path by less than ``tolerance`` times its length: where
    the shortest path is curved (a clearance rounds every corner, an obstacle
    is round), each pass would find a smaller corner to cut.

    Parameters
    ----------
    points : sequence
        Waypoints in order (any objects the callables accept).
    can_connect : callable
        ``can_connect(a, b) -> bool``: the straight segment ``a``-``b`` is free.
    interpolate : callable, optional
        ``interpolate(a, b, t)``: the point a fraction ``t`` of the way from
        ``a`` to ``b`` (default: linear, for coordinate sequences).
    distance : callable, optional
        ``distance(a, b) -> float`` (default: Euclidean), for the resolution
        and the tolerance.
    resolution : float or None, keyword-only
        Stop halving once the interpolation points are closer than this to the
        parent (in ``distance`` units; the distance of the first point on the
        longer leg counts). None (default): halve until ``fraction`` of the
        longer leg, which suits any map scale.
    fraction : float, keyword-only
        The smallest share of a leg tried when ``resolution`` is None
        (default :data:`DEFAULT_MIDPOINT_FRACTION`, 1/64: six tries).
    tolerance : float, keyword-only
        A pass that shortens the path by less than this share of its length
        counts as changing nothing (default
        :data:`DEFAULT_MIDPOINT_TOLERANCE`; 0: the paper's rule, stop only
        when nothing changes, which on a curved optimum takes ``max_passes``
        passes and many inserted points).
    max_passes : int, keyword-only
        Stop after this many passes even if the last one still changed the
        path (default :data:`DEFAULT_MAX_PASSES`).
    max_checks : int or None, keyword-only
        Call ``can_connect`` at most this many times (default None: no
        limit). When it runs out, the pass in progress stops where it is and
        the path so far is returned: every change was tested, so it is valid
        and no longer than the input.
    max_time : float or None, keyword-only
        Stop the same way after this many seconds (monotonic clock; None: no limit).
    stats : Stats, optional, keyword-only
        Filled with passes, checks, removed and inserted points, and
        ``stopped`` when a budget ran out.
    symmetric : bool, keyword-only
        ``interpolate(b, a, t)`` is the point ``interpolate(a, b, 1 - t)``
        (default True). False (a Dubins car's space, where ``a -> b`` is
        another curve than ``b -> a``): points on a leg are interpolated in
        the path's direction, so they lie on the motion the path makes.
    metric : bool, keyword-only
        ``distance`` has the triangle inequality (default True), so a
        shortcut is never longer than the piece it replaces. False: every
        replacement is compared with ``distance`` in the path's direction
        first and made only if it is no longer.
    budget : Budget or None, keyword-only
        A :class:`~ptr_ompl.algorithms.budget.Budget` of motion checks to
        spend instead of one made from ``max_checks`` and ``max_time`` (a
        post-processor passes the one of its call).

    Returns
    -------
    list
        The new waypoints; the first and last are the input's own objects.

    Examples
    --------
    A wall from (2, 0) up to (2, 4) between (0, 0) and (4, 0), passed via (2, 5):

    >>> free = lambda a, b: not crosses_example_wall(a, b)
    >>> path = midpoint_interpolation([(0.0, 0.0), (2.0, 5.0), (4.0, 0.0)], free)
    >>> [tuple(round(c, 2) for c in p) for p in path]
    [(0.0, 0.0), (2.0, 4.04), (4.0, 0.0)]
    >>> midpoint_interpolation([(0.0, 0.0), (2.0, 5.0), (4.0, 0.0)], free, max_checks=0)
    [(0.0, 0.0), (2.0, 5.0), (4.0, 0.0)]
    >>> midpoint_interpolation([(0.0, 0.0), (1.0, 1.0)], free)
    [(0.0, 0.0), (1.0, 1.0)]
    >>> midpoint_interpolation([], free)
    []
    """
    return _run_passes(points, can_connect, interpolate, distance, resolution, fraction, tolerance, max_passes,
                       max_checks, max_time, stats, both_ways=False, symmetric=symmetric, metric=metric,
                       budget=budget)


def bidirectional_interpolation(points: Sequence[Point], can_connect: Callable[[Point, Point], bool],
                                interpolate: Callable[[Point, Point, float], Point] = linear_interpolate,
                                distance: Callable[..., float] = math.dist, *,
                                resolution: float | None = None, fraction: float = DEFAULT_MIDPOINT_FRACTION,
                                tolerance: float = DEFAULT_MIDPOINT_TOLERANCE, max_passes: int = DEFAULT_MAX_PASSES,
                                max_checks: int | None = None, max_time: float | None = None,
                                stats: Stats | None = None, symmetric: bool = True, metric: bool = True,
                                budget: Budget | None = None) -> list[Point]:
    """Shorten a path by bidirectional interpolation; return the new points.

    The forward process is the pass of :func:`midpoint_interpolation`; the
    backward process runs the same pass from the goal toward the start (Jung
    et al., Sensors 21(21):7425, 2021). Forward and backward passes alternate
    until two in a row change nothing (or gain less than ``tolerance``), or
    ``max_passes`` passes ran, counting each direction as one. The backward
    pass only visits the triples in the other order: ``can_connect(a, b)``
    is always asked in the path's direction, so it works where a motion
    ``a -> b`` differs from ``b -> a``. The options (budgets, ``symmetric``
    and ``metric`` included) are those of :func:`midpoint_interpolation`.

    >>> free = lambda a, b: not crosses_example_wall(a, b)
    >>> path = bidirectional_interpolation([(0.0, 0.0), (2.0, 5.0), (4.0, 0.0)], free)
    >>> [tuple(round(c, 2) for c in p) for p in path]
    [(0.0, 0.0), (2.0, 4.0), (4.0, 0.0)]
    """
    return _run_passes(points, can_connect, interpolate, distance, resolution, fraction, tolerance, max_passes,
                       max_checks, max_time, stats, both_ways=True, symmetric=symmetric, metric=metric,
                       budget=budget)

