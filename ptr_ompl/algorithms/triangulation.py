"""Exact orientation and a constrained Delaunay triangulation of a polygon world's free region.

The geometry under :mod:`ptr_ompl.algorithms.taut_string`: :func:`orient` is the
exact sign of a 2-D turn (a floating-point filter with Shewchuk's error bound,
falling back to rational arithmetic), :class:`Triangulation` cuts the closed
free space into triangles (``shapely.constrained_delaunay_triangles``: no
Steiner points, holes and touching obstacles handled) with their adjacency and
the fans of triangles around each vertex, and :func:`triangulation_of` caches
it per world.

>>> orient((0, 0), (1, 0), (0, 1)), orient((0, 0), (1, 0), (2, 0)), orient((0, 0), (0, 1), (1, 0))
(1, 0, -1)
"""

from __future__ import annotations

import weakref
from fractions import Fraction

import numpy as np
import shapely

from .world import PolygonWorld

__all__ = ["orient", "orient_exact", "Triangulation", "triangulation_of"]

# Shewchuk's bound on the rounding error of the floating-point 2-D orientation
# determinant, (3 + 16 eps) eps with eps = 2**-53: a result larger than this
# times |detleft| + |detright| has the right sign.
ORIENT_ERRBOUND = (3.0 + 16.0 * 2.0 ** -53) * 2.0 ** -53
# Below this magnitude the products may be subnormal and the bound no longer
# holds; such determinants go to exact arithmetic.
TINY = 1e-290


def orient_exact(ax, ay, bx, by, cx, cy):
    """The sign of the turn (a, b, c) given as six coordinates, in exact rational arithmetic."""
    det = ((Fraction(ax) - Fraction(cx)) * (Fraction(by) - Fraction(cy))
           - (Fraction(ay) - Fraction(cy)) * (Fraction(bx) - Fraction(cx)))
    return (det > 0) - (det < 0)


def orient(a, b, c):
    """Sign of the turn a -> b -> c: +1 left (counter-clockwise), -1 right, 0 collinear. Exact."""
    ax, ay = a
    bx, by = b
    cx, cy = c
    left = (ax - cx) * (by - cy)
    right = (ay - cy) * (bx - cx)
    det = left - right
    bound = ORIENT_ERRBOUND * (abs(left) + abs(right))
    if det > bound and bound > TINY:
        return 1
    if det < -bound and bound > TINY:
        return -1
    return orient_exact(ax, ay, bx, by, cx, cy)


class Triangulation:
    """A constrained Delaunay triangulation of a world's free region, with adjacency and vertex fans.

    Triangles are counter-clockwise vertex-id triples; edge ``k`` of a
    triangle joins its vertices ``k`` and ``k + 1``, and ``nbr[t][k]`` is the
    triangle across it (-1 on the free region's boundary). Around each
    vertex the incident triangles form *sectors*: chains of triangles joined
    by edges through the vertex, separated by obstacle (or map-outside)
    wedges. A vertex with two or more sectors is a pinch.
    """

    def __init__(self, free_region):
        parts = shapely.get_parts(shapely.constrained_delaunay_triangles(free_region))
        corners = shapely.get_coordinates(shapely.get_exterior_ring(parts)).reshape(-1, 4, 2)[:, :3]
        index = {}
        self.xy = []
        self.tris = []
        for triangle in corners:
            ids = []
            for x, y in triangle:
                key = (float(x), float(y))
                if key not in index:
                    index[key] = len(self.xy)
                    self.xy.append(key)
                ids.append(index[key])
            turn = orient(self.xy[ids[0]], self.xy[ids[1]], self.xy[ids[2]])
            if turn == 0:
                raise RuntimeError(f"the triangulation of the free region has a flat triangle "
                                   f"{[self.xy[i] for i in ids]}")
            self.tris.append(tuple(ids) if turn > 0 else (ids[0], ids[2], ids[1]))
        self._build_adjacency()
        self._build_fans()
        coords = np.array(self.xy, dtype=float)
        self._corners = coords[np.array(self.tris, dtype=np.intp).reshape(-1, 3)]

    def _build_adjacency(self):
        edges = {}
        for t, tri in enumerate(self.tris):
            for k in range(3):
                u, w = tri[k], tri[(k + 1) % 3]
                edges.setdefault((min(u, w), max(u, w)), []).append((t, k))
        self.nbr = [[-1, -1, -1] for _ in self.tris]
        for sides in edges.values():
            if len(sides) > 2:
                raise RuntimeError("the triangulation of the free region has an edge shared by "
                                   f"{len(sides)} triangles")
            if len(sides) == 2:
                (t1, k1), (t2, k2) = sides
                self.nbr[t1][k1] = t2
                self.nbr[t2][k2] = t1

    def _build_fans(self):
        """Group the triangles around each vertex into sectors, ordered counter-clockwise."""
        incident = [[] for _ in self.xy]
        for t, tri in enumerate(self.tris):
            for c, v in enumerate(tri):
                incident[v].append((t, c))
        # fan[v][t] = (sector, position); sectors[v][s] = (chain, cyclic)
        self.fan = []
        self.sectors = []
        for v, around in enumerate(incident):
            # Rotating counter-clockwise about v leaves triangle t across its edge (c + 2) % 3,
            # the edge from its previous vertex to v; clockwise across edge c.
            ccw = {t: self.nbr[t][(c + 2) % 3] for t, c in around}
            cw = {t: self.nbr[t][c] for t, c in around}
            position, chains = {}, []
            starts = [t for t, _ in around if cw[t] == -1] + [t for t, _ in around]
            for first in starts:
                if first in position:
                    continue
                chain, t = [], first
                while t != -1 and t not in position:
                    position[t] = (len(chains), len(chain))
                    chain.append(t)
                    t = ccw[t]
                chains.append((chain, t != -1))
            self.fan.append(position)
            self.sectors.append(chains)

    def contains(self, t, p):
        """True when point ``p`` lies in the closed triangle ``t`` (exact)."""
        a, b, c = (self.xy[v] for v in self.tris[t])
        return orient(a, b, p) >= 0 and orient(b, c, p) >= 0 and orient(c, a, p) >= 0

    def locate(self, p):
        """A triangle whose closure contains ``p``, or -1 when ``p`` is outside the free region."""
        a, b, c = self._corners[:, 0], self._corners[:, 1], self._corners[:, 2]
        px, py = p

        def side(u, w):
            return (w[:, 0] - u[:, 0]) * (py - u[:, 1]) - (w[:, 1] - u[:, 1]) * (px - u[:, 0])

        # A loose floating-point filter; the exact test decides.
        scale = 1e-9 * (1.0 + abs(px) + abs(py)) ** 2
        near = (side(a, b) >= -scale) & (side(b, c) >= -scale) & (side(c, a) >= -scale)
        for t in np.flatnonzero(near):
            if self.contains(int(t), p):
                return int(t)
        return -1

    def portal(self, t1, t2):
        """The edge shared by ``t1`` and ``t2`` as (left, right) points seen crossing from t1 to t2."""
        k = self.nbr[t1].index(t2)
        tri = self.tris[t1]
        return self.xy[tri[(k + 1) % 3]], self.xy[tri[k]]


_CACHE: weakref.WeakKeyDictionary[PolygonWorld, Triangulation] = weakref.WeakKeyDictionary()


def triangulation_of(world: PolygonWorld) -> Triangulation:
    """The (cached) triangulation of ``world``'s free region."""
    tri = _CACHE.get(world)
    if tri is None:
        tri = Triangulation(world.free_region)
        _CACHE[world] = tri
    return tri
