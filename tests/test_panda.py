"""ptr_ompl.robots.panda: the Panda scene's space, checker, query and bad input, against pybullet read independently."""

import math

import numpy as np
import pybullet
import pybullet_data
import pytest

from ompl import base as ob

import ptr_ompl
from ptr_ompl.robots import RobotScene
from ptr_ompl.robots.panda import HOME, QUERIES, PandaScene

PANDA = f"{pybullet_data.getDataPath()}/franka_panda/panda.urdf"


@pytest.fixture(scope="module")
def scene():
    with PandaScene() as built:
        yield built


def urdf_limits():
    """The first 7 joints' limits, read from the URDF by a pybullet connection of the test's own."""
    client = pybullet.connect(pybullet.DIRECT)
    try:
        robot = pybullet.loadURDF(PANDA, useFixedBase=True, physicsClientId=client)
        return [pybullet.getJointInfo(robot, j, physicsClientId=client)[8:10] for j in range(7)]
    finally:
        pybullet.disconnect(client)


def with_joint(index, value):
    q = list(HOME)
    q[index] = value
    return q


def test_the_scene_offers_the_robot_scene_interface(scene):
    assert isinstance(scene, RobotScene)
    assert (scene.kind, scene.units, scene.planner_range) == ("panda", "rad", None)


def test_the_space_is_r7_bounded_by_the_urdf_joint_limits(scene):
    space = scene.make_space()
    assert isinstance(space, ob.RealVectorStateSpace) and space.getDimension() == 7
    bounds = space.getBounds()
    assert [(bounds.low[i], bounds.high[i]) for i in range(7)] == [tuple(lim) for lim in urdf_limits()]
    assert scene.make_space() is not space           # a new space each call


def test_the_ready_pose_is_free(scene):
    assert scene.is_valid(HOME) and scene.collisions(HOME) == []


def test_leaning_into_the_shelf_collides_with_it(scene):
    q = with_joint(1, 0.0)
    assert not scene.is_valid(q)
    assert any("penetrates shelf" in hit for hit in scene.collisions(q))


def test_folding_the_wrist_onto_the_forearm_is_a_self_collision(scene):
    q = with_joint(5, urdf_limits()[5][0])     # joint 6 at its lower limit: link 5 meets link 7
    hits = scene.collisions(q)
    assert hits and all("penetrates its link" in hit for hit in hits)
    assert not scene.is_valid(q)


def test_the_state_test_reads_an_ompl_state(scene):
    si = ob.SpaceInformation(scene.make_space())
    test = scene.make_state_test()
    state = si.allocState()
    for q in (HOME, with_joint(1, 0.0), with_joint(5, -0.0873)):
        for i, v in enumerate(q):
            state[i] = v
        assert test(state) == scene.is_valid(q)


def test_start_and_goal_put_the_hand_at_the_query_and_are_free(scene):
    start, goal = scene.start_goal()
    for q, target in zip((start, goal), QUERIES["shelf"]):
        assert len(q) == 7 and scene.is_valid(q)
        assert all(lo <= v <= hi for v, (lo, hi) in zip(q, urdf_limits()))
        assert np.linalg.norm(scene.ee_xyz([q])[0] - np.array(target)) < 0.005


def test_the_straight_joint_motion_between_start_and_goal_collides(scene):
    start, goal = (np.array(q) for q in scene.start_goal())
    assert not all(scene.is_valid(start + t * (goal - start)) for t in np.linspace(0.0, 1.0, 101))


def test_the_other_query_solves_too():
    with PandaScene(query="shelf_top") as other:
        start, goal = other.start_goal()
        assert other.is_valid(start) and other.is_valid(goal)
        assert other.ee_xyz([goal])[0][2] == pytest.approx(QUERIES["shelf_top"][1][2], abs=0.005)


def test_tip_xy_is_the_hands_x_and_y(scene):
    rows = np.array([HOME, scene.start_goal()[0]])
    xyz = scene.ee_xyz(rows)
    assert xyz.shape == (2, 3) and scene.tip_xy(rows).tolist() == xyz[:, :2].tolist()
    assert xyz[1] == pytest.approx(QUERIES["shelf"][0], abs=0.005)


def test_seconds_per_check_is_a_positive_time(scene):
    assert 0.0 < scene.seconds_per_check(20) < 1.0


def test_a_missing_urdf_is_named(tmp_path):
    missing = tmp_path / "nowhere.urdf"
    with pytest.raises(ptr_ompl.errors.RobotError, match="nowhere.urdf': no such file"):
        PandaScene(missing)


@pytest.mark.parametrize("text, message", [
    ("not xml at all", "arm.urdf' is not readable XML"),
    ("<world/>", "root element is <world>, not <robot>"),
    ('<robot name="stick"><link name="a"/></robot>', "has 0 movable joints; the scene plans 7"),
], ids=["not-xml", "not-a-robot", "no-joints"])
def test_a_file_that_is_not_a_7_joint_urdf_is_named(tmp_path, text, message):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(text, encoding="utf-8")
    with pytest.raises(ptr_ompl.errors.RobotError, match=message):
        PandaScene(urdf)


def test_a_start_in_collision_is_named():
    with pytest.raises(ptr_ompl.errors.RobotError, match=r"start configuration \(0, 0, 0, -2\.356.* is in collision: link .* penetrates shelf"):
        PandaScene(start=with_joint(1, 0.0))


def test_a_goal_outside_the_joint_limits_is_named():
    with pytest.raises(ptr_ompl.errors.RobotError, match=r"goal configuration \(0, -0\.785, 0, 1, .* lies outside the joint limits"):
        PandaScene(goal=with_joint(3, 1.0))
    with pytest.raises(ptr_ompl.errors.RobotError, match="must be 7 finite joint values"):
        PandaScene(goal=(0.0, math.nan, 0, 0, 0, 0, 0))


def test_an_unknown_query_is_named():
    with pytest.raises(ptr_ompl.errors.RobotError, match="query 'kitchen' is not one of"):
        PandaScene(query="kitchen")


def test_given_start_and_goal_replace_the_query():
    q = with_joint(0, 0.5)
    with PandaScene(start=HOME, goal=q) as given:
        assert given.start_goal() == (tuple(HOME), tuple(q))


def test_close_twice_is_harmless():
    scene = PandaScene()
    scene.close()
    scene.close()
    with pytest.raises(ptr_ompl.errors.RobotError, match="the Panda scene is closed"):
        scene.is_valid(HOME)


def test_the_divider_query_crosses_only_the_divider():
    # issue 23's long tail on the arm: upper right to upper left compartment, same height, same depth
    start_xyz, goal_xyz = QUERIES["divider"]
    assert start_xyz[0] == goal_xyz[0] and start_xyz[2] == goal_xyz[2] and start_xyz[1] < 0 < goal_xyz[1]
    with PandaScene(query="divider") as other:
        assert other.kind == "panda query=divider"
        start, goal = (np.array(q) for q in other.start_goal())
        assert other.is_valid(start) and other.is_valid(goal)
        for q, target in zip((start, goal), (start_xyz, goal_xyz)):
            assert np.linalg.norm(other.ee_xyz([q])[0] - np.array(target)) < 0.005
        line = [start + t * (goal - start) for t in np.linspace(0.0, 1.0, 101)]
        blocked = [q for q in line if not other.is_valid(q)]
        assert blocked, "the straight joint-space motion between the compartments is free"
        # where it collides, the hand is at the divider (y = 0), in the shelf, not at a board or the table
        hands = other.ee_xyz(blocked)
        assert np.abs(hands[:, 1]).max() < 0.1 and all(
            all("penetrates shelf" in hit for hit in other.collisions(q)) for q in blocked)


@pytest.mark.parametrize("args, message", [
    (["query=nowhere"], "query 'nowhere' is not one of"),
    (["query="], "give query=NAME once, with a NAME"),
    (["query=shelf", "query=divider"], "give query=NAME once"),
    (["colour=red"], "unknown option 'colour'"),
    (["a.urdf", "b.urdf"], "at most one URDF file"),
])
def test_the_command_lines_query_option_refuses_bad_words(args, message):
    from ptr_ompl.robots import make_robot

    with pytest.raises(ptr_ompl.PtrOmplError, match=message):
        make_robot(None, ["panda", *args])


def test_the_command_line_names_the_query_and_the_default_goes_unnamed():
    from ptr_ompl.robots import make_robot

    with make_robot(None, ["panda", "query=divider"]) as named, make_robot(None, ["panda", f"{PANDA}"]) as plain:
        assert (named.kind, named.query, plain.kind, plain.query) == ("panda query=divider", "divider", "panda", "shelf")
