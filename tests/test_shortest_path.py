"""shortest_path: the exact optimum, checked against hand computations, another library's
published test data, and brute force on generated worlds."""

import math
from math import sqrt

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ptr_ompl import MapError, PathError, PolygonMap, PtrOmplError
from ptr_ompl import shortest_path
from ptr_ompl.maps import shortest_path_length
from worlds import obstacles, polyline_length


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def world(obs, start, goal, size=(100, 100)):
    return PolygonMap(size[0], size[1], list(obs), start, goal)


def check_path(w, path, start, goal):
    """The invariants every returned path must satisfy."""
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) >= 2
    assert tuple(path[0]) == tuple(map(float, start)) and tuple(path[-1]) == tuple(map(float, goal))
    assert w.path_free(path)


# ---- (a) small worlds computed by hand ----------------------------------------------------------

class TestHandComputed:
    def test_square_between_start_and_goal_three_legs(self):
        w = world([rect(40, 40, 60, 60)], (10, 50), (90, 50))
        path = shortest_path(w)
        check_path(w, path, (10, 50), (90, 50))
        # around either side: to a near corner, along the 20-long edge, from the far corner
        assert shortest_path_length(w) == pytest.approx(2 * math.hypot(30, 10) + 20, rel=1e-12)
        assert len(path) == 4

    def test_square_on_the_diagonal_two_legs(self):
        w = world([rect(40, 40, 60, 60)], (10, 10), (90, 90))
        path = shortest_path(w)
        check_path(w, path, (10, 10), (90, 90))
        # via corner (40, 60) or (60, 40): legs (30, 50) and (50, 30)
        assert shortest_path_length(w) == pytest.approx(2 * math.hypot(30, 50), rel=1e-12)
        assert tuple(path[1]) in {(40.0, 60.0), (60.0, 40.0)} and len(path) == 3

    def test_wall_with_a_gap(self):
        w = world([rect(45, 0, 55, 40), rect(45, 60, 55, 100)], (10, 90), (90, 90))
        path = shortest_path(w)
        check_path(w, path, (10, 90), (90, 90))
        assert path[1:-1].tolist() == [[45.0, 60.0], [55.0, 60.0]]
        assert shortest_path_length(w) == pytest.approx(2 * math.hypot(35, 30) + 10, rel=1e-12)
        # straight through the gap
        assert shortest_path_length(w, (10, 50), (90, 50)) == pytest.approx(80.0, rel=1e-12)

    def test_visible_goal_is_the_straight_segment(self):
        w = world([rect(40, 40, 60, 60)], (10, 10), (70, 30))
        path = shortest_path(w)
        assert path.tolist() == [[10.0, 10.0], [70.0, 30.0]]
        assert shortest_path_length(w) == pytest.approx(math.hypot(60, 20), rel=1e-12)

    def test_overlapping_squares(self):
        # (60, 60) lies inside the second square and (50, 50) inside the first: the path wraps
        # the union's corners (30, 60) and (50, 70), which are collinear with the goal.
        w = world([rect(30, 30, 60, 60), rect(50, 50, 70, 70)], (10, 10), (90, 90))
        path = shortest_path(w)
        check_path(w, path, (10, 10), (90, 90))
        assert shortest_path_length(w) == pytest.approx(math.hypot(20, 50) + math.hypot(60, 30), rel=1e-12)
        for corner in path[1:-1]:
            assert not any(shapely.Polygon(o).contains(shapely.Point(corner)) for o in w.obstacles)

    def test_overlapping_bars_forming_a_plus(self):
        w = world([rect(30, 45, 70, 55), rect(45, 20, 55, 80)], (50, 10), (50, 90))
        check_path(w, shortest_path(w), (50, 10), (50, 90))
        # (50, 10) -> (30, 45) passes left of (45, 20); then the bar's 10-long left edge; then mirrored
        assert shortest_path_length(w) == pytest.approx(2 * math.hypot(20, 35) + 10, rel=1e-12)

    def test_path_slides_along_an_edge(self):
        w = world([rect(30, 0, 70, 50)], (10, 10), (90, 10))
        path = shortest_path(w)
        check_path(w, path, (10, 10), (90, 10))
        assert path[1:-1].tolist() == [[30.0, 50.0], [70.0, 50.0]]   # the middle leg is the top edge
        assert shortest_path_length(w) == pytest.approx(2 * math.hypot(20, 40) + 40, rel=1e-12)
        # start and goal level with the top edge: one straight segment along it
        assert shortest_path(w, (10, 50), (90, 50)).tolist() == [[10.0, 50.0], [90.0, 50.0]]

    def test_path_bends_at_a_pinch_between_two_obstacles(self):
        # The squares meet only at (50, 50), each touching a map edge: the point is the one
        # passage, and each free wedge there is 90 degrees (not a reflex corner).
        w = world([rect(20, 0, 50, 50), rect(50, 50, 80, 100)], (40, 90), (90, 10))
        path = shortest_path(w)
        check_path(w, path, (40, 90), (90, 10))
        assert path.tolist() == [[40.0, 90.0], [50.0, 50.0], [90.0, 10.0]]
        assert shortest_path_length(w) == pytest.approx(math.hypot(10, 40) + math.hypot(40, 40), rel=1e-12)
        # and straight through the pinch, sliding along both edges on y = 50
        assert shortest_path_length(w, (10, 10), (90, 90)) == pytest.approx(
            2 * math.hypot(10, 40) + 60, rel=1e-12)

    def test_start_and_goal_on_obstacle_corners(self):
        w = world([rect(40, 40, 60, 60)], (40, 40), (60, 60))
        path = shortest_path(w)
        check_path(w, path, (40, 40), (60, 60))
        assert shortest_path_length(w) == pytest.approx(40.0, rel=1e-12)

    def test_identical_start_and_goal(self):
        w = world([rect(40, 40, 60, 60)], (10, 10), (90, 90))
        assert shortest_path(w, (40, 60), (40, 60)).tolist() == [[40.0, 60.0], [40.0, 60.0]]
        assert shortest_path_length(w, (5, 5), (5, 5)) == 0.0

    def test_defaults_are_the_maps_start_and_goal(self):
        w = world([rect(40, 40, 60, 60)], (10, 50), (90, 50))
        assert np.array_equal(shortest_path(w), shortest_path(w, w.start, w.goal))

    def test_a_map_file_path_is_accepted(self, tmp_path):
        w = world([rect(40, 40, 60, 60)], (10, 50), (90, 50))
        w.to_file(tmp_path / "square.json")
        assert shortest_path_length(tmp_path / "square.json") == shortest_path_length(w)


class TestNoPathAndBadInput:
    def test_wall_across_the_map_has_no_path(self):
        w = world([rect(45, 0, 55, 100)], (10, 50), (90, 50))
        with pytest.raises(PathError, match=r"no collision-free path from start \(10.0, 50.0\)"):
            shortest_path(w)
        with pytest.raises(PtrOmplError):
            shortest_path_length(w)

    def test_obstacles_sharing_an_edge_leave_no_gap(self):
        # x = 50, 40 <= y <= 60 is on both squares' boundaries but has no free space beside it
        w = world([rect(30, 0, 50, 60), rect(50, 40, 70, 100)], (10, 90), (90, 10))
        with pytest.raises(PathError):
            shortest_path(w)
        with pytest.raises(MapError, match=r"start \(50.0, 50.0\) lies in the obstacle region"):
            shortest_path(w, (50, 50), (90, 10))

    def test_start_inside_an_obstacle(self):
        w = world([rect(40, 40, 60, 60)], (10, 10), (90, 90))
        with pytest.raises(MapError, match=r"start \(50.0, 50.0\) lies inside obstacle 0"):
            shortest_path(w, (50, 50), None)

    def test_goal_outside_the_map(self):
        w = world([rect(40, 40, 60, 60)], (10, 10), (90, 90))
        with pytest.raises(MapError, match=r"goal \(101.0, 5.0\) lies outside the map \[0, 100\] x \[0, 100\]"):
            shortest_path_length(w, None, (101, 5))

    @pytest.mark.parametrize("bad", [(1.0,), "ab", (1.0, float("nan")), {"x": 1, "y": 2}, 3.0])
    def test_malformed_query_point(self, bad):
        w = world([rect(40, 40, 60, 60)], (10, 10), (90, 90))
        with pytest.raises(MapError, match="start"):
            shortest_path(w, bad)


# ---- (b) published test data of other libraries ------------------------------------------------
#
# jannikmi/extremitypathfinder, tests/test_cases.py (and the older tests/test_main.py): a
# boundary polygon with holes, queries ((start, goal), (path, distance)). Their free space is the
# boundary polygon minus the holes, closed (points on edges are accepted), like ours; each
# environment below is translated into a PolygonMap whose free region equals theirs exactly
# (asserted in test_translation_is_exact).

# GRID_ENV_PARAMS: a 19 x 10 grid world; a blocked cell (x, y) is the unit square [x, x+1] x [y, y+1]
# (store_grid_world; the published path (0.5, 6) -> (5, 5) -> ... -> (18, 6) confirms it). Cells on the
# border are the "obstacles changing boundary"; holes 1 and 2 meet at the single point (7, 6).
EPF_GRID_SIZE = (19, 10)
EPF_GRID_CELLS = [
    (0, 1), (1, 1), (2, 1), (3, 1),
    (17, 9), (17, 8), (17, 7), (17, 5), (17, 4), (17, 3), (17, 2), (17, 1), (17, 0),
    (5, 5), (5, 6), (6, 6), (6, 7), (7, 7),
    (7, 5),
]
# TEST_DATA_GRID_ENV (27 cases); the last one, ((0.5, 6), (9, 6)), is from the older tests/test_main.py
# (later replaced because its optimum is not unique; the length is).
EPF_GRID_CASES = [
    (((15, 5), (15, 5)), ([(15, 5), (15, 5)], 0.0)),
    (((15, 5), (15, 6)), ([(15, 5), (15, 6)], 1.0)),
    (((15, 5), (16, 6)), ([(15, 5), (16, 6)], sqrt(2))),
    (((15, 0), (15, 6)), ([(15, 0), (15, 6)], 6.0)),
    (((17, 5), (16, 5)), ([(17, 5), (16, 5)], 1.0)),
    (((7, 8), (7, 9)), ([(7, 8), (7, 9)], 1.0)),
    (((4, 2), (4, 3)), ([(4, 2), (4, 3)], 1.0)),
    (((6, 8), (6, 9)), ([(6, 8), (6, 9)], 1.0)),
    (((4, 2), (4, 1)), ([(4, 2), (4, 1)], 1.0)),
    (((5, 5), (5, 7)), ([(5, 5), (5, 7)], 2.0)),
    (((6, 8), (5, 7)), ([(6, 8), (5, 7)], sqrt(2))),
    (((4, 1), (5, 7)), ([(4, 1), (5, 7)], sqrt(1**2 + 6**2))),
    (((4, 2), (5, 7)), ([(4, 2), (5, 7)], sqrt(1**2 + 5**2))),
    (((2, 2), (5, 7)), ([(2, 2), (5, 7)], sqrt(3**2 + 5**2))),
    (((10, 3), (17, 6)), ([(10, 3), (17, 6)], sqrt(7**2 + 3**2))),
    (((10, 3), (8, 8)), ([(10, 3), (8, 8)], sqrt(2**2 + 5**2))),
    (((10, 3), (8, 5)), ([(10, 3), (8, 5)], sqrt(2**2 + 2**2))),
    (((5, 1), (3, 3)), ([(5, 1), (4, 2), (3, 3)], sqrt(2**2 + 2**2))),
    (((6.5, 5.5), (7.5, 6.5)), ([(6.5, 5.5), (7, 6), (7.5, 6.5)], sqrt(1**2 + 1**2))),
    (((8, 4), (8, 8)), ([(8, 4), (8, 5), (8, 6), (8, 7), (8, 8)], 4)),
    (((8, 4), (8, 9)), ([(8, 4), (8, 5), (8, 6), (8, 7), (8, 8), (8, 9)], 5)),
    (((0.5, 6), (18.5, 0.5)),
     ([(0.5, 6.0), (5, 5), (6, 5), (7, 5), (8, 5), (17, 6), (18, 6), (18.5, 0.5)], 23.18783787537749)),
    (((0.5, 6), (9, 5.5)), ([(0.5, 6.0), (5, 5), (6, 5), (7, 5), (8, 5), (9.0, 5.5)], 8.727806217396338)),
    (((0.5, 6), (18.5, 9)),
     ([(0.5, 6.0), (5, 5), (6, 5), (7, 5), (8, 5), (18, 7), (18.5, 9.0)], 19.869364068640845)),
    (((6.9, 4), (7, 9)), ([(6.9, 4.0), (7, 6), (8, 7), (8, 8), (7, 9)], 5.830925564196269)),
    (((6.5, 4), (7, 9)), ([(6.5, 4.0), (7, 6), (8, 7), (8, 8), (7, 9)], 5.889979937555021)),
    (((0.5, 0.5), (0.5, 2.5)), ([(0.5, 0.5), (4, 1), (4, 2), (0.5, 2.5)], 8.071067811865476)),
    (((16.5, 0.5), (18.5, 0.5)), ([(16.5, 0.5), (17, 6), (18, 6), (18.5, 0.5)], 12.045361017187261)),
    (((16.5, 9.5), (18.5, 9.5)), ([(16.5, 9.5), (17, 7), (18, 7), (18.5, 9.5)], 6.0990195135927845)),
    (((0.5, 6), (9, 6)), ([(0.5, 6.0), (5, 5), (6, 5), (7, 6), (8, 6), (9, 6)], 9.023985791019538)),
]
# INVALID_DESTINATION_DATA: outside the map, outside the boundary polygon, inside a hole.
EPF_GRID_INVALID = [
    ((-1, 5.0), (17, 0.5)), ((17, 0.5), (-1, 5.0)), ((20, 5.0), (17, 0.5)), ((17, 0.5), (20, 5.0)),
    ((1, -5.0), (17, 0.5)), ((17, 0.5), (1, -5.0)), ((1, 11.0), (17, 0.5)), ((17, 0.5), (1, 11.0)),
    ((17.5, 5.0), (17, 0.5)), ((17, 0.5), (17.5, 5.0)), ((1, 1.5), (17, 0.5)), ((17, 0.5), (1, 1.5)),
    ((6.5, 6.5), (17, 0.5)), ((17, 0.5), (6.5, 6.5)),
]

# POLY_ENV_PARAMS: boundary [(0, 0), (10, 0), (9, 5), (10, 10), (0, 10)] and one hole. In a 10 x 10
# map the part outside the boundary is the triangle (10, 0), (10, 10), (9, 5): an obstacle.
EPF_POLY_BOUNDARY = [(0.0, 0.0), (10.0, 0.0), (9.0, 5.0), (10.0, 10.0), (0.0, 10.0)]
EPF_POLY_HOLES = [[(3.0, 7.0), (5.0, 9.0), (4.6, 7.0), (5.0, 4.0)]]
EPF_POLY_OBSTACLES = [[(10.0, 0.0), (10.0, 10.0), (9.0, 5.0)], *EPF_POLY_HOLES]
EPF_POLY_CASES = [  # TEST_DATA_POLY_ENV (19 cases)
    (((1, 1), (1, 1)), ([(1, 1), (1, 1)], 0.0)),
    (((1, 1), (1, 2)), ([(1, 1), (1, 2)], 1.0)),
    (((1, 1), (2, 1)), ([(1, 1), (2, 1)], 1.0)),
    (((1, 0), (1, 1)), ([(1, 0), (1, 1)], 1.0)),
    (((9.5, 2.5), (8.5, 2.5)), ([(9.5, 2.5), (8.5, 2.5)], 1.0)),
    (((0, 2), (0, 1)), ([(0, 2), (0, 1)], 1.0)),
    (((1, 0), (5, 0)), ([(1, 0), (5, 0)], 4.0)),
    (((4, 8), (3, 8)), ([(4, 8), (3, 8)], 1.0)),
    (((4, 8), (4.1, 8.1)), ([(4, 8), (4.1, 8.1)], sqrt(2 * (0.1**2)))),
    (((9, 5), (8, 5)), ([(9, 5), (8, 5)], 1.0)),
    (((3, 7), (2, 7)), ([(3, 7), (2, 7)], 1.0)),
    (((3, 7), (5, 9)), ([(3, 7), (5, 9)], sqrt(8))),
    (((4.6, 7), (5, 9)), ([(4.6, 7), (5, 9)], sqrt((0.4**2) + (2**2)))),
    (((5, 4), (5, 9)), ([(5, 4), (5, 9)], 5)),
    (((9, 5), (5, 9)), ([(9, 5), (5, 9)], sqrt(2 * (4**2)))),
    (((9, 4), (9, 6)), ([(9, 4), (9, 5), (9, 6)], 2)),
    (((9.1, 4), (9.1, 6)), ([(9.1, 4.0), (9.0, 5.0), (9.1, 6.0)], 2.009975124224178)),
    (((4, 4.5), (6, 4.5)), ([(4.0, 4.5), (5.0, 4.0), (6.0, 4.5)], 2.23606797749979)),
    (((4, 8.5), (6, 8.5)), ([(4.0, 8.5), (5.0, 9.0), (6.0, 8.5)], 2.23606797749979)),
]

# OVERLAP_POLY_ENV_PARAMS: a non-convex boundary and holes that overlap it and each other. In a
# 50 x 50 map the outside of the boundary is: the 0.5-wide border strip (four rectangles), the notch
# [9.5, 25.5] x [0.5, 10.5] and the hook from the left edge (the boundary's pocket).
EPF_OVERLAP_BOUNDARY = [
    (9.5, 10.5), (25.5, 10.5), (25.5, 0.5), (49.5, 0.5), (49.5, 49.5), (0.5, 49.5), (0.5, 16.5),
    (9.5, 16.5), (9.5, 45.5), (10.0, 45.5), (10.0, 30.5), (35.5, 30.5), (35.5, 14.5), (0.5, 14.5),
    (0.5, 0.5), (9.5, 0.5),
]
EPF_OVERLAP_HOLES = [
    [(40.5, 4.5), (29.5, 4.5), (29.5, 15.0), (40.5, 15.0)],
    [(45.4, 14.5), (44.6, 14.5), (43.4, 20.5), (46.6, 20.5)],
    [(40, 34), (10.5, 34), (10.5, 40), (40, 40)],
    [(9, 34), (5, 34), (5, 40), (9, 40)],
    [(31.5, 5.390098048839718), (31.5, 10.909901951439679), (42.5, 13.109901951160282),
     (42.5, 7.590098048560321)],
]
EPF_OVERLAP_OBSTACLES = [
    rect(0, 0, 50, 0.5), rect(0, 49.5, 50, 50), rect(0, 0, 0.5, 50), rect(49.5, 0, 50, 50),
    rect(9.5, 0.5, 25.5, 10.5),
    [(0.5, 14.5), (35.5, 14.5), (35.5, 30.5), (10.0, 30.5), (10.0, 45.5), (9.5, 45.5), (9.5, 16.5),
     (0.5, 16.5)],
    *EPF_OVERLAP_HOLES,
]
EPF_OVERLAP_CASES = [  # TEST_DATA_OVERLAP_POLY_ENV (2 cases)
    (((1, 1), (5, 20)),
     ([(1, 1), (9.5, 10.5), (25.5, 10.5), (29.5, 4.5), (40.5, 4.5), (42.5, 7.590098048560321),
       (42.5, 13.109901951160282), (35.5, 30.5), (10.5, 34.0), (10.0, 45.5), (9.5, 45.5), (9, 34), (5, 20)],
      138.23115155299263)),
    (((2, 38), (45, 45)), ([(2.0, 38.0), (9.5, 45.5), (10.0, 45.5), (45.0, 45.0)], 46.11017296417249)),
]

# SEPARATED_ENV: the square [-5, 5]^2 cut by the hole [-5.1, 5.1] x [1, 2]; query (0, 0) -> (0, 4) is
# unreachable. Shifted by +5 into a 10 x 10 map, the hole clipped to the map is [0, 10] x [6, 7]
# (the same free space). Their commented-out variant with the hole ending exactly on the boundary
# ("path possible") is not ported: here an obstacle edge on the map border leaves no gap.
EPF_SEPARATED_OBSTACLES = [rect(0, 6, 10, 7)]


def epf_grid_world():
    cells = [rect(x, y, x + 1, y + 1) for x, y in EPF_GRID_CELLS]
    return PolygonMap(*EPF_GRID_SIZE, cells, (15, 5), (15, 6), name="epf-grid")


def epf_poly_world():
    return PolygonMap(10, 10, EPF_POLY_OBSTACLES, (1, 1), (1, 2), name="epf-poly")


def epf_overlap_world():
    return PolygonMap(50, 50, EPF_OVERLAP_OBSTACLES, (1, 1), (5, 20), name="epf-overlap")


def _epf_domain(boundary, holes):
    return shapely.Polygon(boundary).difference(shapely.union_all([shapely.Polygon(h) for h in holes]))


class TestExtremityPathFinderData:
    @pytest.mark.parametrize("make, boundary, holes", [
        (epf_poly_world, EPF_POLY_BOUNDARY, EPF_POLY_HOLES),
        (epf_overlap_world, EPF_OVERLAP_BOUNDARY, EPF_OVERLAP_HOLES),
    ])
    def test_translation_is_exact(self, make, boundary, holes):
        assert make().free_region.equals(_epf_domain(boundary, holes))

    def test_separated_translation_is_exact(self):
        w = PolygonMap(10, 10, EPF_SEPARATED_OBSTACLES, (5, 5), (5, 9))
        theirs = shapely.affinity.translate(
            _epf_domain([(5, 5), (-5, 5), (-5, -5), (5, -5)], [[(-5.1, 1), (-5.1, 2), (5.1, 2), (5.1, 1)]]), 5, 5)
        assert w.free_region.equals(theirs)

    @pytest.mark.parametrize("make, cases", [
        (epf_grid_world, EPF_GRID_CASES),
        (epf_poly_world, EPF_POLY_CASES),
        (epf_overlap_world, EPF_OVERLAP_CASES),
    ], ids=["grid", "poly", "overlap"])
    def test_published_lengths(self, make, cases):
        w = make()
        for (start, goal), (their_path, their_length) in cases:
            # the transcription: their path is free here and has their length
            assert w.path_free(their_path), (start, goal)
            assert polyline_length(their_path) == pytest.approx(their_length, rel=1e-12, abs=1e-12)
            for a, b in ((start, goal), (goal, start)):   # they test the reverse query too
                path = shortest_path(w, a, b)
                check_path(w, path, a, b)
                assert polyline_length(path) == pytest.approx(their_length, rel=1e-12, abs=1e-12), (a, b)
                assert shortest_path_length(w, a, b) == pytest.approx(their_length, rel=1e-12, abs=1e-12)

    @pytest.mark.parametrize("start, goal", EPF_GRID_INVALID)
    def test_invalid_destinations_are_rejected(self, start, goal):
        with pytest.raises(MapError, match="lies"):
            shortest_path(epf_grid_world(), start, goal)

    def test_separated_environment_has_no_path(self):
        w = PolygonMap(10, 10, EPF_SEPARATED_OBSTACLES, (5, 5), (5, 9))
        with pytest.raises(PathError, match="no collision-free path"):
            shortest_path(w)


def test_pyvisgraph_collinear_square():
    # TaipanRex/pyvisgraph, tests/test_pvg.py, TestCollinear.test_collin5: a square of "radius" 0.2
    # about (1, 1) with two corners on the diagonal from s = (0, 0) to t = (1.7, 1.7); the shortest
    # path must not use those two corners (verts[1], verts[3]). pyvisgraph has no boundary: the map
    # is [0, 2]^2. Its length (not published there) is two legs via verts[0] or verts[2].
    r, n, c = 0.2, 4, (1.0, 1.0)
    verts = [(r * math.cos(2 * math.pi * i / n - math.pi / 4) + c[0],
              r * math.sin(2 * math.pi * i / n - math.pi / 4) + c[1]) for i in range(n)]
    s, t = (0.0, 0.0), (1.7, 1.7)
    w = PolygonMap(2, 2, [verts], s, t)
    path = shortest_path(w)
    check_path(w, path, s, t)
    corners = [tuple(p) for p in path[1:-1]]
    assert verts[1] not in corners and verts[3] not in corners
    two_legs = min(math.dist(s, verts[k]) + math.dist(verts[k], t) for k in (0, 2))
    assert shortest_path_length(w) == pytest.approx(two_legs, rel=1e-12)


# ---- (c) properties on generated worlds ---------------------------------------------------------

def floyd_length(w, points):
    """Shortest path length from points[0] to points[1] over the complete visibility graph of ``points``."""
    pts = np.asarray(points, dtype=float)
    i, j = np.triu_indices(len(pts), k=1)
    free = w.segments_free(pts[i], pts[j])
    d = np.full((len(pts), len(pts)), np.inf)
    np.fill_diagonal(d, 0.0)
    length = np.hypot(*(pts[i] - pts[j]).T)
    d[i[free], j[free]] = d[j[free], i[free]] = length[free]
    for k in range(len(pts)):
        d = np.minimum(d, d[:, k:k + 1] + d[k:k + 1, :])
    return float(d[0, 1])


def all_free_vertices(w):
    """Every ring vertex of the free region: no reflex filter, no pruning."""
    return np.unique(shapely.get_coordinates(w.free_region), axis=0)


grid_obstacles = st.lists(
    st.one_of(
        st.tuples(*[st.integers(0, 10)] * 4).filter(lambda r: r[0] != r[2] and r[1] != r[3]).map(
            lambda r: rect(10 * min(r[0], r[2]), 10 * min(r[1], r[3]), 10 * max(r[0], r[2]), 10 * max(r[1], r[3]))),
        st.lists(st.tuples(st.integers(0, 10), st.integers(0, 10)), min_size=3, max_size=3).filter(
            lambda p: (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) != (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])).map(
            lambda p: [(10.0 * x, 10.0 * y) for x, y in p]),
    ),
    max_size=6,
)
query_point = st.one_of(
    st.tuples(st.integers(0, 10), st.integers(0, 10)).map(lambda p: (10.0 * p[0], 10.0 * p[1])),
    st.tuples(st.floats(0, 100), st.floats(0, 100)),
)


@st.composite
def queries(draw):
    """A world (grid-aligned obstacles with shared edges, pinches and collinear corners, or the
    shared float-coordinate generator) with a free start and goal."""
    obs = draw(st.one_of(grid_obstacles, obstacles(max_count=6)))
    start, goal = draw(query_point), draw(query_point)
    assume(start != goal)
    try:
        w = PolygonMap(100, 100, obs, start, goal)
    except MapError:
        assume(False)
    return w


@settings(max_examples=150, deadline=None)
@given(queries())
def test_optimum_equals_brute_force_over_all_vertices(w):
    expected = floyd_length(w, [w.start, w.goal, *all_free_vertices(w)])
    if math.isinf(expected):
        with pytest.raises(PathError):
            shortest_path(w)
        return
    path = shortest_path(w)
    check_path(w, path, w.start, w.goal)
    assert polyline_length(path) == pytest.approx(expected, rel=1e-9, abs=1e-9)


@settings(max_examples=100, deadline=None)
@given(queries(), st.integers(0, 2**32 - 1))
def test_optimum_is_bounded_by_straight_line_and_any_sampled_free_polyline(w, seed):
    try:
        path = shortest_path(w)
    except PathError:
        return
    check_path(w, path, w.start, w.goal)
    length = polyline_length(path)
    straight = math.dist(w.start, w.goal)
    assert length >= straight * (1 - 1e-12)
    if w.segment_free(w.start, w.goal):
        assert len(path) == 2
    # An upper bound that knows nothing of corners: the best polyline through random free samples.
    samples = np.random.default_rng(seed).uniform(0, 100, (80, 2))
    samples = samples[w.points_free(samples)]
    assert length <= floyd_length(w, [w.start, w.goal, *samples]) * (1 + 1e-12)
    # No shortcut between two waypoints is shorter than the path between them.
    for i in range(len(path) - 2):
        for j in range(i + 2, len(path)):
            if w.segment_free(path[i], path[j]):
                assert polyline_length(path[i:j + 1]) == pytest.approx(math.dist(path[i], path[j]), rel=1e-9)


def test_fifty_squares_equals_brute_force():
    # A world like the benchmark maps (seeded): 50 possibly overlapping squares in 600 x 600.
    rng = np.random.default_rng(2021)
    obs = []
    for _ in range(50):
        side = rng.uniform(20, 60)
        x, y = rng.uniform(0, 600 - side, 2)
        obs.append(rect(x, y, x + side, y + side))
    w = PolygonMap(600, 600, obs, (1, 1), (599, 599))
    path = shortest_path(w)
    check_path(w, path, w.start, w.goal)
    expected = floyd_length(w, [w.start, w.goal, *all_free_vertices(w)])
    assert polyline_length(path) == pytest.approx(expected, rel=1e-9)
