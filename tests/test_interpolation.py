"""Midpoint interpolation, bidirectional interpolation, shortest subsequence and vertex pulling.

Pure functions on hand-made paths first, then properties on generated polygon
worlds, then the OMPL post-processors on PolygonMap spaces and on spaces that
only have a Python validity callback (R^3, SE(2)).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl import POST_PROCESSORS, ParameterError, PolygonMap, StateSpaceError
from ptr_ompl.algorithms.dense_jumps import dense_jumps
from ptr_ompl.algorithms.midpoint import DEFAULT_MIDPOINT_TOLERANCE, bidirectional_interpolation, midpoint_interpolation
from ptr_ompl.algorithms.primitives import (
    Geometry,
    connect_each,
    distance_each,
    euclidean_distance_many,
    linear_interpolate,
    linear_interpolate_many,
)
from ptr_ompl.algorithms.subsequence import shortest_subsequence
from ptr_ompl.algorithms.vertex_pulling import DEFAULT_TOLERANCE, pull_vertices
from ptr_ompl.postprocessors.interpolation import BidirectionalInterpolation, MidpointInterpolation, VertexPulling
from ptr_ompl.adapters import path_from_array, path_to_array, seed_ompl
from ptr_ompl.algorithms.stats import Stats
from ptr_ompl.algorithms.rewiring import post_triangular_rewiring
from worlds import bounded_si, polyline_length, rrt_path, worlds_with_paths

ou.setLogLevel(ou.LogLevel.LOG_WARN)

MIDPOINT_METHODS = [midpoint_interpolation, bidirectional_interpolation]
PROCESSORS = [MidpointInterpolation, BidirectionalInterpolation, VertexPulling]


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def segment_test(world):
    return lambda a, b: world.segment_free(a, b)


def pull(world, points, **options):
    """pull_vertices on a polygon world with vectorized batched callables, as the OMPL class uses."""
    def connect_many(pts, pairs):
        xy = np.asarray(pts, dtype=float)
        index = np.asarray(pairs, dtype=np.intp)
        return world.segments_free(xy[index[:, 0]], xy[index[:, 1]]).tolist()

    callables = {"connect_many": connect_many, "interpolate_many": linear_interpolate_many,
                 "distance_many": euclidean_distance_many}
    callables.update(options)
    return pull_vertices(points, segment_test(world), **callables)


# A wall x = 50, 0 <= y <= 80 between (20, 10) and (80, 10): the shortest way passes its top (50, 80).
WALL = PolygonMap(100, 100, [rect(45, 0, 55, 80)], (20, 10), (80, 10), name="wall")
OVER_THE_WALL = [(20.0, 10.0), (30.0, 90.0), (70.0, 95.0), (80.0, 10.0)]
WALL_OPTIMUM = 2 * math.hypot(25, 70) + 10           # (20,10) -> (45,80) -> (55,80) -> (80,10)


class TestCallables:
    def test_linear_interpolation(self):
        assert linear_interpolate((0.0, 0.0), (4.0, 2.0), 0.25) == (1.0, 0.5)
        assert linear_interpolate_many([(0.0, 0.0), (1.0, 1.0)], [(4.0, 2.0), (1.0, 3.0)], [0.25, 0.5]) == \
            [(1.0, 0.5), (1.0, 2.0)]
        assert linear_interpolate_many([], [], []) == []

    def test_distances_and_loops(self):
        points = [(0.0, 0.0), (3.0, 4.0), (3.0, 0.0)]
        assert euclidean_distance_many(points, [(0, 1), (1, 2), (0, 2)]) == [5.0, 4.0, 3.0]
        assert distance_each(math.dist)(points, [(0, 1)]) == [5.0]
        assert connect_each(lambda a, b: a[0] == b[0])(points, [(0, 1), (1, 2)]) == [False, True]
        assert euclidean_distance_many(points, []) == []


class TestMidpointHandMade:
    @pytest.mark.parametrize("method", MIDPOINT_METHODS)
    def test_short_paths_are_returned_unchanged(self, method):
        free = segment_test(WALL)
        assert method([], free) == []
        assert method([(20.0, 10.0)], free) == [(20.0, 10.0)]
        assert method([(20.0, 10.0), (20.0, 90.0)], free) == [(20.0, 10.0), (20.0, 90.0)]

    @pytest.mark.parametrize("method", MIDPOINT_METHODS)
    def test_three_states_with_a_free_shortcut_lose_the_middle_one(self, method):
        stats = Stats()
        path = method([(20.0, 90.0), (50.0, 99.0), (80.0, 90.0)], segment_test(WALL), stats=stats)
        assert path == [(20.0, 90.0), (80.0, 90.0)]
        assert stats.removed == 1 and stats.inserted == 0

    def test_three_states_around_the_wall_get_the_first_free_interpolation_pair(self):
        # the chords at 1/2 (y = 54.5) and 1/4 (y = 76.75) of the legs cross the wall (top y = 80);
        # the one at 1/8 (y = 87.875) clears it
        start, top, goal = (20.0, 10.0), (50.0, 99.0), (80.0, 10.0)
        stats = Stats()
        path = midpoint_interpolation([start, top, goal], segment_test(WALL), max_passes=1, stats=stats)
        assert path[:2] == [start, (46.25, 87.875)]
        assert WALL.path_free(path) and path[0] is start and path[-1] is goal
        assert polyline_length(path) < polyline_length([start, top, goal])
        assert stats.passes == 1 and stats.inserted >= 2

    def test_the_halving_stops_at_the_resolution(self):
        # a vertex sitting on the wall's corner: no chord across it is free, whatever the share
        corner = [(20.0, 10.0), (45.0, 80.0), (55.0, 80.0), (80.0, 10.0)]
        stats = Stats()
        assert midpoint_interpolation(corner, segment_test(WALL), stats=stats) == corner
        assert stats.passes == 1 and stats.inserted == 0
        assert midpoint_interpolation(corner, segment_test(WALL), tolerance=0.0) == corner
        fine = Stats()
        midpoint_interpolation(corner, segment_test(WALL), resolution=0.01, stats=fine)
        coarse = Stats()
        midpoint_interpolation(corner, segment_test(WALL), resolution=20.0, stats=coarse)
        assert fine.checks > coarse.checks       # more halvings before giving up

    @pytest.mark.parametrize("method", MIDPOINT_METHODS)
    def test_over_the_wall_ends_near_the_optimum(self, method):
        path = method(OVER_THE_WALL, segment_test(WALL))
        assert WALL.path_free(path)
        assert path[0] is OVER_THE_WALL[0] and path[-1] is OVER_THE_WALL[-1]
        assert polyline_length(path) < WALL_OPTIMUM * 1.01

    def test_bidirectional_is_at_least_as_good_here(self):
        forward = midpoint_interpolation(OVER_THE_WALL, segment_test(WALL))
        both = bidirectional_interpolation(OVER_THE_WALL, segment_test(WALL))
        assert polyline_length(both) <= polyline_length(forward) + 1e-9

    @pytest.mark.parametrize("method", MIDPOINT_METHODS)
    @pytest.mark.parametrize("options, message", [
        ({"resolution": -1.0}, "resolution"), ({"resolution": float("nan")}, "resolution"),
        ({"resolution": True}, "resolution"), ({"fraction": 0.0}, "fraction"), ({"fraction": 1.0}, "fraction"),
        ({"max_passes": 0}, "max_passes"), ({"max_passes": 2.5}, "max_passes"),
        ({"tolerance": -1e-3}, "tolerance"),
    ])
    def test_bad_options_raise_parameter_error(self, method, options, message):
        with pytest.raises(ParameterError, match=message):
            method(OVER_THE_WALL, segment_test(WALL), **options)


class TestShortestSubsequence:
    def test_short_inputs(self):
        assert shortest_subsequence([], lambda a, b: True) == []
        assert shortest_subsequence([(0.0, 0.0)], lambda a, b: True) == [(0.0, 0.0)]
        two = [(0.0, 0.0), (1.0, 0.0)]
        assert shortest_subsequence(two, lambda a, b: True) == two

    def test_three_points(self):
        pts = [(20.0, 10.0), (50.0, 99.0), (80.0, 10.0)]
        assert shortest_subsequence(pts, segment_test(WALL)) == pts
        assert shortest_subsequence(pts, lambda a, b: True) == [pts[0], pts[2]]

    def test_beats_greedy_ptr(self):
        # PTR takes the first free shortcut, a -> c, and then cannot reach d; jumping b -> d is shorter
        a, b, c, d = (0.0, 0.0), (1.0, 0.1), (1.0, -3.0), (2.0, 0.0)
        allowed = {(a, c), (b, d)}
        test = lambda p, q: (p, q) in allowed                                   # noqa: E731
        assert post_triangular_rewiring([a, b, c, d], test) == [a, c, d]
        assert shortest_subsequence([a, b, c, d], test) == [a, b, d]

    def test_window_limits_the_jumps(self):
        pts = [(float(i), float(i % 2)) for i in range(10)]      # a zigzag
        assert shortest_subsequence(pts, lambda a, b: True, window=None) == [pts[0], pts[-1]]
        three = shortest_subsequence(pts, lambda a, b: True, window=3)
        assert three[0] == pts[0] and three[-1] == pts[-1]
        assert all(pts.index(q) - pts.index(p) <= 3 for p, q in zip(three[:-1], three[1:]))
        assert polyline_length(three) < polyline_length(pts[::3]) # along y = 0 where it can

    def test_collinear_points_are_a_tie_and_stay(self):
        pts = [(float(i), 0.0) for i in range(5)]
        assert shortest_subsequence(pts, lambda a, b: True, window=None) == pts

    def test_bad_connect_many_is_reported(self):
        with pytest.raises(ValueError, match="returned 1 results"):
            shortest_subsequence([(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (3.0, 3.0)], lambda a, b: True,
                                 connect_many=lambda points, pairs: [True])

    @pytest.mark.parametrize("window", [1, 0, 2.5, True])
    def test_bad_window(self, window):
        with pytest.raises(ParameterError, match="window"):
            shortest_subsequence([(0.0, 0.0)], lambda a, b: True, window=window)


class TestPullHandMade:
    def test_short_paths_are_returned_unchanged(self):
        free = segment_test(WALL)
        assert pull_vertices([], free) == []
        assert pull_vertices([(20.0, 10.0)], free) == [(20.0, 10.0)]
        assert pull_vertices([(20.0, 10.0), (20.0, 90.0)], free) == [(20.0, 10.0), (20.0, 90.0)]

    def test_three_states(self):
        free = segment_test(WALL)
        assert pull_vertices([(20.0, 90.0), (50.0, 99.0), (80.0, 90.0)], free) == [(20.0, 90.0), (80.0, 90.0)]
        start, top, goal = (20.0, 10.0), (50.0, 99.0), (80.0, 10.0)
        path = pull_vertices([start, top, goal], free)
        assert WALL.path_free(path) and path[0] is start and path[-1] is goal
        assert polyline_length(path) < WALL_OPTIMUM * 1.002

    def test_the_wall_is_rounded_at_its_corners(self):
        path = pull(WALL, OVER_THE_WALL, tolerance=0.0)
        assert WALL.path_free(path)
        assert polyline_length(path) == pytest.approx(WALL_OPTIMUM, rel=2e-3)
        bends = np.asarray(path[1:-1])
        # every bend is near one of the two top corners
        gaps = np.minimum(np.hypot(*(bends - (45, 80)).T), np.hypot(*(bends - (55, 80)).T))
        assert gaps.max() < 1.0

    def test_finer_resolution_gets_closer(self):
        coarse = pull(WALL, OVER_THE_WALL, tolerance=0.0, resolution=2.0)
        fine = pull(WALL, OVER_THE_WALL, tolerance=0.0, resolution=0.001)
        assert polyline_length(fine) - WALL_OPTIMUM < polyline_length(coarse) - WALL_OPTIMUM
        assert polyline_length(fine) == pytest.approx(WALL_OPTIMUM, rel=1e-4)

    def test_a_shortcut_past_an_obstacle_is_found(self):
        # the path goes round a pillar the long way; the straight line past its other side is free
        world = PolygonMap(100, 100, [rect(40, 40, 60, 60)], (10, 50), (90, 50))
        around = [(10.0, 50.0), (20.0, 45.0), (40.0, 30.0), (50.0, 10.0), (70.0, 20.0), (75.0, 40.0),
                  (70.0, 65.0), (90.0, 50.0)]
        assert world.path_free(around)
        path = pull(world, around)
        assert world.path_free(path)
        assert polyline_length(path) < polyline_length(around) - 20

    @pytest.mark.parametrize("options, message", [
        ({"window": 1}, "window"), ({"max_pairs": 0}, "max_pairs"), ({"resolution": 0.0}, "resolution"),
        ({"fraction": 1.5}, "fraction"), ({"tolerance": -0.1}, "tolerance"), ({"tolerance": 1.0}, "tolerance"),
        ({"max_sweeps": 0}, "max_sweeps"),
    ])
    def test_bad_options_raise_parameter_error(self, options, message):
        with pytest.raises(ParameterError, match=message):
            pull_vertices(OVER_THE_WALL, segment_test(WALL), **options)


# A second call on a result may still gain a little: the passes stop once one gains less than the
# tolerance, and the gains of later passes do not always shrink. It never gains more than this share.
SECOND_CALL_GAIN = 0.01


def _check_result(world, points, result):
    assert world.path_free(result)
    assert polyline_length(result) <= polyline_length(points) * (1 + 1e-12) + 1e-9
    assert result[0] == points[0] and result[-1] == points[-1]


@settings(max_examples=60)
@given(worlds_with_paths())
def test_midpoint_methods_on_generated_worlds(case):
    world, points = case
    free = segment_test(world)
    for method in MIDPOINT_METHODS:
        result = method(points, free)
        _check_result(world, points, result)
        again = method(result, free)
        _check_result(world, result, again)
        assert polyline_length(result) - polyline_length(again) <= SECOND_CALL_GAIN * polyline_length(result)


@settings(max_examples=60)
@given(worlds_with_paths())
def test_pull_vertices_on_generated_worlds(case):
    world, points = case
    result = pull(world, points)
    _check_result(world, points, result)
    again = pull(world, result)
    _check_result(world, result, again)
    assert polyline_length(result) - polyline_length(again) <= SECOND_CALL_GAIN * polyline_length(result)


@settings(max_examples=60)
@given(worlds_with_paths())
def test_pull_vertices_with_dense_jumps_on_generated_worlds(case):
    # a small window and few pieces make the dense-jump step run (and look for jumps) on short paths
    world, points = case
    for options in ({"window": 2, "dense_points": 16, "dense_pairs": 20}, {"window": 2, "dense_points": 2},
                    {"window": 2, "dense_points": None}):
        _check_result(world, points, pull(world, points, **options))


# A pebble in the middle and a path over it, far above: the input's own shortcuts (steps 1-2 with
# span 2) are not asked, only the dense jumps between points cut along its legs.
PEBBLE = PolygonMap(100, 100, [rect(48, 48, 52, 52)], (10, 50), (90, 50), name="pebble")
OVER_THE_PEBBLE = [(10.0, 50.0), (20.0, 80.0), (35.0, 95.0), (50.0, 97.0), (65.0, 95.0), (80.0, 80.0),
                   (90.0, 50.0)]


def pebble_geometry(stats=None):
    return Geometry(segment_test(PEBBLE), linear_interpolate, math.dist, None, linear_interpolate_many,
                     euclidean_distance_many, stats if stats is not None else Stats())


def test_dense_jumps_cut_the_legs_and_jump_between_the_cuts():
    points = list(OVER_THE_PEBBLE)
    stats = Stats()
    result = dense_jumps(points, pebble_geometry(stats), polyline_length(points), 32, 400, 2)
    assert result is not None
    assert result[0] is points[0] and result[-1] is points[-1]
    assert PEBBLE.path_free(result)
    assert polyline_length(result) < polyline_length(points) - 50.0
    assert any(p not in points for p in result)            # the jumps end between the input's points
    assert 0 < stats.checks <= 400 + len(result)            # the jumps, then the pieces of input legs


def test_dense_jumps_keep_to_the_bound_and_the_limits():
    points = list(OVER_THE_PEBBLE)
    straight = math.dist(points[0], points[-1])
    stats = Stats()
    # nothing can beat the straight line: no jump is hopeful, none is tested
    assert dense_jumps(points, pebble_geometry(stats), straight, 32, 400, 2) is None
    assert stats.checks == 0
    # jumps must pass more input points than there are
    assert dense_jumps(points, pebble_geometry(), polyline_length(points), 32, 400, len(points)) is None
    # at most dense_pairs tests
    stats = Stats()
    dense_jumps(points, pebble_geometry(stats), polyline_length(points), 32, 3, 2)
    assert stats.checks <= 3 + len(points) + 6
    # a path with many points where a shorter path could pass: the step is skipped
    many = [(10.0 + 80.0 * k / 40, 50.0 + 30.0 * math.sin(math.pi * k / 40)) for k in range(41)]
    stats = Stats()
    assert dense_jumps(many, pebble_geometry(stats), polyline_length(many), 32, 400, 2) is None
    assert stats.checks == 0


def test_pull_vertices_takes_the_dense_jump():
    points = list(OVER_THE_PEBBLE)
    with_jumps = pull(PEBBLE, points, window=2)
    _check_result(PEBBLE, points, with_jumps)
    # the taut string over the pebble: (10, 50) -> (48, 52) -> (52, 52) -> (90, 50)
    assert polyline_length(with_jumps) <= (2 * math.hypot(38, 2) + 4) * 1.01


@settings(max_examples=60)
@given(worlds_with_paths())
def test_shortest_subsequence_on_generated_worlds(case):
    world, points = case
    free = segment_test(world)
    eager = shortest_subsequence(points, free, window=None)
    lazy_stats = Stats()
    lazy = shortest_subsequence(points, free, window=None, lazy=True, stats=lazy_stats)
    assert eager == lazy                                     # same choices, however tested
    _check_result(world, points, eager)
    assert polyline_length(eager) <= polyline_length(post_triangular_rewiring(points, free)) + 1e-9
    assert lazy_stats.checks <= max(0, (len(points) - 1) * (len(points) - 2) // 2)


@settings(max_examples=40)
@given(worlds_with_paths())
def test_vectorized_and_scalar_callables_agree(case):
    # GEOS in batches or one segment at a time, numpy or Python interpolation: the same answers,
    # hence the same path (lengths come from the scalar distance in both, so ties break alike)
    world, points = case
    free = segment_test(world)
    same_lengths = distance_each(math.dist)
    vectorized = pull(world, points, distance_many=same_lengths)
    scalar = pull_vertices(points, free, distance_many=same_lengths)
    assert vectorized == scalar
    assert pull_vertices(points, free, lazy=True, distance_many=same_lengths) == scalar


def test_generated_worlds_leave_every_method_more_than_two_points():
    # The properties above are only worth something if their results are not the straight segment.
    from worlds import NONTRIVIAL_SHARE, SHARE_SAMPLE, sample

    cases = sample(worlds_with_paths(), SHARE_SAMPLE)
    methods = {"midpoint": lambda w, p: midpoint_interpolation(p, segment_test(w)),
               "bidirectional": lambda w, p: bidirectional_interpolation(p, segment_test(w)),
               "pull": pull,
               "subsequence": lambda w, p: shortest_subsequence(p, segment_test(w), window=None)}
    for name, method in methods.items():
        nontrivial = sum(len(method(world, points)) > 2 for world, points in cases)
        assert nontrivial >= NONTRIVIAL_SHARE * len(cases), f"{name}: {nontrivial}/{len(cases)} keep > 2 points"


# -- OMPL ----------------------------------------------------------------------------------------


MAZE = PolygonMap(200, 200, [rect(40, 0, 50, 160), rect(90, 40, 100, 200), rect(140, 0, 150, 160)],
                  (10, 10), (190, 190), step=15, name="maze")


def test_registered():
    assert POST_PROCESSORS["MidpointInterpolation"] is MidpointInterpolation
    assert POST_PROCESSORS["BidirectionalInterpolation"] is BidirectionalInterpolation
    assert POST_PROCESSORS["VertexPulling"] is VertexPulling


def _check_processed(world, before, path):
    after = path_to_array(path)
    assert world.path_free(after)
    assert polyline_length(after) <= polyline_length(before) * (1 + 1e-12) + 1e-9
    assert tuple(after[0]) == tuple(before[0]) and tuple(after[-1]) == tuple(before[-1])
    return after


@settings(max_examples=15)
@given(worlds_with_paths(), st.integers(0, 1000))
def test_through_ompl_on_generated_worlds(case, seed):
    world, points = case
    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    seed_ompl(seed)
    planner = og.RRT(si)
    planner.setRange(10.0)
    ss.setPlanner(planner)
    ss.solve(0.2)
    inputs = [np.array(points, dtype=float)]
    if ss.haveExactSolutionPath():
        inputs.append(path_to_array(ss.getSolutionPath()))
    for before in inputs:
        for cls in PROCESSORS:
            path = path_from_array(si, before)
            changed = cls(si).shorten(path)
            after = _check_processed(world, before, path)
            assert changed == (after.shape != before.shape or not np.array_equal(after, before))


@pytest.mark.parametrize("cls", PROCESSORS)
@pytest.mark.parametrize("seed", [0, 1])
def test_rrt_paths_on_a_polygon_map(cls, seed):
    ss = rrt_path(MAZE, seed)
    si = ss.getSpaceInformation()
    path = ss.getSolutionPath()
    before = path_to_array(path)
    processor = cls(si)
    assert processor.shorten(path) is True
    after = path_to_array(path)
    assert MAZE.path_free(after)
    assert polyline_length(after) < polyline_length(before)
    assert tuple(after[0]) == tuple(before[0]) and tuple(after[-1]) == tuple(before[-1])
    assert processor.last_stats.checks > 0
    again = og.PathGeometric(path)
    cls(si).shorten(again)
    assert polyline_length(path_to_array(again)) <= polyline_length(after) * (1 + 1e-12)


# Through the maze, at least 5 from every wall.
MAZE_ROUTE = [(10.0, 10.0), (20.0, 170.0), (70.0, 175.0), (70.0, 30.0), (95.0, 20.0), (120.0, 30.0),
              (120.0, 175.0), (170.0, 175.0), (190.0, 190.0)]


@pytest.mark.parametrize("cls", PROCESSORS)
def test_clearance_is_kept(cls):
    eps = 3.0
    xy = np.array(MAZE_ROUTE)
    assert MAZE.segments_free(xy[:-1], xy[1:], eps).all()
    si = MAZE.simple_setup().getSpaceInformation()
    path = path_from_array(si, xy)
    assert cls(si, clearance=eps).shorten(path) is True
    after = path_to_array(path)
    assert MAZE.segments_free(after[:-1], after[1:], eps).all()
    assert not MAZE.segments_free(after[:-1], after[1:], eps + 0.5).all()   # it did pull in to the walls


@pytest.mark.parametrize("cls", PROCESSORS)
def test_a_two_state_path_is_left_alone(cls):
    ss = MAZE.simple_setup()
    si = ss.getSpaceInformation()
    path = path_from_array(si, [(10.0, 10.0), (30.0, 10.0)])
    assert cls(si).shorten(path) is False
    assert path.getStateCount() == 2


@pytest.mark.parametrize("cls, options", [
    (MidpointInterpolation, {"resolution": 0.0}), (BidirectionalInterpolation, {"max_passes": 0}),
    (VertexPulling, {"window": 1}), (VertexPulling, {"tolerance": 2.0}), (VertexPulling, {"max_sweeps": -1}),
    (VertexPulling, {"dense_points": 1}), (VertexPulling, {"dense_pairs": 0}), (VertexPulling, {"dense_pairs": None}),
])
def test_bad_options_are_refused_at_construction(cls, options):
    with pytest.raises(ParameterError):
        cls(MAZE.simple_setup().getSpaceInformation(), **options)


# A ball of radius 3 at the centre of a 10-unit cube: no PolygonMap behind the space.
def ball_free(state):
    return sum((state[i] - 5.0) ** 2 for i in range(3)) > 9.0


def r3_setup():
    return bounded_si(ob.RealVectorStateSpace(3), 3, 10.0, ball_free, resolution=0.005)


def states_of(si, rows):
    return path_from_array(si, rows)


def check_through_si(si, before, path):
    states = path.getStates()
    assert all(si.isValid(s) for s in states)
    assert all(si.checkMotion(a, b) for a, b in zip(states[:-1], states[1:]))
    length = sum(si.distance(a, b) for a, b in zip(states[:-1], states[1:]))
    assert length <= before * (1 + 1e-12)
    return length


@pytest.mark.parametrize("cls", PROCESSORS)
def test_a_non_polygon_space_works_through_si(cls):
    si = r3_setup()
    # round the ball over its top, far from it: there is room to pull the path in
    rows = [(1.0, 5.0, 5.0), (2.0, 5.0, 9.5), (5.0, 5.0, 9.9), (8.0, 5.0, 9.5), (9.0, 5.0, 5.0)]
    path = states_of(si, rows)
    before = path.length()
    processor = cls(si)
    with pytest.raises(StateSpaceError):
        cls(si, clearance=1.0)
    assert processor.shorten(path) is True
    after = check_through_si(si, before, path)
    # the shortest way over the ball: tangents from the end points plus the arc between them
    d = 4.0
    tangent = math.sqrt(d * d - 9.0)
    arc = 3.0 * (math.pi - 2 * math.acos(3.0 / d))
    assert after < before - 1.0
    assert after < (2 * tangent + arc) * 1.03
    states = path.getStates()
    assert [states[0][i] for i in range(3)] == list(rows[0])
    assert [states[-1][i] for i in range(3)] == list(rows[-1])


def test_dense_jumps_through_si():
    # window 2 makes the dense-jump step look for jumps on this short path, through si alone
    si = r3_setup()
    rows = [(1.0, 5.0, 5.0), (2.0, 5.0, 9.5), (5.0, 5.0, 9.9), (8.0, 5.0, 9.5), (9.0, 5.0, 5.0)]
    path = states_of(si, rows)
    before = path.length()
    assert VertexPulling(si, window=2, dense_points=16, dense_pairs=50).shorten(path) is True
    check_through_si(si, before, path)
    states = path.getStates()
    assert [states[0][i] for i in range(3)] == list(rows[0])
    assert [states[-1][i] for i in range(3)] == list(rows[-1])


def test_se2_space_through_si():
    si = bounded_si(ob.SE2StateSpace(), 2, 10.0, lambda s: not (4.0 < s.getX() < 6.0 and s.getY() < 7.0),
                    resolution=0.002)
    path = og.PathGeometric(si)
    for x, y, yaw in [(1.0, 1.0, 0.0), (2.0, 8.0, 0.5), (5.0, 9.5, 1.0), (8.0, 8.0, 1.5), (9.0, 1.0, 2.0)]:
        state = si.allocState()
        state.setX(x)
        state.setY(y)
        state.setYaw(yaw)
        path.append(state)
    before = path.length()
    assert VertexPulling(si).shorten(path) is True
    check_through_si(si, before, path)
    assert path.length() < before
    first, last = path.getState(0), path.getState(path.getStateCount() - 1)
    assert (first.getX(), first.getY(), first.getYaw()) == (1.0, 1.0, 0.0)
    assert (last.getX(), last.getY(), last.getYaw()) == (9.0, 1.0, 2.0)


def test_default_tolerances_are_relative_shares():
    assert 0.0 < DEFAULT_MIDPOINT_TOLERANCE < DEFAULT_TOLERANCE < SECOND_CALL_GAIN


# -- bidirectional is not forward-only (issue 12) ------------------------------------------------------
#
# Six points on an arc, pebbles (1 x 1 squares) on the chords that must be blocked: besides the path's
# own legs, the only free chords are 0-3, 1-3, 1-5 and 3-5. A resolution above every leg's length turns
# off the interpolation points, so each pass is a PTR pass (delete the parent when child sees ancestor,
# else move on), and tolerance 0 stops only when nothing changes. By hand:
#   forward pass on 0 1 2 3 4 5: 0-2 blocked, move on; 1-3 free, drop 2; 1-4 blocked, move on;
#     3-5 free, drop 4                                                          -> 0 1 3 5
#   forward only, pass 2: 0-3 free, drop 1; 0-5 blocked                        -> 0 3 5
#     pass 3: 0-5 blocked, no change: stop                                      => 0 3 5
#   bidirectional, pass 2 runs backward on 5 3 1 0: 5-1 free, drop 3; 5-0 blocked -> 0 1 5
#     then a forward and a backward pass see only 0-5, blocked: stop              => 0 1 5
ARC = [(12.4, 36.3), (23.2, 20.3), (40.3, 11.2), (59.7, 11.2), (76.8, 20.3), (87.6, 36.3)]
ARC_FREE_CHORDS = {(0, 3), (1, 3), (1, 5), (3, 5)}
PEBBLES = PolygonMap(100, 100, [rect(x - 0.5, y - 0.5, x + 0.5, y + 0.5) for x, y in
                                [(26.4, 23.8), (44.6, 28.3), (50.0, 36.3), (50.0, 20.3), (58.5, 15.8), (63.9, 23.8)]],
                     ARC[0], ARC[-1], name="pebbles on an arc")
NO_INTERPOLATION = {"resolution": 1e6, "tolerance": 0.0}


def test_the_arc_has_the_visibility_the_derivation_assumes():
    for i in range(len(ARC)):
        for j in range(i + 1, len(ARC)):
            assert PEBBLES.segment_free(ARC[i], ARC[j]) == (j == i + 1 or (i, j) in ARC_FREE_CHORDS), (i, j)


def test_bidirectional_passes_differ_from_forward_passes_as_derived():
    free = segment_test(PEBBLES)
    forward_stats, both_stats = Stats(), Stats()
    forward = midpoint_interpolation(ARC, free, stats=forward_stats, **NO_INTERPOLATION)
    both = bidirectional_interpolation(ARC, free, stats=both_stats, **NO_INTERPOLATION)
    assert forward == [ARC[0], ARC[3], ARC[5]]
    assert both == [ARC[0], ARC[1], ARC[5]]
    assert (forward_stats.passes, both_stats.passes) == (3, 4)
    assert forward_stats.inserted == both_stats.inserted == 0


@pytest.mark.parametrize("cls, expected", [(MidpointInterpolation, [0, 3, 5]), (BidirectionalInterpolation, [0, 1, 5])])
def test_the_ompl_classes_run_the_passes_as_derived(cls, expected):
    si = PEBBLES.simple_setup().getSpaceInformation()
    path = path_from_array(si, ARC)
    assert cls(si, **NO_INTERPOLATION).shorten(path) is True
    assert path_to_array(path).tolist() == [list(ARC[i]) for i in expected]
