"""Vertex pulling: the shortest subsequence, then waypoints pulled toward the corners they bend around.

:func:`pull_vertices` runs :func:`~ptr_ompl.algorithms.subsequence.shortest_subsequence`,
then passes that pull every vertex toward the corner it bends around (each
vertex replaced by the farthest free chord across its corner) until a pass
gains less than a tolerance. It converges toward the taut string of the
path's homotopy class. Every step replaces a piece of the path by a piece that
is no longer and whose new segments were all tested, so the result is valid
and never longer than the input. The callables are those of
:mod:`ptr_ompl.algorithms.primitives`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import math

from .budget import Budget
from .options import check_fraction, check_int, check_positive, check_tolerance
from .primitives import Geometry, Point, crosses_example_wall, linear_interpolate  # noqa: F401 (doctests)
from .stats import Stats
from .dense_jumps import dense_jumps
from .subsequence import DEFAULT_MAX_PAIRS, DEFAULT_WINDOW, shorten, window_for

__all__ = [
    "DEFAULT_PULL_FRACTION",
    "DEFAULT_TOLERANCE",
    "DEFAULT_MAX_SWEEPS",
    "DEFAULT_DENSE_POINTS",
    "DEFAULT_DENSE_PAIRS",
    "pull_vertices",
]

# pull_vertices locates each slide and chord to this fraction of the leg.
DEFAULT_PULL_FRACTION = 1.0 / 256.0
# pull_vertices stops when two sweeps in a row shorten the path by less than this share (and no
# shortcut is left).
DEFAULT_TOLERANCE = 1e-3
DEFAULT_MAX_SWEEPS = 50
# pull_vertices' dense-jump step cuts the input into about this many pieces and tests at most this many
# jumps between their ends (those that could beat the path found so far).
DEFAULT_DENSE_POINTS = 32
DEFAULT_DENSE_PAIRS = 400

# A chord may reach at most half way along each leg, so the chords of two
# neighbouring vertices never overlap on the leg they share and every vertex
# can be pulled in the same pass.
_MAX_CHORD_FRACTION = 0.5


def _smallest_share(leg, resolution, fraction):
    """The share of a leg that moves a point by the resolution (``fraction`` without one)."""
    if resolution is None:
        return fraction
    return resolution / leg if leg > 0.0 else 1.0


def _bisections(smallest, cap):
    """Halvings that shrink ``[smallest, cap]`` to ``smallest`` or less."""
    if smallest >= cap:
        return 0
    return max(0, math.ceil(math.log2((cap - smallest) / smallest)))


def _chords(path, geo, resolution, fraction):
    """For every interior vertex at once, the largest share ``s <= 1/2`` whose chord across it is free.

    The chord joins ``p = v + s (u - v)`` and ``q = v + s (w - v)``. Per vertex:
    a probe at 1/2, then one at the smallest share that moves it by the
    resolution (a vertex already at its corner stops there), then bisection.
    Returns ``(shares, chords)``: per vertex the share found (0 where nothing
    was free) and the chord's ends ``(p, q)`` exactly as tested (or None).
    """
    prev, vert, nxt = path[:-2], path[1:-1], path[2:]
    k = len(vert)
    lengths = geo.lengths(path)
    legs = [max(a, b) for a, b in zip(lengths[:-1], lengths[1:])]
    smallest = [min(_smallest_share(leg, resolution, fraction), _MAX_CHORD_FRACTION) for leg in legs]
    last = [1 + _bisections(s, _MAX_CHORD_FRACTION) for s in smallest]   # the last stage of each vertex
    share = [0.0] * k
    high = [_MAX_CHORD_FRACTION] * k
    found = [None] * k
    # stage 0: probe the cap; 1: probe the smallest share; 2..last: bisect; -1: done
    stage = [0 if leg > 0.0 else -1 for leg in legs]
    while True:
        active = [i for i in range(k) if stage[i] >= 0]
        if not active:
            break
        shares = [_MAX_CHORD_FRACTION if stage[i] == 0 else smallest[i] if stage[i] == 1
                  else 0.5 * (share[i] + high[i]) for i in active]
        p = list(geo.interpolate_many([vert[i] for i in active], [prev[i] for i in active], shares))
        q = list(geo.interpolate_many([vert[i] for i in active], [nxt[i] for i in active], shares))
        free = geo.connect_many(p + q, [(m, m + len(p)) for m in range(len(p))])
        for m, i in enumerate(active):
            at = stage[i]
            if free[m]:
                share[i] = shares[m]
                found[i] = (p[m], q[m])
            else:
                high[i] = shares[m]
            done = ((at == 0 and (free[m] or smallest[i] >= _MAX_CHORD_FRACTION))
                    or (at == 1 and not free[m]) or at >= last[i])
            stage[i] = -1 if done else at + 1
    return share, found


def _pull_all(path, geo, resolution, fraction, stats):
    """Replace every interior vertex by its widest chord (at most half way along each leg), all at once.

    Two neighbouring chords never overlap on the leg they share, so every
    move is compatible with the others. The pieces of legs between chords
    are tested; where rounding made one collide, the vertices at its ends
    stay. Returns the new path, or None when no vertex moved.
    """
    share, found = _chords(path, geo, resolution, fraction)
    moved = [s > 0.0 for s in share]
    k = len(share)
    tested = set()
    while any(moved):
        pieces = [("old", 0)]
        for v in range(k):
            pieces += [("p", v), ("q", v)] if moved[v] else [("old", v + 1)]
        pieces.append(("old", k + 1))
        todo = [(a, b) for a, b in zip(pieces[:-1], pieces[1:])
                if not (a[0] == b[0] == "old")           # an input segment
                and not (a[0] == "p" and b[0] == "q")    # a chord, tested when it was found
                and (a, b) not in tested]
        point = {"old": lambda i: path[i], "p": lambda v: found[v][0], "q": lambda v: found[v][1]}
        ends = [point[kind](index) for a, b in todo for kind, index in (a, b)]
        free = geo.connect_many(ends, [(2 * m, 2 * m + 1) for m in range(len(todo))])
        if all(free):
            stats.removed += sum(moved)
            stats.inserted += 2 * sum(moved)
            return [point[kind](index) for kind, index in pieces]
        for (a, b), ok in zip(todo, free):
            if ok:
                tested.add((a, b))
            else:                                        # one end at least is new: keep its vertex
                for kind, index in (a, b):
                    if kind != "old":
                        moved[index] = False
    return None


def _slide(geo, a, v, w, resolution, fraction):
    """Move ``v`` along its leg toward ``w`` as far as ``a`` still sees it; the new point or None."""
    smallest = _smallest_share(geo.distance(v, w), resolution, fraction)
    if smallest >= 1.0:
        return None
    best = geo.interpolate(v, w, smallest)
    if not geo.can_connect(a, best):
        return None
    low, high = smallest, 1.0                            # 1.0 is blocked: a -> w was tested first
    for _ in range(_bisections(smallest, 1.0)):
        middle = 0.5 * (low + high)
        candidate = geo.interpolate(v, w, middle)
        if geo.can_connect(a, candidate):
            low, best = middle, candidate
        else:
            high = middle
    # the new point lies on v's leg, but rounding may push it off: test its way on too
    return best if geo.can_connect(best, w) else None


def _split(geo, a, v, w, resolution, fraction):
    """Replace ``v`` by the widest free chord across it (at most half way along each leg); the pair or None."""
    smallest = min(_smallest_share(max(geo.distance(v, a), geo.distance(v, w)), resolution, fraction),
                   _MAX_CHORD_FRACTION)

    def chord(s):
        return geo.interpolate(v, a, s), geo.interpolate(v, w, s)

    best = chord(smallest)
    if not geo.can_connect(*best):
        return None
    widest = chord(_MAX_CHORD_FRACTION)
    if geo.can_connect(*widest):
        best = widest
    else:
        low, high = smallest, _MAX_CHORD_FRACTION
        for _ in range(_bisections(smallest, _MAX_CHORD_FRACTION) - 1):
            middle = 0.5 * (low + high)
            candidate = chord(middle)
            if geo.can_connect(*candidate):
                low, best = middle, candidate
            else:
                high = middle
    p, q = best
    if geo.can_connect(a, p) and geo.can_connect(q, w):
        return p, q
    return None


def _sweep(path, geo, resolution, fraction, stats):
    """One pass along ``path`` (a list, changed in place) that slides or splits each vertex in turn.

    For each vertex ``v`` between ``a`` (already processed) and ``w``: delete
    it if ``a -> w`` is free (PTR); else slide it along its leg toward ``w``
    as far as ``a`` sees it; else, if that does not move it, split it into
    its widest chord. Returns the number of vertices changed.
    """
    changes = 0
    i = 1
    while i + 1 < len(path) and not geo.stopped:     # out of budget: the changes so far were tested
        a, v, w = path[i - 1], path[i], path[i + 1]
        if geo.can_connect(a, w):
            del path[i]
            stats.removed += 1
            changes += 1
            continue
        moved = _slide(geo, a, v, w, resolution, fraction)
        if moved is not None:
            path[i] = moved
            stats.removed += 1
            stats.inserted += 1
            changes += 1
            i += 1
            continue
        pair = _split(geo, a, v, w, resolution, fraction)
        if pair is not None:
            path[i:i + 1] = list(pair)
            stats.removed += 1
            stats.inserted += 2
            changes += 1
            i += 2
            continue
        i += 1
    return changes



def pull_vertices(points: Sequence[Point], can_connect: Callable[[Point, Point], bool],
                  interpolate: Callable[[Point, Point, float], Point] = linear_interpolate,
                  distance: Callable[..., float] = math.dist, *,
                  connect_many: Callable[[Sequence[Point], list[tuple[int, int]]], Sequence[bool]] | None = None,
                  interpolate_many: Callable[[Sequence[Point], Sequence[Point], Sequence[float]], list[Point]]
                  | None = None,
                  distance_many: Callable[[Sequence[Point], list[tuple[int, int]]], Sequence[float]] | None = None,
                  window: int = DEFAULT_WINDOW, max_pairs: int | None = DEFAULT_MAX_PAIRS,
                  resolution: float | None = None, fraction: float = DEFAULT_PULL_FRACTION,
                  tolerance: float = DEFAULT_TOLERANCE, max_sweeps: int = DEFAULT_MAX_SWEEPS,
                  dense_points: int = DEFAULT_DENSE_POINTS, dense_pairs: int = DEFAULT_DENSE_PAIRS,
                  lazy: bool = False, max_checks: int | None = None, max_time: float | None = None,
                  stats: Stats | None = None, symmetric: bool = True, budget: Budget | None = None) -> list[Point]:
    """Shorten a path by pulling its vertices toward the corners they bend around; return the new points.

    1. **Shortcut**: :func:`shortest_subsequence` over the input, every free
       jump up to ``window`` points ahead (PTR's shortcuts, made optimal and
       longer-reaching; the window shrinks on long paths to test about
       ``max_pairs`` pairs).
    2. **Spread**: every vertex at once is replaced by its widest free chord
       (end points on its two legs, at most half way along each, found by
       bisection), then the shortest subsequence over all pairs of the
       result jumps wherever a straight segment is free. The chord ends are
       spread along the legs, so this finds shortcuts past obstacles that
       the input's own vertices do not see (a shorter homotopy class).
    3. **Dense jumps**: the input is cut into about ``dense_points``
       pieces, and at most ``dense_pairs`` jumps between their ends (more
       than ``window`` input points apart, and able to beat the length so
       far by the bound ``d(start, p) + d(p, q) + d(q, goal)``) are tested
       in one batch; the shortest path along the input and the free jumps
       goes through steps 1 and 2 as well, and the shorter result goes on.
       Such jumps pass obstacles on the side the input's own shortcuts do
       not see (what OMPL's ``ropeShortcutPath`` finds by cutting the path
       densely). Skipped when more than 24 input points lie inside the
       ellipse ``d(start, p) + d(p, goal) <`` the length so far, where the
       bound prunes little (a maze).
    4. **Sweeps**, alternately from start to goal and back: each vertex in
       turn, between the point before it (already processed) and the one
       after, is deleted if those two see each other; else slid along its
       leg toward the next point as far as the previous one still sees it;
       else split into its widest chord. When two sweeps in a row (one each
       way) shorten the path by less than ``tolerance`` times its length,
       the all-pairs shortest subsequence looks for shortcuts once more; the
       sweeps go on if it finds one and stop otherwise.

    A vertex slid until its view is blocked ends where the segment from its
    predecessor grazes an obstacle corner; sweeping back slides it onto that
    corner. So the path converges toward the shortest path of its homotopy
    class (the taut string), whose bends sit at those corners; a vertex
    bending around two corners is split. Every step replaces a piece of path
    by a no longer one (triangle inequality), and every new segment, pieces
    of old legs included, is tested.

    Parameters
    ----------
    points : sequence
        Waypoints of a valid path, in order.
    can_connect : callable
        ``can_connect(a, b) -> bool``: the segment ``a``-``b`` is free.
    interpolate : callable, optional
        ``interpolate(a, b, t)``: the point a fraction ``t`` from ``a`` to
        ``b`` (default :func:`linear_interpolate`).
    distance : callable, optional
        ``distance(a, b) -> float`` (default: Euclidean).
    connect_many, distance_many : callable, optional, keyword-only
        Batched forms ``(points, pairs) -> results``, one per index pair
        (default: the scalar callables in a loop). Steps 1 and 2 and the end
        of each sweep use them.
    interpolate_many : callable, optional, keyword-only
        ``interpolate_many(starts, ends, fractions) -> points`` (default:
        ``interpolate`` in a loop).
    window : int or None, keyword-only
        Largest jump of step 1 (default :data:`DEFAULT_WINDOW`; None: any).
    max_pairs : int or None, keyword-only
        About how many pairs a shortest-subsequence step may test (default
        :data:`DEFAULT_MAX_PAIRS`; None: no limit, quadratic in the length).
    resolution : float or None, keyword-only
        How finely a slide or chord is located, in ``distance`` units.
        None (default): ``fraction`` of the leg.
    fraction : float, keyword-only
        The relative resolution used when ``resolution`` is None (default
        :data:`DEFAULT_PULL_FRACTION`, 1/256).
    tolerance : float, keyword-only
        Two sweeps in a row that gain less than this share of the length
        count as converged (default :data:`DEFAULT_TOLERANCE`; 0: only
        sweeps that change nothing).
    max_sweeps : int, keyword-only
        Most sweeps (default :data:`DEFAULT_MAX_SWEEPS`).
    dense_points : int or None, keyword-only
        About how many pieces step 3 cuts the input into (default
        :data:`DEFAULT_DENSE_POINTS`; None: no step 3).
    dense_pairs : int, keyword-only
        The most jumps step 3 tests (default :data:`DEFAULT_DENSE_PAIRS`).
    lazy : bool, keyword-only
        Shortest-subsequence steps test lazily with ``can_connect`` (same
        result, fewer tests; for slow segment tests).
    symmetric : bool, keyword-only
        ``can_connect(b, a)`` is ``can_connect(a, b)`` (default True, as for
        segments in the plane). False: the backward sweeps go through
        :meth:`~ptr_ompl.algorithms.primitives.Geometry.reversed`, so every
        segment is tested in the path's direction (a space whose motion
        ``b -> a`` is another curve than ``a -> b``, even where it claims a
        symmetric interpolation: Reeds-Shepp's ties).
    max_checks : int or None, keyword-only
        Test at most this many segments (``can_connect`` calls plus the
        pairs of every ``connect_many`` batch; a batch is cut to what is
        left). Default None: no limit. When it runs out, the step in
        progress treats its untested segments as blocked and the run stops
        after it: the result is the path so far, valid and no longer than
        the input. The same input and budget give the same result.
    max_time : float or None, keyword-only
        Stop the same way after this many seconds (monotonic clock; None: no limit).
    stats : Stats, optional, keyword-only
        Filled with passes (sweeps), checks, test calls, removed and inserted
        points, and ``stopped`` when a budget ran out.
    budget : Budget or None, keyword-only
        A :class:`~ptr_ompl.algorithms.budget.Budget` of motion checks to
        spend instead of one made from ``max_checks`` and ``max_time`` (a
        post-processor passes the one of its call).

    Returns
    -------
    list
        The new waypoints. The first and last are the input's own objects;
        the path is valid and never longer than the input.

    >>> free = lambda a, b: not crosses_example_wall(a, b)
    >>> path = pull_vertices([(0.0, 0.0), (1.0, 3.0), (2.0, 6.0), (3.0, 5.0), (4.0, 0.0)], free)
    >>> [tuple(round(c, 1) for c in p) for p in path]
    [(0.0, 0.0), (2.0, 4.0), (4.0, 0.0)]
    >>> pull_vertices([(0.0, 0.0), (1.0, 3.0), (2.0, 6.0), (3.0, 5.0), (4.0, 0.0)], free, max_checks=0)[1]
    (1.0, 3.0)
    >>> pull_vertices([(0.0, 0.0), (4.0, 0.0)], free)
    [(0.0, 0.0), (4.0, 0.0)]
    """
    window = check_int(window, "window", 2, allow_none=True)
    max_pairs = check_int(max_pairs, "max_pairs", 1, allow_none=True)
    resolution = check_positive(resolution, "resolution", allow_none=True)
    fraction = check_fraction(fraction, "fraction")
    tolerance = check_tolerance(tolerance)
    max_sweeps = check_int(max_sweeps, "max_sweeps", 1)
    dense_points = check_int(dense_points, "dense_points", 2, allow_none=True)
    dense_pairs = check_int(dense_pairs, "dense_pairs", 1)
    stats = stats if stats is not None else Stats()
    budget = Budget(max_checks, max_time) if budget is None else budget
    geo = Geometry(can_connect, interpolate, distance, connect_many, interpolate_many, distance_many, stats, budget)
    path = list(points)
    if len(path) < 3:
        return path
    lazy = bool(lazy)
    path, length = _shortcut_and_spread(path, geo, window, max_pairs, resolution, fraction, lazy)
    if dense_points is not None and len(path) >= 3 and not geo.stopped:
        # a jump between points of the densified input may pass an obstacle on its other side; the
        # sweeps then run on whichever start is shorter (they rarely change which one ends shorter)
        candidate = dense_jumps(list(points), geo, length, dense_points, dense_pairs,
                                 2 if window is None else window)
        if candidate is not None:
            other, other_length = _shortcut_and_spread(candidate, geo, window, max_pairs, resolution, fraction, lazy)
            if other_length < length:
                path, length = other, other_length
    path = _sweeps(path, length, geo, max_pairs, resolution, fraction, tolerance, max_sweeps, lazy, symmetric)
    stats.stopped = budget.stopped
    return path


def _shorter(geo, path, length, candidate):
    """``(path, length, gain)``: ``candidate`` if it is shorter (a tie or a rounding loss changes nothing)."""
    candidate_length = geo.length(candidate)
    if candidate_length < length:
        return candidate, candidate_length, length - candidate_length
    return path, length, 0.0


def _hop(path, geo, max_pairs, lazy):
    """The shortest subsequence of ``path`` over all pairs (about ``max_pairs`` of them)."""
    shorter, removed = shorten(path, geo, window_for(len(path), None, max_pairs), lazy)
    geo.stats.removed += removed
    return shorter


def _shortcut_and_spread(path, geo, window, max_pairs, resolution, fraction, lazy):
    """Steps 1 and 2 of :func:`pull_vertices` on the list ``path``; the new path and its length."""
    length = geo.length(path)
    shortcut, removed = shorten(path, geo, window_for(len(path), window, max_pairs), lazy)
    geo.stats.removed += removed
    path, length, _ = _shorter(geo, path, length, shortcut)
    if len(path) >= 3 and not geo.stopped:
        # every vertex replaced by its widest chord, then every free jump between the results
        chords = _pull_all(path, geo, resolution, fraction, geo.stats)
        if chords is not None:
            path, length, _ = _shorter(geo, path, length, _hop(chords, geo, max_pairs, lazy))
    return path, length


def _sweeps(path, length, geo, max_pairs, resolution, fraction, tolerance, max_sweeps, lazy, symmetric=True):
    """Step 4 of :func:`pull_vertices`: sweeps both ways until converged, then a last shortcut search; the path.

    A backward sweep runs on the reversed path; unless ``symmetric``, with the
    reversed geometry (:meth:`Geometry.reversed`), so that it tests every
    motion in the path's direction.
    """
    backward_geo = geo if symmetric else geo.reversed()
    forward = True
    quiet = 0                                       # sweeps in a row that gained (next to) nothing
    sweeps = 0
    while len(path) >= 3 and sweeps < max_sweeps and not geo.stopped:
        sweeps += 1
        geo.stats.passes += 1
        candidate = list(path) if forward else path[::-1]
        changes = _sweep(candidate, geo if forward else backward_geo, resolution, fraction, geo.stats)
        if not forward:
            candidate.reverse()
        forward = not forward
        gain = 0.0
        if changes:
            path, length, gain = _shorter(geo, path, length, candidate)
        quiet = 0 if gain > tolerance * (length + gain) else quiet + 1
        if quiet < 2:                               # one quiet direction is not enough: try the other
            continue
        # converged in this homotopy class: look for shortcuts past obstacles once more (between
        # the vertices; spreading again finds a few more but costs a quarter of the time)
        path, length, gain = _shorter(geo, path, length, _hop(path, geo, max_pairs, lazy))
        if gain <= 0.0:
            break
        quiet = 0
    return path
