"""The planar arm of ``--robot arm N``: kinematics, the exact state test, the query, bad N."""

import math

import numpy as np
import pytest
import shapely
from ompl import base as ob

import ptr_ompl
from ptr_ompl.adapters.spaces import state_reader, state_writer
from ptr_ompl.errors import ParameterError, StateSpaceError
from ptr_ompl.maps import PolygonMap
from ptr_ompl.robots.planar_arm import (
    PLANNER_RANGE,
    PlanarArm,
    self_free,
    joint_positions,
    make_planar_arm,
    wrap_angles,
)

# A 200 x 100 map with a wall x in [90, 110], y in [0, 40]; the arm (5 links of 25) is based at (50, 30).
WALL = PolygonMap(200, 100, [[(90, 0), (110, 0), (110, 40), (90, 40)]], (50, 30), (150, 30), name="wall")
OVER_THE_WALL = [0.6, -0.3, -0.3, -0.3, -0.3]
STRAIGHT = [0.0] * 5                      # through the wall
CROSSED = [0.0, 2.5, 2.5, 2.5, 0.0]       # link 3 crosses link 0, left of the wall
UPWARDS = [math.pi / 2, 0, 0, 0, 0]       # the tip at y = 155: out of the map


def pairwise_crossing(joints):
    """The rule written out pair by pair: two non-adjacent links meet, or a link folds onto the next."""
    def orient(a, b, c):
        return np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    def on(a, b, c):       # c, collinear with a-b, lies on the segment
        return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    p = [tuple(v) for v in np.asarray(joints, dtype=float)]
    n = len(p) - 1
    for i in range(n - 1):             # a fold: the next link's far end on this link
        a, b, c = p[i], p[i + 1], p[i + 2]
        if orient(a, b, c) == 0 and on(a, b, c):
            return True
    for i in range(n):
        for j in range(i + 2, n):
            a, b, c, d = p[i], p[i + 1], p[j], p[j + 1]
            o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
            if o1 * o2 < 0 and o3 * o4 < 0:
                return True
            if (o1 == 0 and on(a, b, c)) or (o2 == 0 and on(a, b, d)) or (o3 == 0 and on(c, d, a)) \
                    or (o4 == 0 and on(c, d, b)):
                return True
    return False


def state_of(space, values):
    si = ob.SpaceInformation(space)
    state = si.allocState()
    state_writer(space)(state, values)
    return si, state


def test_forward_kinematics_of_a_hand_made_arm():
    joints = joint_positions([0.0, math.pi / 2, math.pi / 2], (10.0, 10.0), 5.0)
    assert np.allclose(joints, [[10, 10], [15, 10], [15, 15], [10, 15]], atol=1e-12)
    arm = PlanarArm(WALL, 5)
    assert arm.link_length == pytest.approx(25.0)            # 1.25 x 100 / 5
    tips = arm.tip_xy(np.array([STRAIGHT, UPWARDS]))
    assert np.allclose(tips, [[175, 30], [50, 155]], atol=1e-9)
    assert np.allclose(arm.tip_xy(np.array([math.pi, math.pi / 2, 0, 0, 0])), [[25, -70]], atol=1e-9)


def test_the_state_test_rejects_obstacles_self_crossing_and_leaving_the_map():
    arm = PlanarArm(WALL, 5)
    space = arm.make_space()
    test = arm.make_state_test()
    results = {}
    for label, q in (("free", OVER_THE_WALL), ("wall", STRAIGHT), ("crossed", CROSSED), ("out", UPWARDS)):
        _si, state = state_of(space, q)
        results[label] = test(state)
    assert results == {"free": True, "wall": False, "crossed": False, "out": False}
    # each rejection has its own cause: the crossed arm lies in the free region, the others do not cross
    crossed = arm.joints(np.array(CROSSED))
    assert WALL.finite_polyline_free(crossed) and pairwise_crossing(crossed)
    assert not pairwise_crossing(arm.joints(np.array(STRAIGHT)))
    assert not pairwise_crossing(arm.joints(np.array(UPWARDS)))
    assert WALL.finite_polyline_free(arm.joints(np.array(UPWARDS))[:3])      # link 2 crosses the border


def test_the_state_test_rejects_a_fold_and_the_self_rule_a_tip_on_the_base():
    arm = PlanarArm(WALL, 4)                                  # links of 31.25
    _si, state = state_of(arm.make_space(), [0.3, -math.pi, 0.2, 0.1])    # link 1 folds back onto link 0
    assert not arm.make_state_test()(state)
    # GEOS calls a closed polyline simple: the rule tests the tip on the base apart (exact joints:
    # the forward kinematics of a square rounds its tip a few ulps off the base)
    square = np.array([[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0.5]]], float)
    assert shapely.is_simple(shapely.linestrings(square)).all()
    assert self_free(shapely.linestrings(square), square).tolist() == [False, True]
    assert pairwise_crossing(square[0]) and not pairwise_crossing(square[1])


def test_the_state_test_rejects_an_arm_through_a_pinch_point():
    for pinches, expected in (((), [True, True]), (((60.0, 30.0),), [False, True])):
        world = PolygonMap(200, 100, [], (50, 30), (150, 30), pinches=pinches)
        arm = PlanarArm(world, 5)
        space, test = arm.make_space(), arm.make_state_test()
        answers = []
        for q in (STRAIGHT, [0.5, 0, 0, 0, 0]):               # along y = 30 through (60, 30), or above it
            _si, state = state_of(space, q)
            answers.append(test(state))
        assert answers == expected
        assert arm.valid_rows(np.array([STRAIGHT, [0.5, 0, 0, 0, 0]])).tolist() == expected


def test_the_state_test_agrees_with_the_pairwise_rule_and_the_batch_test():
    # the base in the middle of an open map with one square: arms that hit it, cross themselves, or neither
    world = PolygonMap(400, 400, [[(250, 190), (270, 190), (270, 210), (250, 210)]], (200, 200), (300, 200))
    arm = PlanarArm(world, 7)
    space = arm.make_space()
    test = arm.make_state_test()
    rng = np.random.default_rng(3)
    rows = wrap_angles(rng.uniform(-1.0, 1.0, (400, 7)) * np.linspace(0.1, math.pi, 400)[:, None])
    si = ob.SpaceInformation(space)
    state, write = si.allocState(), state_writer(space)
    exact, causes = [], set()
    for q in rows:
        write(state, q)
        exact.append(test(state))
        p = arm.joints(q)
        # the state test's answer is the map test and the pairwise rule, written out independently
        in_map = bool(world.finite_segments_free(np.stack([p[:-1], p[1:]], axis=1)).all())
        crossing = pairwise_crossing(p)
        assert exact[-1] == (in_map and not crossing)
        causes.add((in_map, crossing))
    assert arm.valid_rows(rows).tolist() == exact
    assert causes == {(True, False), (True, True), (False, False), (False, True)}    # every case occurs


def test_start_and_goal_are_valid_angles_and_the_goal_tip_is_at_the_goal():
    for world, links in ((WALL, 5), (ptr_ompl.load_map("map3"), 7)):
        arm = make_planar_arm(world, [str(links)])
        start, goal = arm.start_goal()
        space = arm.make_space()
        test = arm.make_state_test()
        read = state_reader(space)
        for q in (start, goal):
            assert len(q) == links
            assert all(-math.pi <= v < math.pi for v in q)
            _si, state = state_of(space, q)
            assert test(state)
            assert read(state) == tuple(q)
        assert math.dist(arm.tip_xy(np.array(goal))[0], world.goal) <= 1e-6 * arm.reach
        assert arm.start_goal() == (start, goal)                # found once
        assert arm.kind == f"arm {links}" and arm.units == "rad" and arm.planner_range == PLANNER_RANGE
        assert arm.make_space() is not space


def test_angles_wrap_into_minus_pi_to_pi():
    values = wrap_angles([math.pi, -math.pi, 3 * math.pi, 2 * math.pi - 1e-16, -7.0, 0.0])
    assert ((values >= -math.pi) & (values < math.pi)).all()
    assert values[0] == -math.pi and values[1] == -math.pi


@pytest.mark.parametrize("args", [["0"], ["11"], ["seven"], ["7.5"], ["-3"], [], ["3", "4"]])
def test_a_bad_number_of_links_raises_one_clear_line(args):
    with pytest.raises(ParameterError, match=r"--robot arm") as caught:
        make_planar_arm(WALL, args)
    assert "\n" not in str(caught.value)
    assert "1 to 10" in str(caught.value)


@pytest.mark.parametrize("links", [True, 0, 11, 2.0])
def test_planar_arm_refuses_a_bad_number_of_links(links):
    with pytest.raises(ParameterError, match="number of links"):
        PlanarArm(WALL, links)


def test_a_map_the_arm_cannot_span_raises_naming_the_map():
    # map1's goal lies in a box whose way in is 1444 px away; the arm reaches 224 px
    with pytest.raises(StateSpaceError, match=r"map1\.json: no valid goal .* more than the arm's reach"):
        make_planar_arm(ptr_ompl.load_map("map1"), ["7"])
    # a wall across the whole map: the arm has no valid start or goal at all
    closed = PolygonMap(200, 100, [[(90, 0), (110, 0), (110, 100), (90, 100)]], (50, 30), (150, 30), name="closed")
    with pytest.raises(StateSpaceError, match="closed"):
        make_planar_arm(closed, ["5"])
