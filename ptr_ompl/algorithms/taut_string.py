"""The shortest path homotopic to a given path in a polygon world (the "taut string").

Pull a path tight like a string, without lifting it over any obstacle: the
result is the shortest path with the same endpoints that can be deformed into
the input inside the free space. No post-processor that keeps the path's
homotopy class can do better, so its length is a per-path bound for them.
Shortcutting methods (PTR, OMPL's ``PathSimplifier``) do not always keep it:
a free shortcut may pass on the other side of a small obstacle, so they can
end below this bound (the benchmark counts how often); the global optimum
(:mod:`ptr_ompl.algorithms.visibility_graph`) may lie in another class and be shorter.

Method (Hershberger & Snoeyink 1994, with Lee & Preparata's funnel):

1. The closed free space ``world.free_region`` is cut into triangles by a
   constrained Delaunay triangulation (:mod:`ptr_ompl.algorithms.triangulation` (``shapely.constrained_delaunay_triangles``:
   no Steiner points, holes and touching obstacles handled). It is cached per
   world.
2. The input polyline is walked through the triangles with exact orientation
   predicates. Every step is recorded as a symbol: "cross the edge from
   triangle A to B", or, where the path passes exactly through a *pinch*
   vertex (a corner where free space touches itself, e.g. two obstacles
   meeting at a point), "go through vertex v from one wedge of free space to
   another". A path through an ordinary vertex is treated as passing just
   beside it, inside free space (which is homotopic to it).
3. The word is freely reduced (an edge crossed and immediately crossed back
   cancels; two passages through the same pinch merge), which gives the
   canonical sleeve of the homotopy class: the sequence of triangles of its
   lift to the universal cover.
4. The shortest path through the sleeve is found with the funnel algorithm
   (Lee & Preparata 1984; the "simple stupid funnel" formulation of
   Mononen 2010), piece by piece between the pinches the string must go through.

Every geometric decision (walk, funnel) uses exact orientation tests
(a floating-point filter with Shewchuk's error bound, falling back to exact
rational arithmetic), so the string touches obstacle corners exactly and the
result passes ``world.path_free``. The result's interior vertices are vertices
of the free region (obstacle corners, map corners, intersection points of
overlapping obstacles) where the string bends; it never passes through an
obstacle's interior but may touch corners and slide along edges.

References
----------
D. T. Lee and F. P. Preparata, "Euclidean shortest paths in the presence of
rectilinear barriers", Networks 14(3):393-410, 1984.

J. Hershberger and J. Snoeyink, "Computing minimum length paths of a given
homotopy class", Computational Geometry: Theory and Applications
4(2):63-97, 1994.

M. Mononen, "Simple Stupid Funnel Algorithm", 2010 (digestingduck blog).

J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast robust
geometric predicates", Discrete & Computational Geometry 18:305-363, 1997.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import PathError
from .triangulation import orient, triangulation_of
from .world import PolygonWorld

__all__ = ["homotopic_shortest_path", "homotopic_shortest_path_length"]

# How far (relative to the coordinates' magnitude) a segment accepted by world.segments_free
# may graze into an obstacle in exact arithmetic before it is called invalid: GEOS, which decides
# segments_free, rounds intersection points, so it accepts segments that clip a corner by ~1e-16.
_SNAP_TOLERANCE = 1e-9

_EDGE, _PINCH = 0, 1


# -- the walk: the input path as a reduced word of edge crossings and pinch passages -----------------


def _push(word, symbol):
    """Append ``symbol`` to ``word``, cancelling an immediate back-track (free reduction)."""
    if word:
        top = word[-1]
        if symbol[0] == _EDGE:
            if top[0] == _EDGE and top[1] == symbol[2] and top[2] == symbol[1]:
                word.pop()
                return
        elif top[0] == _PINCH and top[1] == symbol[1]:
            # Through the same pinch twice in a row (wedge A -> B -> C): once, A -> C.
            word.pop()
            if top[2] != symbol[3]:
                word.append((_PINCH, symbol[1], top[2], symbol[3]))
            return
    word.append(symbol)


def _rotate(tri, v, t_from, t_to, word):
    """Record the edge crossings that turn about vertex ``v`` from ``t_from`` to ``t_to`` (one sector)."""
    fan = tri.fan[v]
    sector, i = fan[t_from]
    _, j = fan[t_to]
    chain, cyclic = tri.sectors[v][sector]
    if cyclic:
        # An interior vertex: both ways round are homotopic; take the shorter.
        n = len(chain)
        forward = (j - i) % n
        step = 1 if forward <= n - forward else -1
        count = forward if step == 1 else n - forward
        for _ in range(count):
            nxt = (i + step) % n
            _push(word, (_EDGE, chain[i], chain[nxt]))
            i = nxt
        return
    step = 1 if j > i else -1
    while i != j:
        _push(word, (_EDGE, chain[i], chain[i + step]))
        i += step


def _nearest_wedge(tri, v, q):
    """The triangle at ``v`` whose wedge the direction v -> q misses by a rounding error, if any.

    Used where ``world.segments_free`` accepted a segment that, in exact
    arithmetic, grazes into an obstacle at the corner ``v``.
    """
    xv = tri.xy[v]
    dx, dy = q[0] - xv[0], q[1] - xv[1]
    dn = math.hypot(dx, dy)
    best, best_slack = -1, -math.inf
    for cand in tri.fan[v]:
        c = tri.tris[cand].index(v)
        slack = math.inf
        for other, sign in ((tri.tris[cand][(c + 1) % 3], 1.0), (tri.tris[cand][(c + 2) % 3], -1.0)):
            ex, ey = tri.xy[other][0] - xv[0], tri.xy[other][1] - xv[1]
            en = math.hypot(ex, ey)
            # The wedge is convex: the direction is inside iff it is on the inner side of both
            # its edges; the smaller sine says by how much it misses.
            slack = min(slack, sign * (ex * dy - ey * dx) / (en * dn))
        if slack > best_slack:
            best, best_slack = cand, slack
    if best == -1 or best_slack < -_SNAP_TOLERANCE:
        raise PathError(f"the path leaves the free space at the corner {xv}")
    return best


def _turn(tri, t, v, q, word):
    """At vertex ``v`` of triangle ``t``, move to the triangle the path enters heading for ``q``.

    The new triangle's closed wedge at ``v`` contains the direction from ``v``
    to ``q``. Turning within ``t``'s sector is a sequence of edge crossings;
    going into another sector is a passage through the pinch ``v``.
    """
    xv = tri.xy[v]
    fan = tri.fan[v]
    home = fan[t][0]
    best, best_cost = -1, None
    for cand, (sector, pos) in fan.items():
        c = tri.tris[cand].index(v)
        a = tri.xy[tri.tris[cand][(c + 1) % 3]]
        b = tri.xy[tri.tris[cand][(c + 2) % 3]]
        if orient(xv, a, q) >= 0 and orient(xv, b, q) <= 0:
            cost = (0, abs(pos - fan[t][1])) if sector == home else (1, 0)
            if best_cost is None or cost < best_cost:
                best, best_cost = cand, cost
    if best == -1:
        best = _nearest_wedge(tri, v, q)
    target_sector = fan[best][0]
    if target_sector == home:
        _rotate(tri, v, t, best, word)
    else:
        home_first = tri.sectors[v][home][0][0]
        target_first = tri.sectors[v][target_sector][0][0]
        _rotate(tri, v, t, home_first, word)
        _push(word, (_PINCH, v, home, target_sector))
        _rotate(tri, v, target_first, best, word)
    return best


def _clipped_corner(xy, p, q, u, w):
    """The end of boundary edge u-w that the segment p -> q passes within rounding distance of."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    norm = math.hypot(dx, dy)
    dist = {v: abs(dx * (xy[v][1] - p[1]) - dy * (xy[v][0] - p[0])) / norm for v in (u, w)}
    v = min(dist, key=dist.get)
    scale = max(abs(p[0]), abs(p[1]), abs(q[0]), abs(q[1]), norm, 1.0)
    if dist[v] > _SNAP_TOLERANCE * scale:
        raise PathError(f"the segment {p} -> {q} leaves the free space across the edge {xy[u]} - {xy[w]}")
    return v


def _walk_segment(tri, t, p, q, word):
    """Walk the segment p -> q from triangle ``t`` (whose closure contains p); return q's triangle."""
    side = {}
    xy, tris, nbr = tri.xy, tri.tris, tri.nbr
    for _ in range(4 * len(tris) + 8):
        if tri.contains(t, q):
            return t
        ids = tris[t]
        s = []
        for v in ids:
            o = side.get(v)
            if o is None:
                o = side[v] = orient(p, q, xy[v])
            s.append(o)
        # Exit through the interior of an edge: its start is right of the line, its end left.
        for k in range(3):
            if s[k] < 0 and s[(k + 1) % 3] > 0:
                t2 = nbr[t][k]
                if t2 != -1:
                    _push(word, (_EDGE, t, t2))
                    t = t2
                    break
                # Across the free region's boundary: exactly, the segment clips an obstacle
                # corner by a rounding error that world.segments_free (GEOS) tolerates. Take
                # it as passing through that corner, as GEOS does.
                v = _clipped_corner(xy, p, q, ids[k], ids[(k + 1) % 3])
                side[v] = 0
                t = _turn(tri, t, v, q, word)
                break
        else:
            # Exit through a vertex on the line: the one ahead if a whole edge is on it.
            on = [ids[k] for k in range(3) if s[k] == 0]
            if not on:
                raise RuntimeError(f"walk lost the segment {p} -> {q}")
            v = on[0]
            if len(on) == 2:
                u, w = xy[on[0]], xy[on[1]]
                ahead = (w[0] - u[0]) * (q[0] - p[0]) + (w[1] - u[1]) * (q[1] - p[1])
                v = on[1] if ahead > 0 else on[0]
            t = _turn(tri, t, v, q, word)
    raise RuntimeError(f"walk did not reach the end of the segment {p} -> {q}")


def _reduced_word(tri, points):
    """The input path's reduced word of crossings (its canonical sleeve)."""
    t = tri.locate(points[0])
    if t == -1:
        raise PathError(f"the path's start {points[0]} is not in the free space")
    word = []
    for p, q in zip(points, points[1:]):
        if p != q:
            t = _walk_segment(tri, t, p, q, word)
    return word


# -- the funnel ------------------------------------------------------------------------------------


def _dot(o, a, b):
    return (a[0] - o[0]) * (b[0] - o[0]) + (a[1] - o[1]) * (b[1] - o[1])


def _beyond(apex, boundary, point, sign):
    """True when ``point`` is strictly outside the funnel side ``apex -> boundary`` (sign +1: left side).

    A point on that side's ray counts as beyond (the funnel closes there); a
    point on the opposite ray does not (the funnel is a half-plane then).
    """
    o = orient(apex, boundary, point)
    if o == sign:
        return True
    return o == 0 and _dot(apex, boundary, point) > 0


def _funnel(start, end, portals):
    """Shortest path from ``start`` to ``end`` through the portals (left, right) in order."""
    gates = portals + [(end, end)]
    path = [start]
    apex = left = right = start
    left_i = right_i = -1
    i, n = 0, len(gates)
    while i < n:
        new_left, new_right = gates[i]
        # Right side: tighten unless the new right point passes the left side.
        if new_right != right and orient(apex, right, new_right) >= 0:
            if apex == left or apex == right or not _beyond(apex, left, new_right, 1):
                right, right_i = new_right, i
            else:
                corner, k = left, left_i
                if (orient(apex, left, new_right) == 0
                        and _dot(apex, new_right, new_right) < _dot(apex, left, left)):
                    corner, k = new_right, i          # collinear: bend at the nearer point
                path.append(corner)
                apex = left = right = corner
                left_i = right_i = k
                i = k + 1
                continue
        if new_left != left and orient(apex, left, new_left) <= 0:
            if apex == right or apex == left or not _beyond(apex, right, new_left, -1):
                left, left_i = new_left, i
            else:
                corner, k = right, right_i
                if (orient(apex, right, new_left) == 0
                        and _dot(apex, new_left, new_left) < _dot(apex, right, right)):
                    corner, k = new_left, i
                path.append(corner)
                apex = left = right = corner
                left_i = right_i = k
                i = k + 1
                continue
        i += 1
    path.append(end)
    return path


def _tidy(points):
    """Drop repeated points and interior points where the string goes straight on."""
    out = []
    for p in points:
        if out and p == out[-1]:
            continue
        while (len(out) >= 2 and orient(out[-2], out[-1], p) == 0
               and _dot(out[-1], out[-2], p) < 0):
            out.pop()
        out.append(p)
    if len(out) == 1:
        out.append(out[0])
    return out


def _string(tri, start, end, word):
    """The taut string of a reduced word: funnel pieces joined at the pinches it passes."""
    result, piece_start, portals = [start], start, []
    for symbol in word:
        if symbol[0] == _EDGE:
            portals.append(tri.portal(symbol[1], symbol[2]))
        else:
            pinch = tri.xy[symbol[1]]
            result.extend(_funnel(piece_start, pinch, portals)[1:])
            piece_start, portals = pinch, []
    result.extend(_funnel(piece_start, end, portals)[1:])
    return _tidy(result)


# -- public API ------------------------------------------------------------------------------------


def _checked_points(world, points):
    xy = np.asarray(points, dtype=float)
    if xy.size == 0:
        xy = xy.reshape(0, 2)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise PathError(f"the path must be an (n, 2) array of points, not shape {xy.shape}")
    if len(xy) < 2:
        raise PathError(f"the path has {len(xy)} point(s); a path needs at least a start and a goal")
    if not np.isfinite(xy).all():
        i = int(np.flatnonzero(~np.isfinite(xy).all(axis=1))[0])
        raise PathError(f"point {i} of the path, {tuple(xy[i].tolist())}, is not finite")
    ok = world.segments_free(xy[:-1], xy[1:])
    if not ok.all():
        i = int(np.flatnonzero(~ok)[0])
        raise PathError(f"segment {i} of the path, {tuple(xy[i].tolist())} -> {tuple(xy[i + 1].tolist())}, "
                        "is not free; "
                        "the taut string is defined only for a valid path")
    return xy


def homotopic_shortest_path(world: PolygonWorld, points: ArrayLike) -> NDArray[np.float64]:
    """Return the shortest path homotopic to ``points`` in ``world``: the taut string.

    Parameters
    ----------
    world : PolygonMap
        The polygon world; its closed free space ``world.free_region`` is
        where the string lives (it may touch corners and slide along edges).
    points : array-like, shape (n, 2)
        A valid polyline in ``world`` (every segment free under
        ``world.segments_free``), ``n >= 2``.

    Returns
    -------
    numpy.ndarray, shape (k, 2)
        The string's waypoints: the same first and last point as ``points``
        (bit for bit) and, in between, the free-region vertices where the
        string bends. ``k >= 2``; a path that is already taut comes back
        with only its bends.

    Raises
    ------
    PathError
        When ``points`` has fewer than two points, a non-finite value, or a
        segment that is not free (the message names it).

    Examples
    --------
    >>> from ptr_ompl import PolygonMap
    >>> world = PolygonMap(100, 100, [[(40, 40), (60, 40), (60, 60), (40, 60)]], (10, 50), (90, 50))
    >>> homotopic_shortest_path(world, [(10, 50), (50, 90), (90, 50)]).tolist()   # over the top
    [[10.0, 50.0], [40.0, 60.0], [60.0, 60.0], [90.0, 50.0]]
    >>> homotopic_shortest_path(world, [(10, 50), (50, 10), (90, 50)]).tolist()   # under it
    [[10.0, 50.0], [40.0, 40.0], [60.0, 40.0], [90.0, 50.0]]
    """
    xy = _checked_points(world, points)
    tri = triangulation_of(world)
    pts = [(float(x), float(y)) for x, y in xy]
    word = _reduced_word(tri, pts)
    return np.array(_string(tri, pts[0], pts[-1], word), dtype=float)


def homotopic_shortest_path_length(world: PolygonWorld, points: ArrayLike) -> float:
    """Length of :func:`homotopic_shortest_path` ``(world, points)``: the best any homotopy-keeping
    post-processor can reach from this path."""
    string = homotopic_shortest_path(world, points)
    return float(np.hypot(*np.diff(string, axis=0).T).sum())
