"""The shortest subsequence: the best combination of PTR-style shortcuts over a window, as pure functions.

:func:`shortest_subsequence` is the shortest path through a subsequence of the
points, over every free pair within a window: the exact version of what PTR
does greedily. :func:`subsequence_indices` and :func:`shorten` are its steps,
which :mod:`ptr_ompl.algorithms.vertex_pulling` reuses.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import math

from .options import check_int
from .primitives import Geometry, Point
from .stats import Stats

__all__ = ["DEFAULT_WINDOW", "DEFAULT_MAX_PAIRS", "window_for", "subsequence_indices", "shorten",
           "shortest_subsequence"]

# pull_vertices' first shortcut step considers jumps of up to this many points,
# and its shortcut steps test about DEFAULT_MAX_PAIRS pairs at most (the window
# shrinks on long paths), so the cost grows linearly with the path.
DEFAULT_WINDOW = 16
DEFAULT_MAX_PAIRS = 640


def window_for(n, window, max_pairs):
    """The index gap to consider on an n-point path: ``window``, shrunk so that about ``max_pairs`` pairs are tested."""
    gap = n - 1 if window is None else min(window, n - 1)
    if max_pairs is not None and n > 2:
        gap = min(gap, max(2, max_pairs // n + 1))
    return gap


def subsequence_indices(path, geo, gap, lazy):
    """Indices of the shortest path through a subsequence of ``path`` using jumps of at most ``gap`` points.

    Consecutive points are assumed connected. Among equally short choices
    the jump from the lowest index wins, and the input segment ``j-1 -> j``
    wins a tie with any jump, so the eager and the lazy evaluation (test
    cheapest candidates first, stop at the first free one) agree.
    """
    n = len(path)
    if n < 3 or gap < 2:
        return list(range(n))
    segment = geo.lengths(path)
    pairs = [(i, j) for j in range(2, n) for i in range(max(0, j - gap), j - 1)]
    if not lazy:
        free = geo.connect_many(path, pairs)
        pairs = [pair for pair, ok in zip(pairs, free) if ok]
    reach = [float(d) for d in geo.distance_many(path, pairs)]
    by_target = [[] for _ in range(n)]
    for (i, j), d in zip(pairs, reach):
        by_target[j].append((i, d))
    best = [0.0] * n
    previous = list(range(-1, n - 1))
    for j in range(1, n):
        bound = best[j - 1] + segment[j - 1]     # the input segment j-1 -> j is always there
        chosen = j - 1
        if lazy:
            for cost, i in sorted((best[i] + d, i) for i, d in by_target[j]):
                if cost >= bound:
                    break
                if geo.can_connect(path[i], path[j]):
                    bound, chosen = cost, i
                    break
        else:
            for i, d in by_target[j]:            # free jumps, by increasing i
                if best[i] + d < bound:
                    bound, chosen = best[i] + d, i
        best[j] = bound
        previous[j] = chosen
    keep = [n - 1]
    while keep[-1] != 0:
        keep.append(previous[keep[-1]])
    return keep[::-1]


def shorten(path, geo, gap, lazy):
    """``path`` without the points :func:`subsequence_indices` skips, and how many it skipped."""
    keep = subsequence_indices(path, geo, gap, lazy)
    if len(keep) == len(path):
        return path, 0
    return [path[i] for i in keep], len(path) - len(keep)


def shortest_subsequence(points: Sequence[Point], can_connect: Callable[[Point, Point], bool],
                         distance: Callable[..., float] = math.dist, *, window: int = DEFAULT_WINDOW,
                         max_pairs: int | None = None,
                         connect_many: Callable[[Sequence[Point], list[tuple[int, int]]], Sequence[bool]]
                         | None = None,
                         distance_many: Callable[[Sequence[Point], list[tuple[int, int]]], Sequence[float]]
                         | None = None,
                         lazy: bool = False, stats: Stats | None = None) -> list[Point]:
    """The shortest path through a subsequence of ``points`` whose new segments are free; return its points.

    Dynamic programming over the input order: the path may jump from a point
    to any later one at most ``window`` positions ahead whose segment is free.
    PTR takes such jumps greedily, two points at a time; this finds the best
    combination, so over the same pairs it is never longer than PTR.

    Parameters
    ----------
    points : sequence
        Waypoints in order; consecutive points are assumed connected (a valid path).
    can_connect : callable
        ``can_connect(a, b) -> bool`` for one segment.
    distance : callable, optional
        ``distance(a, b) -> float`` (default: Euclidean).
    window : int or None, keyword-only
        Largest index gap considered (default :data:`DEFAULT_WINDOW`; None: any).
    max_pairs : int or None, keyword-only
        Shrink the window on long paths so that about this many pairs are
        tested (None: no limit).
    connect_many, distance_many : callable, optional, keyword-only
        Batched forms ``(points, pairs) -> results``, one result per index
        pair (default: the scalar ones in a loop).
    lazy : bool, keyword-only
        False (default): test every candidate pair in one ``connect_many``
        batch. True: test with ``can_connect``, cheapest candidate first,
        skipping those that cannot beat the best found; same result, fewer
        tests (for slow tests such as OMPL's discrete motion validator).
    stats : Stats, optional, keyword-only
        Filled with checks, test calls and removed points.

    Returns
    -------
    list
        The kept points, in order; the first and last are always kept.

    >>> pts = [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (3.0, 1.0), (4.0, 0.0)]
    >>> shortest_subsequence(pts, lambda a, b: True)
    [(0.0, 0.0), (4.0, 0.0)]
    >>> shortest_subsequence(pts, lambda a, b: False) == pts
    True
    >>> shortest_subsequence(pts, lambda a, b: abs(a[0] - b[0]) <= 2)
    [(0.0, 0.0), (2.0, 0.0), (4.0, 0.0)]
    """
    window = check_int(window, "window", 2, allow_none=True)
    max_pairs = check_int(max_pairs, "max_pairs", 1, allow_none=True)
    stats = stats if stats is not None else Stats()
    geo = Geometry(can_connect, None, distance, connect_many, None, distance_many, stats)
    path, removed = shorten(list(points), geo, window_for(len(points), window, max_pairs), bool(lazy))
    stats.removed += removed
    return path

