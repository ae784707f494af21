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

from dataclasses import dataclass

from .budget import CheckBudget

__all__ = [
    "RewireStats",
    "post_triangular_rewiring",
    "post_triangular_rewiring_batched",
]


@dataclass
class RewireStats:
    """What one post-processing call did.

    ``passes`` counts whole passes including the final one that changed
    nothing; ``checks`` counts every segment test the algorithm evaluated
    (speculative ones included); ``calls`` counts calls of the test function
    (a vectorized call tests many segments); ``input_checks`` counts the tests
    spent validating the input path; ``removed`` the states deleted;
    ``stopped`` is ``"max_checks"`` or ``"max_time"`` when a budget cut the
    run short (``""`` otherwise).
    """

    passes: int = 0
    checks: int = 0
    calls: int = 0
    input_checks: int = 0
    removed: int = 0
    inserted: int = 0
    stopped: str = ""


def post_triangular_rewiring(points, can_connect, *, max_checks=None, max_time=None, stats=None):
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
    stats : RewireStats, optional, keyword-only
        Filled with the number of passes, checks and deletions, and
        ``stopped`` when a budget ran out.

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
    """
    path = list(points)
    stats = stats if stats is not None else RewireStats()
    budget = CheckBudget(max_checks, max_time)
    modified = len(path) >= 3
    while modified:                      # Algorithm 1, line 1
        modified = False
        stats.passes += 1
        t = 0
        while t + 2 < len(path):         # q_parent is not the last point
            if not budget.grant(1):      # out of budget: the path so far is valid
                stats.stopped = budget.stopped
                return path
            stats.checks += 1
            stats.calls += 1
            if can_connect(path[t], path[t + 2]):
                del path[t + 1]          # Algorithm 2: rewire child -> ancestor
                stats.removed += 1
                modified = True
            else:
                t += 1
    return path


# A pass whose predecessor deleted at most this share of its points is expected
# to change little, so all its triangles are tested in one batch. Measured on RRT
# paths of the bundled maps: 0.8 leaves checks per waypoint as they were and cuts
# map3's calls from 15 to 11; 1.0 (triangles from pass 2 on) costs 2.2 checks/waypoint.
_SETTLED_SHARE = 0.8


def post_triangular_rewiring_batched(points, connect_many, *, max_checks=None, max_time=None, stats=None):
    """Post Triangular Rewiring with segment tests batched; same result as the serial version.

    ``connect_many(pairs)`` takes a list of ``(i, j)`` index pairs into
    ``points`` and returns one bool per pair (the segment ``points[i]`` -
    ``points[j]`` is free). The tests Algorithm 1 will need are requested
    speculatively, several at once, and the results are then applied in
    Algorithm 1's exact order, so the kept points are identical to
    :func:`post_triangular_rewiring` with the same segment test.

    Two ways of speculating, chosen per pass:

    * while the path still changes a lot (the first pass of an RRT path), each
      focus point tests a run of ancestors ``t+2, t+3, ...`` at once, sized
      from the run the previous focus needed;
    * once a pass deleted few points, the next one tests every triangle
      ``(t, t+2)`` in one batch: on a settled path that is exactly the set of
      tests Algorithm 1 makes.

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
    stats = stats if stats is not None else RewireStats()
    if len(path) < 3:
        return path
    index = list(range(len(path)))       # current path as indices into `points`
    previous_share = 1.0
    test = _BudgetedTest(connect_many, stats, CheckBudget(max_checks, max_time))
    while True:
        stats.passes += 1
        if previous_share <= _SETTLED_SHARE:
            kept = _pass_with_triangles(index, test)
        else:
            kept = _pass_with_runs(index, test)
        removed = len(index) - len(kept)
        stats.removed += removed
        if test.budget.stopped:
            stats.stopped = test.budget.stopped
            index = kept
            break
        if removed == 0:
            break
        previous_share = removed / len(index)
        index = kept
    return [path[i] for i in index]


class _BudgetedTest:
    """``connect_many`` counted in ``stats`` and cut to the budget: the pairs it refuses count as blocked."""

    def __init__(self, connect_many, stats, budget):
        self._connect_many = connect_many
        self.stats = stats
        self.budget = budget

    def __call__(self, pairs):
        if not pairs:          # a pass over 2 points tests nothing (the serial version's last pass)
            return []
        granted = self.budget.grant(len(pairs))
        if granted == 0:
            return [False] * len(pairs)
        self.stats.calls += 1
        self.stats.checks += granted
        results = list(self._connect_many(pairs[:granted]))
        if len(results) != granted:
            raise ValueError(f"connect_many returned {len(results)} results for {granted} pairs")
        return results + [False] * (len(pairs) - granted)


def _first_blocked(index, t, j, size, test):
    """Position of the first ancestor ``k >= j`` whose segment from ``index[t]`` is blocked.

    Tests ``size`` ancestors at once, doubling the batch each round; None when
    every ancestor up to the last point is free.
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
        size *= 2
    return None


def _pass_with_runs(index, test):
    """One pass of Algorithm 1, testing runs of ancestors per focus point."""
    n = len(index)
    kept = [index[0]]
    t = 0                                # position of the focus in `index`
    batch = 2
    while t + 2 < n:
        blocked_at = _first_blocked(index, t, t + 2, batch, test)
        if blocked_at is None:           # the focus connects straight to the last point
            break
        # The next focus usually needs a run like this one: speculate that many tests. (Measured on
        # RRT paths of the bundled maps: larger guesses save calls but waste checks past 2 per waypoint.)
        batch = max(1, blocked_at - t - 1)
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
