"""Vertex pulling's dense-jump step: jumps between points cut along the input, pruned by a straight-line bound.

A step of :func:`~ptr_ompl.algorithms.vertex_pulling.pull_vertices`, in its own
module because it is a search of its own: the input is cut into about
``count`` pieces, every jump between two cut points that could beat the path
found so far (``d(start, a) + |a b| + d(b, goal) < length``) is a candidate,
and the ``max_pairs`` most hopeful are tested in one batch.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MAX_INSIDE", "dense_jumps"]

# The step is skipped when more than this many of the input's points lie where a shorter path could pass
# (d(start, p) + d(p, goal) < the length so far): the straight-line bound then prunes little (a
# maze, whose long straight jumps are blocked) and the tests rarely pay for themselves.
MAX_INSIDE = 24


def _densify(points, geo, count):
    """``points`` with points put on its segments so that each piece is about 1/``count`` of the length or less.

    Returns ``(dense, original)``: the points and, per point, whether it is
    one of the input's own.
    """
    lengths = geo.lengths(points)
    total = math.fsum(lengths)
    pieces = [max(1, math.ceil(count * d / total)) if total > 0.0 else 1 for d in lengths]
    starts, ends, shares = [], [], []
    for k, m in enumerate(pieces):
        for r in range(1, m):
            starts.append(points[k])
            ends.append(points[k + 1])
            shares.append(r / m)
    inner = list(geo.interpolate_many(starts, ends, shares)) if shares else []
    dense, original, at = [], [], 0
    for k, m in enumerate(pieces):
        dense.append(points[k])
        dense.extend(inner[at:at + m - 1])
        original += [True] + [False] * (m - 1)
        at += m - 1
    dense.append(points[-1])
    original.append(True)
    return dense, original


def _hopeful_jumps(points, geo, length, span, vertex):
    """The jumps ``i -> j`` between ``points`` that could give a path shorter than ``length``.

    ``vertex[k]`` counts the input's own points up to point ``k``; a jump
    must pass more than ``span`` of them (shorter ones are step 1's). It is
    hopeful if ``d(0, i) + d(i, j) + d(j, end) < length``, a lower bound of
    every path through it (cheaper bounds prune first). Returns the arrays
    ``(first, second, reach, bound)`` of the hopeful jumps.
    """
    # scalar calls: on a few hundred points they cost less than building arrays for a batch
    head = np.array([geo.distance(points[0], p) for p in points])
    tail = np.array([geo.distance(p, points[-1]) for p in points])
    # a hopeful jump's ends lie inside the ellipse d(0, p) + d(p, end) < length (triangle inequality)
    inside = np.flatnonzero(head + tail < length)
    first, second = (inside[k] for k in np.triu_indices(inside.size, 1))
    # d(i, j) >= |d(0, j) - d(0, i)|: prunes most pairs before measuring them
    rough = head[first] + np.abs(head[second] - head[first]) + tail[second]
    keep = np.flatnonzero((vertex[second] - vertex[first] > span) & (second - first > 1) & (rough < length))
    first, second = first[keep], second[keep]
    reach = np.asarray(geo.distance_many(points, np.column_stack([first, second])), dtype=float).reshape(-1)
    bound = head[first] + reach + tail[second]
    hopeful = np.flatnonzero(bound < length)
    return first[hopeful], second[hopeful], reach[hopeful], bound[hopeful]


def dense_jumps(points, geo, length, count, max_pairs, span):
    """The input with its best free long jumps, which may beat a path of ``length``; its points or None.

    Skipped when more than ``MAX_INSIDE`` input points lie inside the
    ellipse ``d(start, p) + d(p, goal) < length``. Else the input is densified
    (:func:`_densify`), the ``max_pairs`` hopeful jumps
    (:func:`_hopeful_jumps`) with the smallest bound are tested in one batch,
    and the shortest path along the input and the free jumps is kept, with
    only the input's own points and the jumps' ends; its pieces of input
    segments are tested too. None when no jump is free, a piece failed its
    test or the step was skipped.
    """
    if len(points) < 3:
        return None
    start, goal = points[0], points[-1]
    if sum(geo.distance(start, p) + geo.distance(p, goal) < length for p in points) > MAX_INSIDE:
        return None
    dense, original = _densify(points, geo, count)
    n = len(dense)
    first, second, reach, bound = _hopeful_jumps(dense, geo, length, span, np.cumsum(original))
    if first.size == 0:
        return None
    if first.size > max_pairs:
        best = np.argpartition(bound, max_pairs - 1)[:max_pairs]
        first, second, reach = first[best], second[best], reach[best]
    chosen = list(zip(first.tolist(), second.tolist()))
    free = geo.connect_many(dense, chosen)
    by_target = [[] for _ in range(n)]
    for (i, j), d, ok in zip(chosen, reach.tolist(), free):
        if ok:
            by_target[j].append((i, d))
    if not any(by_target):
        return None
    segment = geo.lengths(dense)
    best = [0.0] * n
    previous = list(range(-1, n - 1))
    for j in range(1, n):
        best[j] = best[j - 1] + segment[j - 1]
        for i, d in by_target[j]:
            if best[i] + d < best[j]:
                best[j], previous[j] = best[i] + d, i
    route = [n - 1]
    while route[-1] != 0:
        route.append(previous[route[-1]])
    route.reverse()
    jumps = {(i, j) for i, j in zip(route[:-1], route[1:]) if j != i + 1}
    if not jumps:
        return None
    # keep the input's own points and the jumps' ends; a piece of an input segment is new: test it
    ends = {k for jump in jumps for k in jump}
    keep = [k for k in route if original[k] or k in ends]
    pieces = [(i, j) for i, j in zip(keep[:-1], keep[1:]) if (i, j) not in jumps and not (original[i] and original[j])]
    if not all(geo.connect_many(dense, pieces)):
        return None
    return [dense[k] for k in keep]

