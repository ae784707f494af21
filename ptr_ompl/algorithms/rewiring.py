"""Post Triangular Rewiring (Kang & Jung, IJFIS 2021), as pure functions.

The paper's Algorithms 1-2 on a sequence of points and a segment test. Nothing
here knows about OMPL, shapely or plotting: ``can_connect(a, b)`` decides
whether the straight segment between two points is collision-free (with the
clearance the caller wants).

Algorithm 1, one pass: the focus ``t`` starts at the first point; while the
point two ahead exists, if the segment from ``R[t]`` to ``R[t+2]`` is free the
point in between is deleted (Algorithm 2) and ``t`` stays, otherwise ``t``
advances. Passes repeat until one deletes nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from .budget import Budget
from .primitives import Point
from .stats import Stats

__all__ = [
    "post_triangular_rewiring",
    "post_triangular_rewiring_batched",
]


def post_triangular_rewiring(points: Iterable[Point], can_connect: Callable[[Point, Point], bool], *,
                             max_checks: int | None = None, max_time: float | None = None,
                             stats: Stats | None = None, budget: Budget | None = None,
                             no_longer: Callable[[Point, Point, Point], bool] | None = None) -> list[Point]:
    """Shorten a polyline by Post Triangular Rewiring; return the kept points.

    Parameters
    ----------
    points : sequence
        Waypoints of the path, in order (any objects ``can_connect`` accepts).
    can_connect : callable
        ``can_connect(a, b) -> bool``: True when the straight segment from
        ``a`` to ``b`` is collision-free.
    max_checks : int or None, keyword-only
        Call ``can_connect`` at most this many times (None: no limit). When
        the budget runs out the path as rewired so far is returned: every
        deletion was tested, so it is valid at any point of a pass.
    max_time : float or None, keyword-only
        Stop the same way once this many seconds (monotonic clock) have passed.
    stats : Stats, optional, keyword-only
        Filled with the number of passes, checks and deletions, and
        ``stopped`` when a budget ran out.
    budget : Budget or None, keyword-only
        A :class:`~ptr_ompl.algorithms.budget.Budget` of motion checks to
        spend instead of one made from ``max_checks`` and ``max_time`` (a
        post-processor passes the one of its call).
    no_longer : callable or None, keyword-only
        ``no_longer(a, b, c) -> bool``: the segment ``a``-``c`` is no longer
        than ``a``-``b``-``c``. Asked before ``can_connect`` (it costs no
        segment test); a deletion it refuses is not made. For a space without
        the triangle inequality (a Dubins car's); None (default): the
        triangle inequality is assumed, as in any metric space.

    Returns
    -------
    list
        A new list holding the kept input points, in their input order. The
        first and last points are always kept; the input is not modified.

    Examples
    --------
    >>> post_triangular_rewiring([0, 1, 2, 3, 4], lambda a, b: True)
    [0, 4]
    >>> post_triangular_rewiring([0, 1, 2, 3, 4], lambda a, b: abs(a - b) <= 2)
    [0, 2, 4]
    >>> post_triangular_rewiring([0, 1, 2, 3, 4], lambda a, b: True, max_checks=2)
    [0, 3, 4]
    >>> post_triangular_rewiring([], lambda a, b: True)
    []
    >>> post_triangular_rewiring([7], lambda a, b: True)
    [7]
    >>> post_triangular_rewiring([0, 5, 1], lambda a, b: True, no_longer=lambda a, b, c: False)
    [0, 5, 1]
    """
    path = list(points)
    stats = stats if stats is not None else Stats()
    budget = Budget(max_checks, max_time) if budget is None else budget
    modified = len(path) >= 3
    while modified:                      # Algorithm 1, line 1
        modified = False
        stats.passes += 1
        t = 0
        while t + 2 < len(path):         # q_parent is not the last point
            if no_longer is not None and not no_longer(path[t], path[t + 1], path[t + 2]):
                t += 1                   # the shortcut would lengthen the path here: not a rewiring
                continue
            if not budget.grant(1):      # out of budget: the path so far is valid
                stats.stopped = budget.stopped
                return path
            stats.checks += 1
            stats.test_calls += 1
            if can_connect(path[t], path[t + 2]):
                del path[t + 1]          # Algorithm 2: rewire child -> ancestor
                stats.removed += 1
                modified = True
            else:
                t += 1
    return path


# How many ancestors the first pass tests per call: the first focus _FIRST_RUN, each later
# focus the run its predecessor needed plus _RUN_MARGIN; a batch that finds no blocked
# ancestor grows by half. Measured on 40 RRT paths per bundled map (medians; GEOS calls,
# checks per waypoint), against the former first run 2, margin 0, doubling and runs in
# the second pass too after a pass deleting over 80%: map1 16 -> 10 calls (1.62 -> 1.46
# checks/waypoint), map2 12 -> 8 (1.60 -> 1.51), map3 11 -> 9 (1.72 -> 1.74),
# map4 21 -> 13 (1.79 -> 1.80). A call costs as much as ~6-10 more segments in it.
_FIRST_RUN = 4
_RUN_MARGIN = 2


def post_triangular_rewiring_batched(points: Sequence[Point],
                                     connect_many: Callable[[list[tuple[int, int]]], Sequence[bool]], *,
                                     max_checks: int | None = None, max_time: float | None = None,
                                     stats: Stats | None = None, budget: Budget | None = None) -> list[Point]:
    """Post Triangular Rewiring with segment tests batched; same result as the serial version.

    ``connect_many(pairs)`` takes a list of ``(i, j)`` index pairs into
    ``points`` and returns one bool per pair (the segment ``points[i]`` -
    ``points[j]`` is free). The tests Algorithm 1 will need are requested
    speculatively, several at once, and the results are then applied in
    Algorithm 1's exact order, so the kept points are identical to
    :func:`post_triangular_rewiring` with the same segment test.

    Two ways of speculating:

    * in the first pass, where an RRT path changes most, each focus point
      tests a run of ancestors ``t+2, t+3, ...`` at once, sized from the run
      the previous focus needed;
    * every later pass first tests every triangle ``(t, t+2)`` in one batch:
      on a settled path that is exactly the set of tests Algorithm 1 makes
      (the last pass, which deletes nothing, is at most one call).

    Every answer is kept for the whole run, so no segment is tested twice: a
    later pass often asks again for a pair an earlier pass answered (the
    blocked end of a run, a speculative answer past it).

    Returns the kept points as a new list, like the serial version.

    ``max_checks`` bounds the segments tested, speculative ones included (a
    batch is cut to what is left; its untested pairs count as blocked), and
    ``max_time`` the seconds; the pass in progress then finishes without
    testing anything more and the path so far is returned (valid: every
    deletion was tested). Under a budget the result may differ from the
    serial version's with the same budget, which spends no speculative tests.

    >>> pts = [(0, 0), (1, 1), (2, 0), (3, 1), (4, 0)]
    >>> post_triangular_rewiring_batched(pts, lambda pairs: [True] * len(pairs))
    [(0, 0), (4, 0)]
    """
    path = list(points)
    stats = stats if stats is not None else Stats()
    if len(path) < 3:
        return path
    index = list(range(len(path)))       # current path as indices into `points`
    test = _SegmentTests(connect_many, stats, Budget(max_checks, max_time) if budget is None else budget)
    first = True
    while True:
        stats.passes += 1
        if first:
            kept = _pass_with_runs(index, test)
            first = False
        else:
            kept = _pass_with_triangles(index, test)
        removed = len(index) - len(kept)
        stats.removed += removed
        if test.budget.stopped:
            stats.stopped = test.budget.stopped
            index = kept
            break
        if removed == 0:
            break
        index = kept
    return [path[i] for i in index]


class _SegmentTests:
    """``connect_many`` with every answer remembered (each pair is tested and counted once), cut to the budget.

    The pairs the budget refuses are answered blocked and not remembered; once the
    budget is spent the run stops after its pass (see the caller).
    """

    def __init__(self, connect_many, stats, budget):
        self.connect_many, self.stats, self.budget, self.known = connect_many, stats, budget, {}
        self.unlimited = budget.unlimited     # then every batch is granted whole: skip the budget's bookkeeping

    def __call__(self, pairs):
        known = self.known
        new = [pair for pair in pairs if pair not in known]
        if not new:              # nothing new (or a pass over 2 points) calls nothing
            return [known[pair] for pair in pairs]
        count = len(new)
        if self.unlimited:
            granted = count
            self.budget.used += count
        else:
            granted = self.budget.grant(count)
            if not granted:
                return [known.get(pair, False) for pair in pairs]
            if granted < count:
                new = new[:granted]
        stats = self.stats
        stats.test_calls += 1
        stats.checks += granted
        results = self.connect_many(new)
        if len(results) != granted:
            raise ValueError(f"connect_many returned {len(results)} results for {granted} pairs")
        known.update(zip(new, results))
        if granted == len(pairs):            # every pair was new (the usual batch): its answers, in order
            return list(results)
        get = known.get
        return [get(pair, False) for pair in pairs]


def _first_blocked(index, t, j, size, test):
    """Position of the first ancestor ``k >= j`` whose segment from ``index[t]`` is blocked.

    Tests ``size`` ancestors at once, growing the batch by half each round;
    None when every ancestor up to the last point is free.
    """
    n = len(index)
    focus = index[t]
    while j < n:
        stop = min(n, j + size)
        results = test([(focus, k) for k in index[j:stop]])
        for offset, free in enumerate(results):
            if not free:
                return j + offset
        j = stop
        size += max(1, size // 2)
    return None


def _pass_with_runs(index, test):
    """One pass of Algorithm 1, testing runs of ancestors per focus point."""
    n = len(index)
    kept = [index[0]]
    t = 0                                # position of the focus in `index`
    batch = _FIRST_RUN
    while t + 2 < n:
        blocked_at = _first_blocked(index, t, t + 2, batch, test)
        if blocked_at is None:           # the focus connects straight to the last point
            break
        # The next focus usually needs a run like this one: speculate that many tests and a margin.
        # (Larger guesses save calls but waste checks past 2 per waypoint; see _FIRST_RUN.)
        batch = blocked_at - t - 1 + _RUN_MARGIN
        t = blocked_at - 1               # Algorithm 1: the focus advances to the last survivor
        kept.append(index[t])
    kept.append(index[-1])
    return kept


def _pass_with_triangles(index, test):
    """One pass of Algorithm 1 that first tests every triangle of the path in one batch.

    Every focus point's first test is its triangle ``(t, t+2)`` in the
    pass-start path, so the batch answers all of them; a focus whose triangle
    is free then tests its further ancestors in growing runs.
    """
    n = len(index)
    triangles = test([(index[t], index[t + 2]) for t in range(n - 2)])
    kept = [index[0]]
    t = 0
    while t + 2 < n:
        if triangles[t]:
            blocked_at = _first_blocked(index, t, t + 3, 2, test)
            if blocked_at is None:
                break
            t = blocked_at - 1
        else:
            t += 1
        kept.append(index[t])
    kept.append(index[-1])
    return kept
