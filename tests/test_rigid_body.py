"""The rod-through-a-window scene in SE(3) (ptr_ompl.robots.rigid_body); its study: studies/tests/test_se3_study.py."""

import math

import numpy as np
import pytest
from ompl import base as ob

from ptr_ompl.adapters import state_writer
from ptr_ompl.robots import rigid_body
from ptr_ompl.robots.rigid_body import (
    OBSTACLES,
    ROD_HALF,
    ROOM_HIGH,
    ROOM_LOW,
    RodThroughWindow,
    rod_is_free,
)

S = math.sqrt(0.5)
END_ON = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)           # along x, through the window's centre


def about_z(degrees):
    half = math.radians(degrees) / 2
    return (0.0, 0.0, math.sin(half), math.cos(half))


def corners(centre, rotation, half):
    signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    return np.asarray(centre) + (signs * half) @ np.asarray(rotation).T


def reference_free(pose):
    """An independent test: all 15 axes built explicitly, both boxes' corners projected on each."""
    if not any(pose[3:]):
        return False
    q = np.asarray(pose[3:]) / np.linalg.norm(pose[3:])
    x, y, z, w = q
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    rod = corners(pose[:3], rot, np.array(ROD_HALF))
    if (rod < np.array(ROOM_LOW)).any() or (rod > np.array(ROOM_HIGH)).any():
        return False
    eye = np.eye(3)
    axes = [rot[:, j] for j in range(3)] + list(eye) + [np.cross(eye[i], rot[:, j]) for i in range(3) for j in range(3)]
    for centre, half in OBSTACLES:
        box = corners(centre, eye, np.array(half))
        apart = any(np.linalg.norm(a) > 1e-9 and ((rod @ a).max() < (box @ a).min() or (box @ a).max() < (rod @ a).min())
                    for a in axes)
        if not apart:
            return False
    return True


@pytest.mark.parametrize("pose, free", [
    (END_ON, True),                                         # end-on in the window
    ((0.0, 0.04, -0.04, *about_z(20)), True),              # slightly off-centre, slightly tilted
    ((0.0, 0.0, 0.0, *about_z(90)), False),                # sideways in the window
    ((0.0, 0.0, 0.0, 0.0, S, 0.0, S), False),              # upright in the window
    ((0.0, 0.3, 0.0, *END_ON[3:]), False),                 # end-on, but through the wall beside the window
    ((-0.5, 0.3, 0.0, *END_ON[3:]), False),                # in the pillar
    ((-0.85, -0.4, 0.0, *END_ON[3:]), False),              # its end out through the room's far wall
    ((0.5, 0.0, 0.74, *END_ON[3:]), False),                # through the ceiling
    ((0.5, 0.0, 0.6, *END_ON[3:]), True),                  # just under it
    ((2.0, 0.0, 0.0, *END_ON[3:]), False),                 # outside the room
    ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), False),          # no rotation at all
])
def test_hand_made_poses(pose, free):
    assert rod_is_free(*pose) is free
    assert reference_free(pose) is free


def test_an_unnormalised_quaternion_is_the_same_rotation():
    assert rod_is_free(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0)
    assert not rod_is_free(0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 2.0)


def test_the_separating_axis_test_agrees_with_projected_corners():
    rng = np.random.default_rng(7)
    near = np.array([0.45, 0.3, 0.3])
    free = 0
    for k in range(1500):
        q = rng.normal(size=4) if k % 3 else np.array([*(0.25 * rng.normal(size=3)), 1.0])
        centre = rng.uniform(-near, near) if k % 2 else rng.uniform(ROOM_LOW, ROOM_HIGH)
        pose = (*centre, *(q / np.linalg.norm(q)))
        got = rod_is_free(*pose)
        assert got == reference_free(pose), pose
        free += got
    assert 0.1 < free / 1500 < 0.9          # both answers were drawn often


def make_si(scene, resolution=0.01):
    si = ob.SpaceInformation(scene.make_space())
    si.setStateValidityChecker(scene.make_state_test())
    si.setStateValidityCheckingResolution(resolution)
    si.setup()
    return si


def test_start_and_goal_are_valid_and_the_straight_motion_is_not():
    scene = RodThroughWindow()
    si = make_si(scene)
    write = state_writer(si.getStateSpace())
    start, goal = si.allocState(), si.allocState()
    rows = scene.start_goal()
    write(start, rows[0])
    write(goal, rows[1])
    assert si.isValid(start) and si.isValid(goal)
    assert rows[0][0] < 0 < rows[1][0]                      # on either side of the wall
    assert not si.checkMotion(start, goal)
    assert not si.checkMotion(goal, start)
    for row in rows:
        assert math.isclose(sum(c * c for c in row[3:]), 1.0)


def test_the_scene_describes_itself_and_makes_new_spaces():
    scene = RodThroughWindow()
    assert (scene.kind, scene.units, scene.planner_range) == ("rod", "m", None)
    assert scene.space_name.startswith("SE3StateSpace")
    first, second = scene.make_space(), scene.make_space()
    assert first is not second and isinstance(first, ob.SE3StateSpace)
    bounds = first.getBounds()
    assert (bounds.low[0], bounds.high[2]) == (ROOM_LOW[0], ROOM_HIGH[2])
    xy = scene.tip_xy([rigid_body.START, rigid_body.GOAL])
    assert xy.shape == (2, 2) and tuple(xy[1]) == rigid_body.GOAL[:2]
