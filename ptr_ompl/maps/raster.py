"""Occupancy grids as exact polygons: the union of the occupied pixel squares, no OMPL needed.

:func:`occupancy_to_polygons` turns a boolean grid (``True`` = occupied) into
the exact union of its occupied pixel squares, as valid shapely polygons:

* every vertex is a corner (collinear vertices are merged), holes are kept;
* nothing is smoothed or approximated: the coordinates are grid lines mapped
  to the world with ``origin + index * resolution``;
* two occupied pixels that touch only at a corner (the other two pixels of the
  2 x 2 block free) are returned separately, as *pinch points*. The polygons
  alone would leave such a corner free (the closure rule of
  :mod:`ptr_ompl.maps.polygon_map`); a :class:`~ptr_ompl.maps.PolygonMap`
  given the pinch points blocks every point and segment that touches them, so
  free space is 4-connected and a diagonal wall of pixels is a wall.

Method (linear in the number of pixels, vectorized with numpy): the boundary
edges between pixels that differ are merged into maximal straight runs, each
directed with the occupied side on its left; the runs are linked into rings
(at a pinch the ring turns towards its own pixel), a ring that passes through
one pinch twice is split there into a shell and a hole touching it, and each
hole goes into the smallest shell that contains a pixel next to it. GEOS's
union of the pixel squares gives the same region but takes ~15 s on a
1000 x 1000 maze; this takes a fraction of a second.

Coordinates: with ``flip_y=False`` (bare images, OMPL's PPM demo) pixel
``(r, c)`` is the square ``[x0 + c res, x0 + (c+1) res] x [y0 + r res, y0 + (r+1) res]``.
With ``flip_y=True`` (ROS ``map_server``: row 0 is the top of the image, y up)
it is ``[x0 + c res, x0 + (c+1) res] x [y0 + (H-1-r) res, y0 + (H-r) res]``.

``python -m studies.raster_speed`` (a study in the repository's studies/ folder) prints the timing figures of a
generated 1000 x 1000 maze.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

__all__ = ["RasterGrid", "RasterPolygons", "occupancy_to_polygons", "pixel_to_world", "world_to_pixel", "maze_grid",
           "floorplan_grid"]

# Direction codes of the axis-aligned run directions: +x, +y, -x, -y (counter-clockwise order,
# so code + 1 mod 4 is a left turn).
_DIRS = np.array([(1, 0), (0, 1), (-1, 0), (0, -1)], dtype=np.int64)


@dataclass(frozen=True)
class RasterGrid:
    """An occupancy grid and its pixel-to-world mapping (see :func:`occupancy_to_polygons`).

    ``occupied`` is the (H, W) boolean grid; :meth:`is_free` looks up the one
    pixel a point falls in, as OMPL's ``Point2DPlanning`` demo does (a point
    on an edge takes the pixel above/right of it; the far border the last
    pixel; outside the grid is not free).

    >>> grid = RasterGrid(np.array([[False, True]]))
    >>> grid.is_free(0.5, 0.5), grid.is_free(1.5, 0.5), grid.is_free(2.5, 0.5)
    (True, False, False)
    """

    occupied: np.ndarray
    origin: tuple = (0.0, 0.0)
    resolution: float = 1.0
    flip_y: bool = False

    def is_free(self, x, y):
        """True when the pixel holding ``(x, y)`` is free (one lookup, no geometry)."""
        h, w = self.occupied.shape
        gx = (x - self.origin[0]) / self.resolution
        gy = (y - self.origin[1]) / self.resolution
        if not (0.0 <= gx <= w and 0.0 <= gy <= h):
            return False
        c = min(int(math.floor(gx)), w - 1)
        r = min(int(math.floor(gy)), h - 1)
        return not bool(self.occupied[h - 1 - r if self.flip_y else r, c])

    def to_dict(self):
        """The grid as JSON-ready data (rows of 0/1), for sending it to a worker process."""
        return {"occupied": self.occupied.astype(np.uint8).tolist(), "origin": list(self.origin),
                "resolution": self.resolution, "flip_y": self.flip_y}

    @classmethod
    def from_dict(cls, data):
        """The inverse of :meth:`to_dict`."""
        return cls(np.asarray(data["occupied"], dtype=bool), tuple(data["origin"]), float(data["resolution"]),
                   bool(data["flip_y"]))


@dataclass(frozen=True)
class RasterPolygons:
    """The exact obstacle region of a grid.

    ``region`` is a valid shapely Polygon or MultiPolygon (empty when nothing
    is occupied), ``pinches`` an ``(k, 2)`` float array of the pinch points in
    world coordinates; ``width``/``height`` the world size of the grid and
    ``origin`` its lower-left corner.
    """

    region: shapely.Geometry
    pinches: np.ndarray
    origin: tuple
    width: float
    height: float

    @property
    def polygons(self):
        """The region's polygons as a tuple (holes kept)."""
        return tuple(shapely.get_parts(self.region)) if not self.region.is_empty else ()


def _check_grid(occupied):
    grid = np.asarray(occupied)
    if grid.ndim != 2 or grid.shape[0] < 1 or grid.shape[1] < 1:
        raise ValueError(f"occupancy grid of shape {grid.shape} must be 2-D and non-empty")
    return grid.astype(bool, copy=False)


def _runs(diff):
    """Maximal runs of equal non-zero values along axis 1 of ``diff`` (an int8 array).

    Returns ``(line, lo, hi, value)``: run ``k`` covers ``diff[line[k], lo[k]:hi[k]]``, all ``value[k]``.
    """
    padded = np.zeros((diff.shape[0], diff.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = diff
    change = padded[:, 1:] != padded[:, :-1]            # a run starts or ends between columns
    start_line, start = np.nonzero(change[:, :-1] & (padded[:, 1:-1] != 0))
    end_line, end = np.nonzero(change[:, 1:] & (padded[:, 1:-1] != 0))
    # Both are in row-major order and each run has exactly one start and one end, so they pair up.
    return start_line, start, end + 1, diff[start_line, start]


def _directed_runs(grid):
    """The boundary of the occupied pixels as maximal directed runs, occupied side on the left.

    Coordinates are grid vertices ``(x, y) = (column, row)``. Returns
    ``(start, end, code)`` arrays.
    """
    h, w = grid.shape
    q = np.zeros((h + 2, w + 2), dtype=np.int8)
    q[1:-1, 1:-1] = grid
    # Horizontal edges on line y = r between pixel rows r-1 and r: +1 when the pixel above (row r) is occupied.
    dh = q[1:, 1:-1] - q[:-1, 1:-1]                      # (h+1, w)
    r, lo, hi, v = _runs(dh)
    fwd = v > 0                                            # occupied above: run goes +x
    hs = np.column_stack([np.where(fwd, lo, hi), r])
    he = np.column_stack([np.where(fwd, hi, lo), r])
    hc = np.where(fwd, 0, 2)
    # Vertical edges on line x = c between pixel columns c-1 and c: +1 when the right pixel is occupied.
    dv = q[1:-1, 1:] - q[1:-1, :-1]                      # (h, w+1)
    c, lo, hi, v = _runs(dv.T)
    up = v < 0                                             # occupied on the left (-x side): run goes +y
    vs = np.column_stack([c, np.where(up, lo, hi)])
    ve = np.column_stack([c, np.where(up, hi, lo)])
    vc = np.where(up, 1, 3)
    return (np.vstack([hs, vs]).astype(np.int64), np.vstack([he, ve]).astype(np.int64),
            np.concatenate([hc, vc]).astype(np.int64))


def _pinch_mask(grid):
    """Interior grid vertices whose 2 x 2 block is a diagonal pair: ``mask[i, j]`` is vertex (x=j+1, y=i+1)."""
    a, b, c, d = grid[:-1, :-1], grid[:-1, 1:], grid[1:, :-1], grid[1:, 1:]
    return (a == d) & (b == c) & (a != b)


def _rings(grid):
    """Simple rings (vertex arrays in grid coordinates, not closed) of the occupied region's boundary."""
    h, w = grid.shape
    start, end, code = _directed_runs(grid)
    if len(start) == 0:
        return []
    stride = w + 1
    skey = start[:, 1] * stride + start[:, 0]
    ekey = end[:, 1] * stride + end[:, 0]
    pinch = np.zeros((h + 1, w + 1), dtype=bool)
    pinch[1:-1, 1:-1] = _pinch_mask(grid)
    at_pinch = pinch[end[:, 1], end[:, 0]]
    # At an ordinary vertex one run starts; at a pinch two do, and the ring turns left (towards its pixel).
    order = np.argsort(skey * 4 + code, kind="stable")
    sorted_keys = (skey * 4 + code)[order]
    target = ekey * 4 + np.where(at_pinch, (code + 1) % 4, 0)
    nxt = order[np.searchsorted(sorted_keys, target)]
    seen = np.zeros(len(start), dtype=bool)
    nxt_list = nxt.tolist()
    rings = []
    for first in range(len(start)):
        if seen[first]:
            continue
        cycle = []
        k = first
        while not seen[k]:
            seen[k] = True
            cycle.append(k)
            k = nxt_list[k]
        rings.extend(_split_at_repeats(start[cycle]))
    return rings


def _split_at_repeats(ring):
    """Split a ring that visits a vertex twice (only possible at a pinch) into simple rings."""
    keys = ring[:, 1] * (1 << 32) + ring[:, 0]
    if len(np.unique(keys)) == len(keys):
        return [ring]
    seen = {}
    for i, key in enumerate(keys.tolist()):
        if key in seen:
            j = seen[key]
            inner = ring[j:i]
            outer = np.vstack([ring[:j], ring[i:]])
            return _split_at_repeats(inner) + _split_at_repeats(outer)
        seen[key] = i
    raise AssertionError("unreachable")


def _signed_area2(ring):
    x, y = ring[:, 0], ring[:, 1]
    return int(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def occupancy_to_polygons(occupied, *, origin=(0.0, 0.0), resolution=1.0, flip_y=False):
    """The exact union of the occupied pixel squares of ``occupied`` (2-D, True = occupied).

    Parameters
    ----------
    occupied : array_like of bool, shape (H, W)
        Row ``r``, column ``c`` is pixel ``(r, c)``.
    origin : (float, float)
        World position of grid vertex (column 0, the row-0 edge when
        ``flip_y`` is False, the last row's bottom edge when it is True).
    resolution : float
        Side of a pixel in world units (> 0, finite).
    flip_y : bool
        False: y grows with the row (bare images, OMPL's PPM demo).
        True: row 0 is the top (ROS map_server).

    Returns
    -------
    RasterPolygons

    Examples
    --------
    >>> grid = [[1, 1, 0],
    ...         [1, 0, 1]]        # (0,0),(0,1),(1,0) form an L; (1,2) touches (0,1) at a corner
    >>> out = occupancy_to_polygons(grid)
    >>> [len(p.exterior.coords) - 1 for p in out.polygons]     # an L hexagon and a square
    [6, 4]
    >>> out.pinches.tolist()
    [[2.0, 1.0]]
    >>> occupancy_to_polygons([[0, 1], [0, 0]], origin=(10, 20), resolution=0.5, flip_y=True).region.bounds
    (10.5, 20.5, 11.0, 21.0)
    """
    grid = _check_grid(occupied)
    res = float(resolution)
    if not (math.isfinite(res) and res > 0):
        raise ValueError(f"resolution {resolution!r} must be a finite number > 0")
    x0, y0 = float(origin[0]), float(origin[1])
    h, w = grid.shape
    rings = _rings(grid)
    shells, holes = [], []
    for ring in rings:
        (shells if _signed_area2(ring) > 0 else holes).append(ring)
    shell_polys = [shapely.Polygon(s) for s in shells]
    hole_lists = [[] for _ in shells]
    if holes and shells:
        # A point inside the occupied pixel left of each hole's first run: it lies in the hole's own
        # shell and in shells around that one, never in a shell inside the hole.
        probe = np.array([hole[0] + 0.5 * (np.sign(hole[1] - hole[0]) + _left(np.sign(hole[1] - hole[0])))
                          for hole in holes])
        tree = shapely.STRtree(shell_polys)
        which, shell_index = tree.query(shapely.points(probe), predicate="within")
        areas = shapely.area(np.asarray(shell_polys, dtype=object))[shell_index]
        best = {}
        for k, s, a in zip(which.tolist(), shell_index.tolist(), areas.tolist()):
            if k not in best or a < best[k][1]:
                best[k] = (s, a)
        for k, hole in enumerate(holes):
            hole_lists[best[k][0]].append(hole)
    polys = [shapely.Polygon(s, hs) if hs else p for s, hs, p in zip(shells, hole_lists, shell_polys)]
    region = shapely.MultiPolygon(polys) if len(polys) > 1 else (polys[0] if polys else shapely.Polygon())

    def to_world(xy):
        out = np.empty_like(xy, dtype=float)
        out[:, 0] = x0 + xy[:, 0] * res
        out[:, 1] = y0 + ((h - xy[:, 1]) if flip_y else xy[:, 1]) * res
        return out

    region = shapely.transform(region, to_world)
    iy, ix = np.nonzero(_pinch_mask(grid))
    pinches = to_world(np.column_stack([ix + 1, iy + 1]).astype(float)) if len(ix) else np.empty((0, 2))
    return RasterPolygons(region, pinches, (x0, y0), w * res, h * res)


def _left(d):
    return np.array([-d[1], d[0]])


def pixel_to_world(row, col, shape, *, origin=(0.0, 0.0), resolution=1.0, flip_y=False):
    """``(xmin, ymin, xmax, ymax)`` of pixel ``(row, col)`` of a grid of ``shape``, as :func:`occupancy_to_polygons` maps it."""
    h = shape[0]
    x0, y0 = float(origin[0]), float(origin[1])
    res = float(resolution)
    lo_row = (h - 1 - row) if flip_y else row
    return (x0 + col * res, y0 + lo_row * res, x0 + (col + 1) * res, y0 + (lo_row + 1) * res)


def world_to_pixel(x, y, shape, *, origin=(0.0, 0.0), resolution=1.0, flip_y=False):
    """The ``(row, col)`` of the pixel containing world point ``(x, y)`` (on an edge: the pixel above/right;
    on the map's far border: the last pixel), or None outside the grid."""
    h, w = shape
    gx = (x - origin[0]) / resolution
    gy = (y - origin[1]) / resolution
    if not (0.0 <= gx <= w and 0.0 <= gy <= h):
        return None
    col = min(int(math.floor(gx)), w - 1)
    gy_row = min(int(math.floor(gy)), h - 1)
    return ((h - 1 - gy_row) if flip_y else gy_row, col)


# -- generators (seeded) for the bundled maps and the speed figures ---------------------------------

def maze_grid(cells, *, corridor=3, wall=2, seed=0):
    """A perfect maze (randomized depth-first search) of ``cells x cells`` cells as an occupancy grid.

    Corridors ``corridor`` px wide, walls ``wall`` px thick; the grid is
    ``cells * (corridor + wall) + wall`` pixels square and about
    ``wall / (corridor + wall)`` occupied (40% with the defaults). The entry
    cell (0, 0) is top-left, the last cell bottom-right.
    """
    rng = np.random.default_rng(seed)
    s = corridor + wall
    size = cells * s + wall
    occ = np.ones((size, size), dtype=bool)
    visited = np.zeros((cells, cells), dtype=bool)

    def open_cell(i, j):
        occ[wall + i * s: wall + i * s + corridor, wall + j * s: wall + j * s + corridor] = False

    visited[0, 0] = True
    open_cell(0, 0)
    stack = [(0, 0)]
    while stack:
        i, j = stack[-1]
        options = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                   if 0 <= i + di < cells and 0 <= j + dj < cells and not visited[i + di, j + dj]]
        if not options:
            stack.pop()
            continue
        ni, nj = options[int(rng.integers(len(options)))]
        visited[ni, nj] = True
        open_cell(ni, nj)
        r0, c0 = wall + min(i, ni) * s, wall + min(j, nj) * s
        if ni != i:
            occ[r0 + corridor: r0 + s, c0: c0 + corridor] = False
        else:
            occ[r0: r0 + corridor, c0 + corridor: c0 + s] = False
        stack.append((ni, nj))
    return occ


def floorplan_grid(height=240, width=360, *, wall=4, door=14, seed=0):
    """A floor-plan-like occupancy grid: outer walls, rooms split recursively, one door per wall, furniture.

    Also carries a few diagonal single pixels (pinches) and unknown-free
    islands are left to the caller. Deterministic for a given ``seed``.
    """
    rng = np.random.default_rng(seed)
    occ = np.zeros((height, width), dtype=bool)
    occ[:wall, :] = occ[-wall:, :] = True
    occ[:, :wall] = occ[:, -wall:] = True

    def split(r0, r1, c0, c1, depth):
        hgt, wid = r1 - r0, c1 - c0
        if depth == 0 or max(hgt, wid) < 4 * door:
            # furniture: a table in the middle of big rooms
            if hgt > 3 * door and wid > 3 * door and rng.random() < 0.7:
                th, tw = int(hgt * 0.25), int(wid * 0.3)
                tr, tc = r0 + (hgt - th) // 2, c0 + (wid - tw) // 2
                occ[tr:tr + th, tc:tc + tw] = True
            return
        if wid >= hgt:
            c = int(rng.integers(c0 + 2 * door, c1 - 2 * door))
            occ[r0:r1, c:c + wall] = True
            d = int(rng.integers(r0 + 2, r1 - door - 2))
            occ[d:d + door, c:c + wall] = False
            split(r0, r1, c0, c, depth - 1)
            split(r0, r1, c + wall, c1, depth - 1)
        else:
            r = int(rng.integers(r0 + 2 * door, r1 - 2 * door))
            occ[r:r + wall, c0:c1] = True
            d = int(rng.integers(c0 + 2, c1 - door - 2))
            occ[r:r + wall, d:d + door] = False
            split(r0, r, c0, c1, depth - 1)
            split(r + wall, r1, c0, c1, depth - 1)

    split(wall, height - wall, wall, width - wall, 3)
    return occ
