"""Midpoint and bidirectional interpolation: PTR that moves waypoints onto their legs, as pure functions.

* :func:`midpoint_interpolation`: *post triangular processing of midpoint
  interpolation* (Kang, Lim & Jung, Applied Sciences 11(18):8483, 2021). Where
  PTR's shortcut from a waypoint to the one two ahead is blocked, the parent in
  between is replaced by two points on its legs, as far from it as a free
  connecting segment allows (first the legs' midpoints, then halving the
  distance to the parent).
* :func:`bidirectional_interpolation`: the same pass run forward and backward
  along the path (Jung et al., Sensors 21(21):7425, 2021).

Every step replaces a piece of the path by a piece that is no longer (triangle
inequality) and whose new segments were all tested, so the results are valid
and never longer than the input. The callables are those of
:mod:`ptr_ompl.algorithms.primitives`.
"""

from __future__ import annotations

import math

from .budget import CheckBudget
from .options import check_fraction, check_int, check_positive, check_tolerance
from .primitives import CountedConnect, crosses_example_wall, linear_interpolate  # noqa: F401 (doctests)
from .rewiring import RewireStats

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


def _halvings(parent, child, ancestor, distance, resolution, fraction):
    """How many interpolation points to try on the legs of ``parent``: 1/2, 1/4, ... of each leg."""
    if resolution is None:
        return max(1, math.floor(-math.log2(fraction) + 1e-9))     # the last try is >= fraction
    longest = max(float(distance(parent, child)), float(distance(parent, ancestor)))
    if not longest > resolution:
        return 0
    # the k-th try lies longest / 2**k from the parent; stop once that is below the resolution
    return max(1, math.floor(math.log2(longest / resolution)))


def _interpolation_pass(path, can_connect, interpolate, distance, resolution, fraction, stats, budget):
    """One forward pass of Kang, Lim & Jung's method over ``path`` (a list, changed in place).

    Stops where ``budget`` refused a test: every change so far was tested.
    """
    changed = False
    t = 0
    while t + 2 < len(path) and not budget.stopped:
        child, parent, ancestor = path[t], path[t + 1], path[t + 2]
        if can_connect(child, ancestor):
            del path[t + 1]                       # PTR: rewire child -> ancestor
            stats.removed += 1
            changed = True
            continue
        for k in range(1, _halvings(parent, child, ancestor, distance, resolution, fraction) + 1):
            share = 0.5 ** k
            p = interpolate(parent, child, share)
            q = interpolate(parent, ancestor, share)
            # p and q lie on free legs, but rounding can move them off by an ulp: test all three
            if can_connect(p, q) and can_connect(child, p) and can_connect(q, ancestor):
                path[t + 1:t + 2] = [p, q]
                stats.removed += 1
                stats.inserted += 2
                changed = True
                break
        t += 1                                    # the focus moves on (to p when it was inserted)
    return changed


def _run_passes(points, can_connect, interpolate, distance, resolution, fraction, tolerance, max_passes,
                max_checks, max_time, stats, both_ways):
    """The passes of the midpoint methods: forward only, or alternately forward and backward."""
    resolution = check_positive(resolution, "resolution", allow_none=True)
    fraction = check_fraction(fraction, "fraction")
    tolerance = check_tolerance(tolerance)
    max_passes = check_int(max_passes, "max_passes", 1)
    stats = stats if stats is not None else RewireStats()
    budget = CheckBudget(max_checks, max_time)
    path = list(points)
    test = CountedConnect(can_connect, stats, budget)

    def length():
        return math.fsum(float(distance(a, b)) for a, b in zip(path[:-1], path[1:]))

    current = length() if tolerance > 0.0 else 0.0
    quiet = 0                                   # passes in a row that changed (next to) nothing
    forward = True
    while len(path) >= 3 and stats.passes < max_passes and quiet < (2 if both_ways else 1) and not budget.stopped:
        stats.passes += 1
        if not forward:
            path.reverse()
        changed = _interpolation_pass(path, test, interpolate, distance, resolution, fraction, stats, budget)
        if not forward:
            path.reverse()
        if changed and tolerance > 0.0:
            previous, current = current, length()
            changed = previous - current > tolerance * previous
        quiet = 0 if changed else quiet + 1
        forward = not forward if both_ways else True
    stats.stopped = budget.stopped
    return path


def midpoint_interpolation(points, can_connect, interpolate=linear_interpolate, distance=math.dist, *,
                           resolution=None, fraction=DEFAULT_MIDPOINT_FRACTION,
                           tolerance=DEFAULT_MIDPOINT_TOLERANCE, max_passes=DEFAULT_MAX_PASSES, max_checks=None,
                           max_time=None, stats=None):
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
    stats : RewireStats, optional, keyword-only
        Filled with passes, checks, removed and inserted points, and
        ``stopped`` when a budget ran out.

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
                       max_checks, max_time, stats, both_ways=False)


def bidirectional_interpolation(points, can_connect, interpolate=linear_interpolate, distance=math.dist, *,
                                resolution=None, fraction=DEFAULT_MIDPOINT_FRACTION,
                                tolerance=DEFAULT_MIDPOINT_TOLERANCE, max_passes=DEFAULT_MAX_PASSES,
                                max_checks=None, max_time=None, stats=None):
    """Shorten a path by bidirectional interpolation; return the new points.

    The forward process is the pass of :func:`midpoint_interpolation`; the
    backward process runs the same pass from the goal toward the start (Jung
    et al., Sensors 21(21):7425, 2021). Forward and backward passes alternate
    until two in a row change nothing (or gain less than ``tolerance``), or
    ``max_passes`` passes ran, counting each direction as one. ``can_connect`` is called as ``(a, b)`` and
    ``(b, a)``, so it must be symmetric, as a motion test in a space without
    direction is. The options (budgets included) are those of :func:`midpoint_interpolation`.

    >>> free = lambda a, b: not crosses_example_wall(a, b)
    >>> path = bidirectional_interpolation([(0.0, 0.0), (2.0, 5.0), (4.0, 0.0)], free)
    >>> [tuple(round(c, 2) for c in p) for p in path]
    [(0.0, 0.0), (2.0, 4.0), (4.0, 0.0)]
    """
    return _run_passes(points, can_connect, interpolate, distance, resolution, fraction, tolerance, max_passes,
                       max_checks, max_time, stats, both_ways=True)

