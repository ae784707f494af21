"""ptr_ompl.maps.raster: the polygonization of occupancy grids against a brute-force pixel model.

The reference is defined from the pixels alone, in exact rational arithmetic
(no shapely): a point is free when it lies in the map, outside the interior
of the union of the occupied squares (the outside of the map counts as
occupied) and is not a pinch (an interior grid vertex whose 2 x 2 block is a
diagonal pair). A segment is free when every point of it is: it is cut at
every grid line it crosses, and each cut point and the midpoint of each open
piece between cuts (a piece lies in one open pixel or on one open pixel edge,
so its midpoint stands for all of it) is tested as a point.
"""

from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ptr_ompl import PolygonMap
from ptr_ompl.maps.raster import floorplan_grid, maze_grid, occupancy_to_polygons, pixel_to_world, world_to_pixel


# -- the brute-force model -----------------------------------------------------------------------

def _occupied(grid_up, r, c):
    h, w = grid_up.shape
    return not (0 <= r < h and 0 <= c < w) or bool(grid_up[r, c])


def _cells(v):
    """Pixel indices whose closed extent along one axis contains the rational ``v``."""
    f = v.numerator // v.denominator
    return (f - 1, f) if v.denominator == 1 else (f,)


def ref_point_free(grid_up, gx, gy):
    """Exact point test in grid units (x = column, y = row of the y-up grid)."""
    h, w = grid_up.shape
    if not (0 <= gx <= w and 0 <= gy <= h):
        return False
    around = [(r, c) for r in _cells(gy) for c in _cells(gx)]
    if all(_occupied(grid_up, r, c) for r, c in around):
        return False                                   # in the interior of the obstacle region
    if len(around) == 4 and 0 < gx < w and 0 < gy < h:
        a, b, c, d = (_occupied(grid_up, r, cc) for r, cc in around)
        if a == d and b == c and a != b:
            return False                               # a pinch
    return True


def ref_segment_free(grid_up, p, q):
    (px, py), (qx, qy) = p, q
    ts = {Fraction(0), Fraction(1)}
    for a, b in ((px, qx), (py, qy)):
        if a != b:
            lo, hi = sorted((a, b))
            k = lo.numerator // lo.denominator
            while k <= hi:
                t = (k - a) / (b - a)
                if 0 < t < 1:
                    ts.add(t)
                k += 1
    ts = sorted(ts)
    probes = ts + [(s + t) / 2 for s, t in zip(ts, ts[1:])]
    return all(ref_point_free(grid_up, px + t * (qx - px), py + t * (qy - py)) for t in probes)


# -- strategies ------------------------------------------------------------------------------------

@st.composite
def grids(draw, max_side=7):
    h = draw(st.integers(1, max_side))
    w = draw(st.integers(1, max_side))
    cells = draw(st.lists(st.booleans(), min_size=h * w, max_size=h * w))
    grid = np.array(cells, dtype=bool).reshape(h, w)
    r, c = draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1))
    grid[r, c] = False                                 # at least one free pixel for start and goal
    return grid, (r, c)


FRAMES = st.sampled_from([((0.0, 0.0), 1.0, False), ((-3.0, 2.5), 0.5, True), ((1.25, -7.0), 0.25, False),
                          ((0.0, 0.0), 1.0, True)])


def _coordinate(side):
    # quarter-pixel steps from one pixel outside the map to one beyond, and grid lines on their own
    # (hypothesis's integers are not uniform: without these, corners are rarely drawn)
    return st.one_of(st.integers(-4, 4 * side + 4).map(lambda k: Fraction(k, 4)),
                     st.integers(0, side).map(Fraction))


def _vertex_points(h, w):
    """Every grid vertex and every pixel-edge midpoint, in grid units."""
    half = Fraction(1, 2)
    return ([(Fraction(x), Fraction(y)) for x in range(w + 1) for y in range(h + 1)]
            + [(x + half, Fraction(y)) for x in range(w) for y in range(h + 1)]
            + [(Fraction(x), y + half) for x in range(w + 1) for y in range(h)])


def _segments_through_vertices(h, w):
    """Short segments through every interior grid vertex: both diagonals, both axes."""
    half = Fraction(1, 2)
    out = []
    for x in range(1, w):
        for y in range(1, h):
            for dx, dy in ((half, half), (half, -half), (half, 0), (0, half)):
                out.append(((x - dx, y - dy), (x + dx, y + dy)))
    return out


def _world(frame, grid, gx, gy):
    (x0, y0), res, flip = frame
    return (x0 + float(gx) * res, y0 + float(gy) * res)


def _build(grid, free_cell, frame):
    (x0, y0), res, flip = frame
    h, w = grid.shape
    out = occupancy_to_polygons(grid, origin=(x0, y0), resolution=res, flip_y=flip)
    # the y-up grid: row r' covers [r', r'+1] in grid units
    grid_up = grid[::-1] if flip else grid
    r, c = free_cell
    row_up = (h - 1 - r) if flip else r
    start = _world(frame, grid, Fraction(4 * c + 1, 4), Fraction(2 * row_up + 1, 2))
    goal = _world(frame, grid, Fraction(4 * c + 3, 4), Fraction(2 * row_up + 1, 2))
    world = PolygonMap.from_obstacle_region(out.width, out.height, out.region, start, goal, origin=(x0, y0),
                                            pinches=out.pinches)
    return out, world, grid_up


SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(data=st.data(), grid_and_cell=grids(), frame=FRAMES)
def test_points_agree_with_the_pixel_model(data, grid_and_cell, frame):
    grid, cell = grid_and_cell
    out, world, grid_up = _build(grid, cell, frame)
    h, w = grid.shape
    points = data.draw(st.lists(st.tuples(_coordinate(w), _coordinate(h)), min_size=1, max_size=20))
    points += _vertex_points(h, w)
    xy = np.array([_world(frame, grid, gx, gy) for gx, gy in points])
    got = world.points_free(xy)
    want = [ref_point_free(grid_up, gx, gy) for gx, gy in points]
    assert got.tolist() == want, [(p, g) for p, g, e in zip(points, got, want) if g != e]


@SETTINGS
@given(data=st.data(), grid_and_cell=grids(), frame=FRAMES)
def test_segments_agree_with_the_pixel_model(data, grid_and_cell, frame):
    grid, cell = grid_and_cell
    out, world, grid_up = _build(grid, cell, frame)
    h, w = grid.shape
    pt = st.tuples(_coordinate(w), _coordinate(h))
    segments = data.draw(st.lists(st.tuples(pt, pt), min_size=1, max_size=15))
    segments += _segments_through_vertices(h, w)
    a = np.array([_world(frame, grid, *p) for p, _ in segments])
    b = np.array([_world(frame, grid, *q) for _, q in segments])
    got = world.segments_free(a, b)
    want = [ref_segment_free(grid_up, p, q) for p, q in segments]
    assert got.tolist() == want, [(s, g) for s, g, e in zip(segments, got, want) if g != e]
    for k in range(min(3, len(segments))):       # the OMPL fast path agrees with the batch one
        assert world.motion_free(*a[k], *b[k]) == want[k]


@settings(max_examples=200, deadline=None)
@given(grid_and_cell=grids(max_side=12), frame=FRAMES)
def test_region_is_the_exact_valid_union_with_only_corner_vertices(grid_and_cell, frame):
    grid, _ = grid_and_cell
    (x0, y0), res, flip = frame
    out = occupancy_to_polygons(grid, origin=(x0, y0), resolution=res, flip_y=flip)
    h, w = grid.shape
    rows, cols = np.nonzero(grid)
    lo = (h - 1 - rows) if flip else rows
    squares = shapely.box(x0 + cols * res, y0 + lo * res, x0 + (cols + 1) * res, y0 + (lo + 1) * res)
    assert out.region.is_valid, shapely.is_valid_reason(out.region)
    if len(rows):
        assert out.region.symmetric_difference(shapely.union_all(squares)).area == 0.0
    else:
        assert out.region.is_empty
    # Collinear vertices merged: one vertex per grid vertex whose 2 x 2 block has 1 or 3 occupied
    # pixels, two per pinch (each of the two touching rings turns there).
    q = np.zeros((h + 2, w + 2), dtype=int)
    q[1:-1, 1:-1] = grid
    count = q[:-1, :-1] + q[:-1, 1:] + q[1:, :-1] + q[1:, 1:]
    corners = int(((count == 1) | (count == 3)).sum())
    n_vertices = sum(len(ring.coords) - 1 for p in out.polygons for ring in (p.exterior, *p.interiors))
    assert n_vertices == corners + 2 * len(out.pinches)
    assert (out.width, out.height) == (w * res, h * res)


def test_a_diagonal_pair_blocks_the_corner_but_not_the_edges_beside_it():
    grid = np.array([[1, 0], [0, 1]], dtype=bool)
    out = occupancy_to_polygons(grid)
    assert out.pinches.tolist() == [[1.0, 1.0]]
    assert len(out.polygons) == 2
    world = PolygonMap.from_obstacle_region(2, 2, out.region, (0.5, 1.5), (1.5, 0.5), pinches=out.pinches)
    assert not world.is_free((1, 1))
    assert not world.segment_free((0.5, 1.5), (1.5, 0.5))        # through the corner: blocked
    assert not world.segment_free((0.5, 1.0), (1.5, 1.0))        # along the edges, across the wall
    assert world.segment_free((0.5, 1.0), (0.9, 1.0))            # along one free pixel's edge
    assert world.segment_free((0.0, 2.0), (0.9, 1.1))


def test_holes_are_kept_and_a_pocket_touching_its_shell_is_valid():
    grid = np.array([[1, 1, 1, 1],
                     [1, 0, 0, 1],
                     [1, 0, 1, 1],
                     [1, 1, 0, 1],            # (3, 2) is free and touches the hole (2, 1) at a corner
                     [1, 1, 1, 1]], dtype=bool)
    out = occupancy_to_polygons(grid)
    assert out.region.is_valid
    (polygon,) = out.polygons
    assert len(polygon.interiors) == 2
    assert out.pinches.tolist() == [[2.0, 3.0]]


def test_pixel_and_world_coordinates_are_inverse():
    shape = (4, 6)
    for flip in (False, True):
        for r in range(4):
            for c in range(6):
                x0, y0, x1, y1 = pixel_to_world(r, c, shape, origin=(-1.0, 2.0), resolution=0.5, flip_y=flip)
                assert world_to_pixel((x0 + x1) / 2, (y0 + y1) / 2, shape, origin=(-1.0, 2.0), resolution=0.5,
                                      flip_y=flip) == (r, c)
    assert world_to_pixel(-1.1, 2.0, shape, origin=(-1.0, 2.0), resolution=0.5) is None


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_resolution(bad):
    with pytest.raises(ValueError, match="resolution"):
        occupancy_to_polygons([[1]], resolution=bad)


def test_generators_are_seeded_and_near_their_occupancy():
    a, b = maze_grid(20, seed=3), maze_grid(20, seed=3)
    assert (a == b).all() and a.shape == (102, 102)
    assert 0.38 < a.mean() < 0.45
    f = floorplan_grid(seed=1)
    assert (f == floorplan_grid(seed=1)).all() and f.shape == (240, 360)
    assert occupancy_to_polygons(f).region.is_valid
