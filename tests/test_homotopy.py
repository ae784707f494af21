"""The taut string (homotopic shortest path): hand-solved worlds, properties on generated worlds, OMPL."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl
from ptr_ompl import PathError, PolygonMap, StateSpaceError
from ptr_ompl.algorithms.taut_string import homotopic_shortest_path, homotopic_shortest_path_length
from ptr_ompl.postprocessors.taut_string import HomotopicShortestPath
from ptr_ompl.adapters import path_from_array, path_to_array
from ptr_ompl import shortest_path
from ptr_ompl.maps import shortest_path_length
from worlds import obstacles, polyline_length, probe_world, worlds_with_paths

ou.setLogLevel(ou.LogLevel.LOG_WARN)

SIZE = 100.0


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def world(obs, start=(10, 50), goal=(90, 50)):
    return PolygonMap(SIZE, SIZE, obs, start, goal)


def string(w, points):
    return homotopic_shortest_path(w, points).tolist()


def approx(value):
    return pytest.approx(value, rel=1e-12, abs=1e-12)


class TestHandSolved:
    # A box 20 wide and 30 tall, its top 10 above and its bottom 20 below the start-goal line.
    BOX = rect(40, 30, 60, 60)

    def test_over_and_under_an_obstacle_are_two_classes(self):
        w = world([self.BOX])
        over = [(10, 50), (30, 90), (70, 90), (90, 50)]
        under = [(10, 50), (30, 5), (70, 5), (90, 50)]
        assert string(w, over) == [[10, 50], [40, 60], [60, 60], [90, 50]]
        assert string(w, under) == [[10, 50], [40, 30], [60, 30], [90, 50]]
        assert homotopic_shortest_path_length(w, over) == approx(2 * math.hypot(30, 10) + 20)
        assert homotopic_shortest_path_length(w, under) == approx(2 * math.hypot(30, 20) + 20)

    def test_wiggles_on_one_side_do_not_matter(self):
        w = world([self.BOX])
        wiggly = [(10, 50), (20, 80), (30, 65), (45, 95), (50, 70), (55, 99), (80, 62), (90, 50)]
        assert string(w, wiggly) == [[10, 50], [40, 60], [60, 60], [90, 50]]

    def test_u_shaped_obstacle_from_inside_the_cup(self):
        cup = [(30, 20), (70, 20), (70, 80), (60, 80), (60, 30), (40, 30), (40, 80), (30, 80)]
        w = world([cup], start=(50, 50), goal=(50, 10))
        out_over_the_right_arm = [(50, 50), (50, 90), (80, 90), (80, 10), (50, 10)]
        assert string(w, out_over_the_right_arm) == [[50, 50], [60, 80], [70, 80], [70, 20], [50, 10]]
        assert homotopic_shortest_path_length(w, out_over_the_right_arm) == approx(
            math.hypot(10, 30) + 10 + 60 + math.hypot(20, 10))
        out_over_the_left_arm = [(50, 50), (45, 85), (20, 85), (20, 15), (50, 10)]
        assert string(w, out_over_the_left_arm) == [[50, 50], [40, 80], [30, 80], [30, 20], [50, 10]]

    def test_a_loop_around_an_obstacle_is_kept(self):
        w = world([rect(40, 40, 60, 60)])
        # over the top, down the right, back under, up the left, over the top again (through the
        # corner (60, 60) exactly) to the goal: one full turn more than the direct route over it
        looped = [(10, 50), (30, 70), (70, 70), (70, 30), (30, 30), (30, 70), (90, 50)]
        assert string(w, looped) == [[10, 50], [40, 60], [60, 60], [60, 40], [40, 40], [40, 60],
                                     [60, 60], [90, 50]]
        taut = 2 * math.hypot(30, 10) + 5 * 20
        assert homotopic_shortest_path_length(w, looped) == approx(taut)
        assert taut > shortest_path_length(w) == approx(2 * math.hypot(30, 10) + 20)

    def test_a_loop_that_does_not_enclose_the_obstacle_vanishes(self):
        w = world([rect(40, 40, 60, 60)])
        loop_beside_it = [(10, 50), (20, 90), (35, 95), (30, 70), (15, 70), (90, 80), (90, 50)]
        assert string(w, loop_beside_it) == [[10, 50], [40, 60], [60, 60], [90, 50]]

    def test_a_closed_loop_shrinks_to_its_point_or_stays_wound(self):
        w = world([rect(40, 40, 60, 60)])
        assert string(w, [(10, 50), (20, 60), (10, 70), (10, 50)]) == [[10, 50], [10, 50]]
        around = [(10, 50), (30, 70), (70, 70), (70, 30), (30, 30), (10, 50)]
        assert string(w, around) == [[10, 50], [40, 60], [60, 60], [60, 40], [40, 40], [10, 50]]

    def test_a_visible_segment_is_its_own_string(self):
        w = world([rect(40, 40, 60, 60)])
        for a, b in [((10, 50), (30, 90)),
                     ((20, 60), (80, 60)),           # slides along the top edge
                     ((30, 50), (50, 70)),           # touches the corner (40, 60)
                     ((40, 40), (60, 40)),           # corner to corner along an edge
                     ((0, 0), (100, 0))]:                # along the map's border
            assert string(w, [a, b]) == [list(map(float, a)), list(map(float, b))]

    def test_a_path_already_taut_through_corners_is_unchanged(self):
        w = world([rect(40, 30, 60, 60)])
        taut = [(10, 50), (40, 60), (60, 60), (90, 50)]
        assert string(w, taut) == [list(map(float, p)) for p in taut]
        # the same with waypoints on the edges and repeated points: only the bends remain
        padded = [(10, 50), (25, 55), (40, 60), (40, 60), (50, 60), (60, 60), (75, 55), (90, 50)]
        assert string(w, padded) == [list(map(float, p)) for p in taut]

    def test_through_a_pinch_between_touching_squares(self):
        w = world([rect(20, 20, 40, 40), rect(40, 40, 60, 60)], start=(30, 50), goal=(50, 30))
        through = [(30, 50), (35, 75), (38, 42), (40, 40), (50, 30)]
        assert string(w, through) == [[30, 50], [50, 30]]       # straight through the touching corners
        around = [(30, 50), (30, 70), (70, 70), (70, 30), (50, 30)]
        assert string(w, around) == [[30, 50], [40, 60], [60, 60], [60, 40], [50, 30]]
        # through the pinch and straight back: the passages cancel
        there_and_back = [(30, 50), (50, 30), (25, 55)]
        assert string(w, there_and_back) == [[30, 50], [25, 55]]

    def test_a_pinch_the_string_must_bend_at(self):
        w = world([rect(20, 20, 40, 40), rect(40, 40, 60, 60)], start=(30, 45), goal=(55, 30))
        # from the upper-left wedge through the pinch (40, 40) into the lower-right wedge
        assert string(w, [(30, 45), (40, 40), (55, 30)]) == [[30, 45], [40, 40], [55, 30]]
        # going round instead keeps away from the pinch
        around = [(30, 45), (10, 90), (90, 90), (90, 10), (55, 30)]
        assert string(w, around) == [[30, 45], [40, 60], [60, 60], [60, 40], [55, 30]]

    def test_obstacle_touching_the_map_border_at_a_point(self):
        w = world([[(40, 10), (60, 10), (50, 0)]], start=(10, 0), goal=(90, 0))
        along_the_border = [(10, 0), (50, 0), (90, 0)]
        assert string(w, along_the_border) == [[10, 0], [90, 0]]
        over = [(10, 0), (50, 30), (90, 0)]
        assert string(w, over) == [[10, 0], [40, 10], [60, 10], [90, 0]]
        assert homotopic_shortest_path_length(w, over) == approx(2 * math.hypot(30, 10) + 20)

    def test_overlapping_obstacles_are_wrapped_as_their_union(self):
        # An L of two overlapping bars. Where their outlines cross, (50, 60), free space is convex,
        # so the string passing the inner side of the L cuts straight past it.
        w = world([rect(30, 20, 50, 80), rect(30, 60, 80, 80)], start=(10, 90), goal=(60, 50))
        assert string(w, [(10, 90), (10, 10), (60, 10), (60, 50)]) == [[10, 90], [30, 20], [50, 20], [60, 50]]
        assert string(w, [(10, 90), (85, 90), (85, 55), (60, 50)]) == [[10, 90], [80, 80], [80, 60], [60, 50]]

    def test_empty_world(self):
        w = PolygonMap(SIZE, SIZE, [], (10, 10), (90, 90))
        assert string(w, [(10, 10), (0, 100), (100, 0), (90, 90)]) == [[10, 10], [90, 90]]

    def test_the_input_is_not_modified(self):
        w = world([rect(40, 40, 60, 60)])
        xy = np.array([(10, 50), (50, 90), (90, 50)], dtype=float)
        copy = xy.copy()
        homotopic_shortest_path(w, xy)
        assert np.array_equal(xy, copy)


class TestBadInput:
    def test_fewer_than_two_points(self):
        w = world([rect(40, 40, 60, 60)])
        for points in ([], [(10, 50)]):
            with pytest.raises(PathError, match=f"has {len(points)} point"):
                homotopic_shortest_path(w, points)

    def test_a_colliding_segment_is_named(self):
        w = world([rect(40, 40, 60, 60)])
        with pytest.raises(PathError, match=r"segment 1 of the path, \(20\.0, 50\.0\) -> \(80\.0, 50\.0\)"):
            homotopic_shortest_path(w, [(10, 50), (20, 50), (80, 50), (90, 50)])

    def test_a_point_outside_the_map(self):
        w = world([rect(40, 40, 60, 60)])
        with pytest.raises(PathError, match="segment 0"):
            homotopic_shortest_path(w, [(10, 50), (-5, 50), (90, 50)])

    def test_non_finite_and_wrong_shape(self):
        w = world([rect(40, 40, 60, 60)])
        with pytest.raises(PathError, match="not finite"):
            homotopic_shortest_path(w, [(10, 50), (float("nan"), 50)])
        with pytest.raises(PathError, match="shape"):
            homotopic_shortest_path(w, [(10, 50, 0), (90, 50, 0)])


# -- properties -------------------------------------------------------------------------------------


def _free_vertices(w):
    return [tuple(map(float, c)) for c in np.unique(shapely.get_coordinates(w.free_region), axis=0)]


@st.composite
def worlds_with_degenerate_paths(draw):
    """A world and a valid path that jumps between free-region vertices, runs along edges,
    goes straight through corners and pinches, and takes random (rounded) steps."""
    obs = draw(obstacles())
    probe = probe_world(obs)
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    corners = _free_vertices(probe)
    start = corners[rng.integers(len(corners))] if rng.random() < 0.5 else tuple(np.round(rng.uniform(0, SIZE, 2)))
    assume(probe.is_free(start))
    points = [start]
    steps = draw(st.integers(2, 30))
    for _ in range(5 * steps):
        if len(points) > steps:
            break
        kind = rng.random()
        if kind < 0.35:
            candidate = corners[rng.integers(len(corners))]
        elif kind < 0.5:      # a point on the line through two corners
            a, b = (np.array(corners[rng.integers(len(corners))]) for _ in range(2))
            candidate = tuple(map(float, a + (b - a) * round(rng.random(), 1)))
        elif kind < 0.65 and len(points) >= 2:    # straight on through the last point
            a, b = np.array(points[-2]), np.array(points[-1])
            candidate = tuple(map(float, b + (b - a) * rng.integers(1, 3)))
        else:
            angle, length = rng.uniform(0, 2 * math.pi), rng.uniform(0.5, 20)
            x, y = points[-1]
            candidate = (round(x + length * math.cos(angle), 1), round(y + length * math.sin(angle), 1))
        if probe.segment_free(points[-1], candidate):
            points.append(candidate)
    assume(len(points) >= 2 and points[0] != points[-1])
    return PolygonMap(SIZE, SIZE, obs, points[0], points[-1], name="degenerate"), points


def _winding_number(loop, point):
    d = np.asarray(loop, dtype=float) - point
    turns = np.diff(np.arctan2(d[:, 1], d[:, 0]))
    return round(float(((turns + math.pi) % (2 * math.pi) - math.pi).sum()) / (2 * math.pi))


def check_string(w, points):
    out = homotopic_shortest_path(w, points)
    xy = np.asarray(points, dtype=float)
    length = polyline_length(out)
    assert w.path_free(out)
    assert tuple(out[0]) == tuple(xy[0]) and tuple(out[-1]) == tuple(xy[-1])
    assert length <= polyline_length(xy) * (1 + 1e-9)
    assert length >= math.dist(xy[0], xy[-1]) * (1 - 1e-12)
    assert length >= shortest_path_length(w, tuple(xy[0]), tuple(xy[-1])) * (1 - 1e-9)
    assert homotopic_shortest_path_length(w, out) == pytest.approx(length, rel=1e-9, abs=1e-9)
    # It bends only at free-region vertices ...
    corners = set(_free_vertices(w))
    assert all(tuple(p) in corners for p in out[1:-1].tolist())
    # ... and is taut there: obstacle material lies inside every bend.
    for a, v, b in zip(out, out[1:], out[2:]):
        u1, u2 = (a - v) / np.linalg.norm(a - v), (b - v) / np.linalg.norm(b - v)
        if abs(u1[0] * u2[1] - u1[1] * u2[0]) > 1e-6:
            small = shapely.Polygon([v + 1e-3 * (a - v), v, v + 1e-3 * (b - v)])
            assert not w.free_region.covers(small), f"the string could cut the corner at {v}"
    # Same class: the loop input + reversed string winds around no obstacle.
    loop = np.vstack([xy, out[::-1]])
    for part in shapely.get_parts(w.obstacle_union):
        if not part.is_empty:
            inside = np.array(part.representative_point().coords[0])
            assert _winding_number(loop, inside) == 0
    return out


@settings(max_examples=150, deadline=None)
@given(worlds_with_paths())
def test_properties_on_random_walks(case):
    check_string(*case)


@settings(max_examples=150, deadline=None)
@given(worlds_with_degenerate_paths())
def test_properties_on_degenerate_paths(case):
    check_string(*case)


@settings(max_examples=60, deadline=None)
@given(worlds_with_paths())
def test_the_global_optimum_is_already_taut(case):
    w, _ = case
    best = shortest_path(w)
    assert homotopic_shortest_path_length(w, best) == pytest.approx(polyline_length(best), rel=1e-9)


@settings(max_examples=60, deadline=None)
@given(worlds_with_paths(), st.data())
def test_detours_that_enclose_nothing_do_not_change_the_string(case, data):
    w, points = case
    out = homotopic_shortest_path(w, points)
    # Insert a free out-and-back excursion at some waypoint: same class, same string.
    i = data.draw(st.integers(0, len(points) - 1))
    angle = data.draw(st.floats(0, 2 * math.pi))
    x, y = points[i]
    tip = (x + 5 * math.cos(angle), y + 5 * math.sin(angle))
    assume(w.segment_free(points[i], tip))
    detoured = list(points[:i + 1]) + [tip] + list(points[i:])
    assert homotopic_shortest_path(w, detoured).tolist() == out.tolist()


def test_generated_worlds_give_strings_that_bend():
    # The properties on worlds_with_paths are only worth something if the string is not the straight segment.
    from worlds import NONTRIVIAL_SHARE, SHARE_SAMPLE, sample

    cases = sample(worlds_with_paths(), SHARE_SAMPLE)
    nontrivial = sum(len(homotopic_shortest_path(w, points)) > 2 for w, points in cases)
    assert nontrivial >= NONTRIVIAL_SHARE * len(cases), f"{nontrivial}/{len(cases)} strings keep > 2 points"


# -- the OMPL post-processor ------------------------------------------------------------------------


def test_registered_as_a_post_processor():
    assert ptr_ompl.postprocessors.POST_PROCESSORS["HomotopicShortestPath"] is HomotopicShortestPath
    assert HomotopicShortestPath.name == "HomotopicShortestPath"


def test_rewire_in_place_reports_change_and_stats():
    w = world([rect(40, 30, 60, 60)])
    si = w.simple_setup().getSpaceInformation()
    path = path_from_array(si, [(10, 50), (30, 90), (70, 90), (90, 50)])
    post = HomotopicShortestPath(si)
    assert post.shorten(path) is True
    assert path_to_array(path).tolist() == [[10, 50], [40, 60], [60, 60], [90, 50]]
    assert (post.last_stats.removed, post.last_stats.inserted, post.last_stats.checks) == (2, 2, 0)
    assert post.shorten(path) is False
    assert (post.last_stats.removed, post.last_stats.inserted) == (0, 0)


def test_rrt_paths_on_a_bundled_map_become_valid_taut_strings():
    w = ptr_ompl.load_map("map2")
    for seed in range(3):
        ptr_ompl.seed_ompl(seed)
        ss = w.simple_setup()
        si = ss.getSpaceInformation()
        planner = og.RRT(si)
        planner.setRange(w.step)
        ss.setPlanner(planner)
        assert ss.solve(5.0) and ss.haveExactSolutionPath()
        path = ss.getSolutionPath()
        before = path_to_array(path)
        HomotopicShortestPath(si).shorten(path)
        after = path_to_array(path)
        assert w.path_free(after)
        assert after[0].tolist() == before[0].tolist() and after[-1].tolist() == before[-1].tolist()
        assert polyline_length(after) <= polyline_length(before)
        assert polyline_length(after) >= shortest_path_length(w) * (1 - 1e-9)
        assert polyline_length(after) == pytest.approx(homotopic_shortest_path_length(w, before), rel=1e-12)


def test_refuses_a_space_without_a_polygon_map():
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda state: True)
    with pytest.raises(StateSpaceError, match="polygon map"):
        HomotopicShortestPath(ss.getSpaceInformation())


def test_refuses_a_clearance():
    w = world([rect(40, 40, 60, 60)])
    with pytest.raises(StateSpaceError, match="touches corners"):
        HomotopicShortestPath(w.simple_setup().getSpaceInformation(), clearance=2.0)
    with pytest.raises(StateSpaceError, match="touches corners"):
        HomotopicShortestPath(w.simple_setup(clearance=2.0).getSpaceInformation())


def test_refuses_a_colliding_path():
    w = world([rect(40, 40, 60, 60)])
    si = w.simple_setup().getSpaceInformation()
    path = path_from_array(si, [(10, 50), (30, 50), (70, 50), (90, 50)])
    with pytest.raises(PathError, match="segment 1"):
        HomotopicShortestPath(si).shorten(path)
