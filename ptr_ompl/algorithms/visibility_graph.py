"""The exact shortest collision-free path on a PolygonMap: the optimum a post-processor can reach.

A Euclidean shortest path in a closed polygonal domain is a polyline that bends
only at reflex corners of the free space (corners where the free space's angle
exceeds 180 degrees, i.e. convex corners of the obstacles). So the optimum is
found exactly on the visibility graph of those corners plus start and goal:

1. Take the ring vertices of ``world.free_region`` (the prepared closed free
   space; it already contains the intersection points of overlapping
   obstacles and the map corners) and keep the reflex ones, plus every vertex
   where two rings touch (a pinch between obstacles that meet at a point,
   where a path may cross from one wedge of free space into another).
2. Drop candidate edges that cannot be on a shortest path: a path bending at a
   corner leaves it tangent to the obstacle there, so an edge whose line
   splits the corner's two ring edges is never used ("bitangent" pruning).
3. Test the remaining edges exactly with ``world.segments_free`` in batched
   calls (``world.pairs_free``, the index form of ``segments_free``) and run
   Dijkstra from start to goal.

Semantics are the project's (see :mod:`ptr_ompl.maps.polygon_map`): touching
obstacle corners and sliding along edges is free, leaving the map is not, and
a zero-width gap (two obstacles sharing an edge, an obstacle edge on the map
border) is closed, because the free region is the map minus the union of the
obstacles.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

import numpy as np
import shapely
from numpy.typing import NDArray

from ..errors import PathError
from .world import PolygonWorld

__all__ = ["shortest_path", "shortest_path_length"]

# Segments tested per segments_free call: bounds the memory of the temporary
# shapely linestrings while keeping the per-call overhead negligible.
EDGE_CHUNK = 20_000

# Relative tolerance of the orientation tests. It only ever keeps more
# corners and edges than exact arithmetic would (never fewer), so rounding in
# the cross products cannot remove a corner or edge the optimum needs.
_ORIENTATION_TOLERANCE = 1e-9


def shortest_path(world: PolygonWorld, start: Sequence[float] | None = None,
                  goal: Sequence[float] | None = None) -> NDArray[np.float64]:
    """Return the exact shortest collision-free path of ``world`` as waypoints.

    Parameters
    ----------
    world : PolygonMap
        The map (load a bundled map or a map file with :func:`ptr_ompl.load_map`).
    start, goal : (float, float), optional
        The query; default to the map's own start and goal. Both must be free
        (on an obstacle's boundary is fine).

    Returns
    -------
    numpy.ndarray
        A ``(k, 2)`` float array, ``k >= 2``: exactly ``start`` first and
        ``goal`` last, the corners it wraps around in between. When
        ``start == goal`` the path is ``[start, goal]`` of length 0.

    Raises
    ------
    MapError
        If ``start`` or ``goal`` is not a finite pair or does not lie in the
        free space (outside the map, inside an obstacle, on a closed seam).
    PathError
        If no collision-free path connects them.

    Examples
    --------
    >>> from ptr_ompl import PolygonMap
    >>> world = PolygonMap(100, 100, [[(40, 40), (60, 40), (60, 60), (40, 60)]], (10, 50), (90, 50))
    >>> shortest_path(world).tolist()
    [[10.0, 50.0], [40.0, 40.0], [60.0, 40.0], [90.0, 50.0]]
    >>> shortest_path(world, (10, 10), (90, 10)).tolist()       # visible: a straight line
    [[10.0, 10.0], [90.0, 10.0]]
    >>> shortest_path(world, (40, 60), (60, 60)).tolist()       # sliding along an edge
    [[40.0, 60.0], [60.0, 60.0]]
    """
    source = _query_point(world, start, "start", world.start)
    target = _query_point(world, goal, "goal", world.goal)
    if source == target or world.segment_free(source, target):
        return np.array([source, target], dtype=float)

    corners, prev, succ, prunable = _free_corners(world.free_region)
    keep = ~(np.all(corners == source, axis=1) | np.all(corners == target, axis=1))
    corners, prev, succ, prunable = corners[keep], prev[keep], succ[keep], prunable[keep]
    queries = np.array([source, target], dtype=float)
    nodes = np.vstack([queries, corners])

    first, second = _candidate_edges(corners, prev, succ, prunable, queries)
    free = _edges_free(world, nodes, first, second)
    order = _dijkstra(len(nodes), first[free], second[free],
                      np.hypot(*(nodes[first[free]] - nodes[second[free]]).T), source=0, target=1)
    if order is None:
        where = world.name or "map"
        raise PathError(f"{where}: no collision-free path from start {source} to goal {target}; "
                        "they lie in different connected parts of the free space")
    return nodes[order]


def shortest_path_length(world: PolygonWorld, start: Sequence[float] | None = None,
                         goal: Sequence[float] | None = None) -> float:
    """Return the length of the exact shortest collision-free path (see :func:`shortest_path`).

    Examples
    --------
    >>> from ptr_ompl import PolygonMap
    >>> world = PolygonMap(100, 100, [[(40, 40), (60, 40), (60, 60), (40, 60)]], (10, 50), (90, 50))
    >>> round(shortest_path_length(world), 6) == round(2 * math.hypot(30, 10) + 20, 6)
    True
    """
    return _polyline_length(shortest_path(world, start, goal))


def _polyline_length(points):
    steps = np.diff(np.asarray(points, dtype=float), axis=0)
    return float(math.fsum(np.hypot(steps[:, 0], steps[:, 1])))


def _query_point(world, value, label, default):
    """``value`` (or ``default`` when None) as an (x, y) tuple, or a MapError saying why it is not free."""
    if value is None:
        return default
    return world.check_query_point(value, label)  # the map's own rule and message for start and goal


def _cross(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _free_corners(free_region):
    """The free-space corners a shortest path can bend at.

    Returns ``(corners, prev, succ, prunable)``: unique corner coordinates
    (m x 2), the ring neighbours before and after each corner, and whether
    the tangency pruning may be applied to it (False for vertices shared by
    several rings, whose neighbourhood is more than one wedge).
    """
    oriented = shapely.orient_polygons(shapely.remove_repeated_points(free_region), exterior_cw=False)
    vertices, before, after = [], [], []
    for polygon in shapely.get_parts(oriented):
        # Exterior counter-clockwise, holes clockwise: the free space lies left of every ring edge.
        for ring in (polygon.exterior, *polygon.interiors):
            coords = shapely.get_coordinates(ring)[:-1]
            if len(coords) < 3:
                continue
            vertices.append(coords)
            before.append(np.roll(coords, 1, axis=0))
            after.append(np.roll(coords, -1, axis=0))
    if not vertices:
        empty = np.empty((0, 2))
        return empty, empty, empty, np.empty(0, dtype=bool)
    vertices, before, after = np.vstack(vertices), np.vstack(before), np.vstack(after)
    incoming, outgoing = vertices - before, after - vertices
    scale = np.hypot(*incoming.T) * np.hypot(*outgoing.T)
    # A left turn means a convex corner of the free space (angle < 180): never on a shortest path.
    convex = _cross(incoming, outgoing) > _ORIENTATION_TOLERANCE * scale

    unique, inverse, counts = np.unique(vertices, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    wanted = np.zeros(len(unique), dtype=bool)
    np.logical_or.at(wanted, inverse, ~convex)
    wanted |= counts > 1
    # For a vertex on one ring only, its (single) occurrence gives the neighbours.
    first_occurrence = np.empty(len(unique), dtype=np.intp)
    first_occurrence[inverse[::-1]] = np.arange(len(vertices))[::-1]
    pick = first_occurrence[wanted]
    return unique[wanted], before[pick], after[pick], (counts == 1)[wanted]


def _splits_corner(corner, prev, succ, other):
    """True where the line from ``other`` through ``corner`` separates the corner's two ring neighbours.

    A shortest path that bends at a corner is tangent to the obstacle there,
    so such an edge is never part of one. Near-collinear cases count as not
    splitting.
    """
    direction = corner - other
    length = np.hypot(*direction.T)
    side_prev = _cross(direction, prev - corner)
    side_succ = _cross(direction, succ - corner)
    tol_prev = _ORIENTATION_TOLERANCE * length * np.hypot(*(prev - corner).T)
    tol_succ = _ORIENTATION_TOLERANCE * length * np.hypot(*(succ - corner).T)
    return (((side_prev > tol_prev) & (side_succ < -tol_succ))
            | ((side_prev < -tol_prev) & (side_succ > tol_succ)))


def _candidate_edges(corners, prev, succ, prunable, queries):
    """Node index pairs worth testing: each query point to every corner, and corner pairs.

    Node ``q`` (``q < len(queries)``) is ``queries[q]``, node ``len(queries) + k``
    is corner ``k``; pairs of query points are left out (the caller tests
    them). An edge is dropped when it splits a prunable corner at either end.
    """
    m, q = len(corners), len(queries)
    # Query point to corner: only the corner end can be pruned.
    which, corner = np.repeat(np.arange(q), m), np.tile(np.arange(m), q)
    keep_query = ~(prunable[corner] & _splits_corner(corners[corner], prev[corner], succ[corner],
                                                     queries[which]))
    i, j = np.triu_indices(m, k=1)
    keep_pair = ~((prunable[i] & _splits_corner(corners[i], prev[i], succ[i], corners[j]))
                  | (prunable[j] & _splits_corner(corners[j], prev[j], succ[j], corners[i])))
    first = np.concatenate([which[keep_query], i[keep_pair] + q])
    second = np.concatenate([corner[keep_query] + q, j[keep_pair] + q])
    return first, second


def _edges_free(world, nodes, first, second):
    """Exact free test of the segments ``nodes[first[k]]``-``nodes[second[k]]``, in chunks of :data:`EDGE_CHUNK`."""
    pairs = np.column_stack([first, second])
    free = np.zeros(len(pairs), dtype=bool)
    for lo in range(0, len(pairs), EDGE_CHUNK):
        free[lo:lo + EDGE_CHUNK] = world.pairs_free(nodes, pairs[lo:lo + EDGE_CHUNK])
    return free


def _dijkstra(n, first, second, weight, *, source, target):
    """Node sequence of a shortest ``source``-``target`` path in an undirected graph, or None."""
    tails = np.concatenate([first, second])
    heads = np.concatenate([second, first])
    weights = np.concatenate([weight, weight])
    order = np.argsort(tails, kind="stable")
    heads, weights = heads[order].tolist(), weights[order].tolist()
    offsets = np.searchsorted(tails[order], np.arange(n + 1)).tolist()

    distance = [math.inf] * n
    parent = [-1] * n
    distance[source] = 0.0
    queue = [(0.0, source)]
    while queue:
        d, u = heapq.heappop(queue)
        if u == target:
            break
        if d > distance[u]:
            continue
        for k in range(offsets[u], offsets[u + 1]):
            v, nd = heads[k], d + weights[k]
            if nd < distance[v]:
                distance[v] = nd
                parent[v] = u
                heapq.heappush(queue, (nd, v))
    if distance[target] == math.inf:
        return None
    path = [target]
    while path[-1] != source:
        path.append(parent[path[-1]])
    return path[::-1]
