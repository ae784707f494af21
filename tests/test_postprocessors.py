"""PostTriangularRewiring on og.PathGeometric: polygon maps, any space through si, and bad paths."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl
from ptr_ompl import PathError, PolygonMap, PostTriangularRewiring, StateSpaceError
from ptr_ompl.algorithms import post_triangular_rewiring
from ptr_ompl.adapters import path_from_array, path_to_array
from worlds import bounded_si, polyline_length, worlds_with_paths

ou.setLogLevel(ou.LogLevel.LOG_WARN)

SQUARE = [(40, 40), (60, 40), (60, 60), (40, 60)]


def square_world():
    return PolygonMap(100, 100, [SQUARE], (10, 10), (90, 90), name="square")


def test_registered_under_PTR():
    assert ptr_ompl.POST_PROCESSORS["PTR"] is PostTriangularRewiring


def test_rewires_in_place_and_reports_change():
    world = square_world()
    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    path = path_from_array(si, [(10, 10), (20, 15), (30, 30), (35, 70), (90, 90)])
    ptr = PostTriangularRewiring(si)
    assert ptr.shorten(path) is True
    # pass 1 deletes (20, 15) and (30, 30) (focus stays at the start), then 10,10 -> 90,90 is blocked
    assert path_to_array(path).tolist() == [[10, 10], [35, 70], [90, 90]]
    assert ptr.last_stats.passes == 2
    assert ptr.last_stats.removed == 5 - path.getStateCount()
    assert ptr.shorten(path) is False          # a fixpoint
    assert ptr.last_stats.removed == 0


def test_two_state_path_is_left_alone():
    world = square_world()
    si = world.simple_setup().getSpaceInformation()
    path = path_from_array(si, [(10, 10), (10, 90)])
    assert PostTriangularRewiring(si).shorten(path) is False
    assert path_to_array(path).tolist() == [[10, 10], [10, 90]]


@pytest.mark.parametrize("points", [[], [(10, 10)]])
def test_empty_or_one_state_path_is_refused(points):
    si = square_world().simple_setup().getSpaceInformation()
    path = path_from_array(si, points)
    with pytest.raises(PathError, match=f"has {len(points)} state"):
        PostTriangularRewiring(si).shorten(path)


def test_colliding_input_is_refused_not_hidden():
    si = square_world().simple_setup().getSpaceInformation()
    path = path_from_array(si, [(10, 10), (30, 50), (70, 50), (90, 90)])   # segment 1 crosses the square
    with pytest.raises(PathError, match="segment 1 of the input path"):
        PostTriangularRewiring(si).shorten(path)
    assert path.getStateCount() == 4


def test_nan_state_is_refused():
    si = square_world().simple_setup().getSpaceInformation()
    path = path_from_array(si, [(10, 10), (math.nan, 20), (90, 90)])
    with pytest.raises(PathError, match="state 1 .*NaN"):
        PostTriangularRewiring(si).shorten(path)


def test_path_from_another_space_is_refused():
    si = square_world().simple_setup().getSpaceInformation()
    other = bounded_si(ob.SE2StateSpace(), 2, 100.0)
    path = og.PathGeometric(other)
    state = other.allocState()
    for x in (10, 20, 30):
        state.setX(x)
        state.setY(x)
        state.setYaw(0.0)
        path.append(state)
    with pytest.raises(PathError, match="same SpaceInformation"):
        PostTriangularRewiring(si).shorten(path)


def test_clearance_is_refused_without_a_polygon_map():
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0, 1)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: True)
    si.setup()
    with pytest.raises(StateSpaceError, match="clearance"):
        PostTriangularRewiring(si, clearance=0.1)


def test_clearance_is_kept_by_new_segments():
    world = square_world()
    si = world.simple_setup().getSpaceInformation()
    pts = [(10, 50), (20, 62), (30, 66), (40, 67), (50, 67), (60, 66), (70, 62), (80, 50)]
    tight = path_from_array(si, pts)
    PostTriangularRewiring(si).shorten(tight)
    loose = path_from_array(si, pts)
    ptr = PostTriangularRewiring(si, clearance=6.0)
    ptr.shorten(loose)
    xy = path_to_array(loose)
    new = [(a, b) for a, b in zip(xy[:-1], xy[1:])
           if not any(np.allclose(a, p) and np.allclose(b, q) for p, q in zip(pts[:-1], pts[1:]))]
    assert new and all(world.segment_free(a, b, clearance=6.0) for a, b in new)
    assert loose.length() >= tight.length()


@settings(max_examples=40, deadline=None)
@given(worlds_with_paths())
def test_properties_on_generated_worlds(case):
    world, points = case
    si = world.simple_setup().getSpaceInformation()
    path = path_from_array(si, points)
    before = path.length()
    ptr = PostTriangularRewiring(si)
    changed = ptr.shorten(path)
    xy = path_to_array(path)
    assert world.path_free(xy)                                    # valid under the exact check
    assert path.length() <= before + 1e-9                          # never longer
    assert tuple(xy[0]) == tuple(points[0]) and tuple(xy[-1]) == tuple(points[-1])   # endpoints exact
    rows = [tuple(p) for p in points]
    positions = [rows.index(tuple(p)) for p in xy]
    assert positions == sorted(positions)                           # a subsequence of the input
    assert not any(world.segment_free(xy[i], xy[i + 2]) for i in range(len(xy) - 2))  # fixpoint
    assert changed == (len(xy) < len(points))
    assert ptr.shorten(path) is False                                # a second call changes nothing
    # the vectorized polygon path gives exactly the pure algorithm's answer
    assert [tuple(p) for p in post_triangular_rewiring(rows, world.segment_free)] == [tuple(p) for p in xy]
    assert polyline_length(xy) == pytest.approx(path.length())


def test_generated_worlds_leave_ptr_more_than_two_points():
    # The property above is only worth something if its results are not the straight segment.
    from worlds import NONTRIVIAL_SHARE, SHARE_SAMPLE, sample

    kept = []
    for world, points in sample(worlds_with_paths(), SHARE_SAMPLE):
        si = world.simple_setup().getSpaceInformation()
        path = path_from_array(si, points)
        PostTriangularRewiring(si).shorten(path)
        kept.append(path.getStateCount())
    nontrivial = sum(k > 2 for k in kept)
    assert nontrivial >= NONTRIVIAL_SHARE * len(kept), f"{nontrivial}/{len(kept)} results keep > 2 points"


def box_world_3d():
    """R^3 with one box obstacle, a Python validity callback and OMPL's discrete motion validator."""
    space = ob.RealVectorStateSpace(3)
    space.setBounds(0, 10)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: not (4 <= s[0] <= 6 and 4 <= s[1] <= 6 and 0 <= s[2] <= 10))
    si.setStateValidityCheckingResolution(0.001)
    si.setup()
    return si


def test_any_space_through_checkMotion():
    si = box_world_3d()
    path = og.PathGeometric(si)
    state = si.allocState()
    for x, y, z in [(1, 1, 1), (2, 2, 2), (3, 3, 5), (3, 7, 5), (5, 8, 5), (9, 9, 9)]:
        state[0], state[1], state[2] = x, y, z
        path.append(state)
    before = path.length()
    ptr = PostTriangularRewiring(si)
    assert ptr.shorten(path) is True
    assert path.length() < before and path.check()
    coords = [(s[0], s[1], s[2]) for s in path.getStates()]
    assert coords[0] == (1, 1, 1) and coords[-1] == (9, 9, 9)
    # lazy input validation through si: the states, then only the input segments the output keeps
    kept = path.getStateCount() - 1
    assert ptr.last_stats.checks > 0 and ptr.last_stats.input_checks <= kept


def test_rrt_path_on_a_polygon_map():
    ou.RNG.setSeed(3)
    world = PolygonMap(200, 200, [[(50, 0), (70, 0), (70, 150), (50, 150)],
                                  [(120, 50), (140, 50), (140, 200), (120, 200)]], (10, 10), (190, 190))
    ss = world.simple_setup()
    planner = og.RRT(ss.getSpaceInformation())
    planner.setRange(10.0)
    ss.setPlanner(planner)
    assert ss.solve(10.0) and ss.haveExactSolutionPath()
    path = ss.getSolutionPath()
    raw = path_to_array(path)
    before = path.length()
    assert PostTriangularRewiring(ss.getSpaceInformation()).shorten(path)
    xy = path_to_array(path)
    assert path.length() < before and world.path_free(xy)
    assert tuple(xy[0]) == tuple(raw[0]) == (10, 10) and tuple(xy[-1]) == tuple(raw[-1]) == (190, 190)


def test_the_exact_routes_gate_keeps_the_input_where_a_method_errs():
    """CheckingCore.finish_points: a result with a moved end or longer than the input is refused with a
    RuntimeWarning and the input kept; the input itself is 'unchanged'; a shorter one is written back."""
    from ptr_ompl.postprocessors.base import PathPostProcessor

    rows = [(10.0, 10.0), (20.0, 15.0), (30.0, 30.0), (35.0, 70.0), (90.0, 90.0)]

    class Returns(PathPostProcessor):
        name = "Returns"

        def __init__(self, si, result):
            super().__init__(si)
            self.result = result

        def shorten_points(self, core, xy):
            return self.result(xy)

    si = square_world().simple_setup().getSpaceInformation()
    cases = [
        (lambda xy: xy.copy(), False, None),
        (lambda xy: xy[[0, 3, 4]], True, None),
        (lambda xy: np.vstack([xy[:1] + 1.0, xy[3:]]), False, "moved an end"),
        (lambda xy: xy[[0, 3, 4]] + [[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]], False, "moved an end"),   # y only
        (lambda xy: xy[[0, 3]], False, "moved an end"),
        (lambda xy: xy[[0, 3, 4]][:, :1], False, "moved an end"),
        (lambda xy: xy[[0, 2, 1, 2, 3, 4]], False, "longer path"),
    ]
    for result, changed, warning in cases:
        path = path_from_array(si, rows)
        processor = Returns(si, result)
        if warning is None:
            assert processor.shorten(path) is changed
        else:
            with pytest.warns(RuntimeWarning, match=warning):
                assert processor.shorten(path) is False
        expected = [list(r) for r in rows] if not changed else [[10, 10], [35, 70], [90, 90]]
        assert path_to_array(path).tolist() == expected
