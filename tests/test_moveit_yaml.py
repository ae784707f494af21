"""ptr_ompl.robots.moveit_yaml: MoveIt scenes and requests read into plain data, on small files and on MBM's.

Pure Python (no pybullet): poses are checked against rotations worked out by hand, the shared
MotionBenchMaker files against PyYAML's own reading of them.
"""

import math
import tarfile

import pytest
import yaml

from ptr_ompl.errors import MoveItError, RobotError
from ptr_ompl.robots.moveit_yaml import (MAX_MOVEIT_BYTES, Pose, parse_request, parse_scene, read_request,
                                         read_scene)

from worlds import MBM_PROBLEMS as PROBLEMS

HALF = math.sqrt(0.5)            # cos and sin of 45 degrees: the quaternion of 90 degrees about z is (0, 0, HALF, HALF)

SPHERE_SCENE = """
world:
  collision_objects:
    - id: ball
      header: {frame_id: panda_link0}
      primitives:
        - type: sphere
          dimensions: [0.1]
      primitive_poses:
        - position: {x: 0.5, y: -0.25, z: 0.75}
          orientation: {x: 0, y: 0, z: 0, w: 1}
"""

OBJECT_POSE_SCENE = f"""
world:
  collision_objects:
    - id: turned
      pose:
        position: [1.0, 0.0, 0.0]
        orientation: [0, 0, {HALF}, {HALF}]
      primitives:
        - {{type: box, dimensions: [0.2, 0.4, 0.6]}}
        - {{type: 3, dimensions: [0.5, 0.05]}}
      primitive_poses:
        - {{position: [1.0, 0.0, 0.0], orientation: [0, 0, {HALF}, {HALF}]}}
        - {{position: {{x: 0.0, y: 0.0, z: 2.0}}, orientation: {{x: 0, y: 0, z: 0, w: 2}}}}
"""

REQUEST = """
group_name: panda_arm
planner_id: RRTConnect
allowed_planning_time: 5
start_state:
  joint_state:
    name: [a, b]
    position: [0.5, -1]
goal_constraints:
  - joint_constraints:
      - {joint_name: a, position: 0.25, tolerance_above: 0.1}
      - {joint_name: b, position: 1e-05}
"""


def close(a, b):
    return all(math.isclose(x, y, abs_tol=1e-12) for x, y in zip(a, b))


def test_a_sphere_with_a_mapping_pose():
    scene = parse_scene(SPHERE_SCENE, "sphere.yaml")
    (ball,) = scene.objects
    assert (ball.id, ball.frame) == ("ball", "panda_link0")
    (solid,) = ball.primitives
    assert (solid.shape, solid.dimensions) == ("sphere", (0.1,))
    assert solid.pose == Pose((0.5, -0.25, 0.75), (0.0, 0.0, 0.0, 1.0))


def test_the_object_pose_is_composed_with_each_primitive_pose():
    # The object is turned 90 degrees about z at (1, 0, 0): the box's (1, 0, 0) lands at (1, 1, 0), turned 180
    # degrees in all; the cylinder (code 3) at (0, 0, 2) lands at (1, 0, 2), turned 90 (its quaternion of
    # length 2 normalized).
    box, cylinder = parse_scene(OBJECT_POSE_SCENE, "turned.yaml").objects[0].primitives
    assert (box.shape, box.dimensions, cylinder.shape, cylinder.dimensions) == \
        ("box", (0.2, 0.4, 0.6), "cylinder", (0.5, 0.05))
    assert close(box.pose.position, (1.0, 1.0, 0.0))
    assert close(box.pose.orientation, (0.0, 0.0, 1.0, 0.0))
    assert close(cylinder.pose.position, (1.0, 0.0, 2.0))
    assert close(cylinder.pose.orientation, (0.0, 0.0, HALF, HALF))


def test_list_and_mapping_poses_read_the_same():
    as_lists = SPHERE_SCENE.replace("{x: 0.5, y: -0.25, z: 0.75}", "[0.5, -0.25, 0.75]").replace(
        "{x: 0, y: 0, z: 0, w: 1}", "[0, 0, 0, 1]")
    assert as_lists != SPHERE_SCENE
    assert parse_scene(as_lists, "s").objects == parse_scene(SPHERE_SCENE, "s").objects


def test_a_request_reads_group_start_and_goal_and_lists_what_it_ignores():
    request = parse_request(REQUEST, "request.yaml")
    assert request.group == "panda_arm"
    assert [(v.name, v.position) for v in request.start] == [("a", 0.5), ("b", -1.0)]
    assert [(v.name, v.position) for v in request.goal] == [("a", 0.25), ("b", 1e-05)]     # 1e-05: a YAML 1.2 float
    assert request.goal[1].field == "goal_constraints[0].joint_constraints[1].position"
    assert set(request.ignored) == {"planner_id", "allowed_planning_time"}


def test_files_are_read_from_disk_and_named_in_errors(tmp_path):
    (tmp_path / "scene.yaml").write_text(SPHERE_SCENE)
    (tmp_path / "request.yaml").write_text(REQUEST)
    assert read_scene(tmp_path / "scene.yaml").source == str(tmp_path / "scene.yaml")
    assert read_request(tmp_path / "request.yaml").group == "panda_arm"
    with pytest.raises(MoveItError, match="no such file") as missing:
        read_scene(tmp_path / "absent.yaml")
    assert str(tmp_path / "absent.yaml") in str(missing.value)
    (tmp_path / "big.yaml").write_text("#" * (MAX_MOVEIT_BYTES + 1))
    with pytest.raises(MoveItError, match="refused before parsing"):
        read_scene(tmp_path / "big.yaml")


def edit(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


BAD_SCENES = [
    ("not YAML", "world: [", "not valid YAML"),
    ("a list", "- 1\n- 2\n", "must be a mapping"),
    ("a cone", edit(SPHERE_SCENE, "type: sphere", "type: cone"), "primitives[0].type: a cone is not supported"),
    ("a mesh type", edit(SPHERE_SCENE, "type: sphere", "type: mesh"), "primitives[0].type: 'mesh' is not a primitive"),
    ("two radii", edit(SPHERE_SCENE, "[0.1]", "[0.1, 0.2]"), "dimensions: a sphere takes 1 value [radius], got 2"),
    ("a flat box", edit(OBJECT_POSE_SCENE, "[0.2, 0.4, 0.6]", "[0.2, 0.4]"), "primitives[0].dimensions: a box takes 3"),
    ("a negative radius", edit(SPHERE_SCENE, "[0.1]", "[-0.1]"), "dimensions[0]: -0.1 must be > 0"),
    ("a NaN position", edit(SPHERE_SCENE, "x: 0.5", "x: .nan"), "primitive_poses[0].position.x: nan must be finite"),
    ("an infinite angle", edit(OBJECT_POSE_SCENE, "[0, 0, 0.7", "[.inf, 0, 0.7"), "pose.orientation[0]: inf"),
    ("a zero quaternion", edit(SPHERE_SCENE, "w: 1", "w: 0"), "orientation: the quaternion [0.0, 0.0, 0.0, 0.0] has length 0"),
    ("a string number", edit(SPHERE_SCENE, "y: -0.25", "y: 'far'"), "position.y: 'far' must be a number"),
    ("a missing z", edit(SPHERE_SCENE, ", z: 0.75", ""), "position.z: is missing"),
    ("a far object", edit(SPHERE_SCENE, "z: 0.75", "z: 1e9"), "position.z: 1000000000.0 lies beyond"),
    ("poses short", edit(OBJECT_POSE_SCENE, "        - {position: {x: 0.0", "        - {pos: {x: 0.0"),
     "primitive_poses[1].pos: not a field"),
    ("a typo", edit(SPHERE_SCENE, "collision_objects:", "collision_object:"), "world.collision_object: not a field"),
    ("a long unknown key", edit(SPHERE_SCENE, "world:\n", "world:\n  ? " + "k" * 3000 + "\n  : 1\n"),
     "world.'kkkkkkkkkkkkkkkkkkkkkkkkkkk...kkkkkkkkkkkkkkkkkkkkkkkkkkkk': not a field"),
    ("a mesh", edit(SPHERE_SCENE, "      primitives:", "      meshes: [{}]\n      primitives:"),
     "collision_objects[0].meshes: is not supported"),
    ("a removal", edit(SPHERE_SCENE, "      primitives:", "      operation: 1\n      primitives:"), "operation: 1: only ADD"),
    ("no primitives", edit(SPHERE_SCENE, "      primitives:\n        - type: sphere\n          dimensions: [0.1]\n", ""),
     "primitives: must not be empty"),
    ("two ids", SPHERE_SCENE + SPHERE_SCENE.split("collision_objects:\n")[1], "collision_objects[1].id: 'ball' names two"),
]


@pytest.mark.parametrize("text, expected", [(t, e) for _, t, e in BAD_SCENES], ids=[n for n, _, _ in BAD_SCENES])
def test_a_malformed_scene_names_the_file_and_the_field(text, expected):
    with pytest.raises(MoveItError) as caught:
        parse_scene(text, "bad_scene.yaml")
    assert isinstance(caught.value, RobotError) and isinstance(caught.value, ValueError)
    assert str(caught.value).startswith("bad_scene.yaml: ")
    assert expected in str(caught.value) and len(str(caught.value)) < 500     # a value is shown abridged


BAD_REQUESTS = [
    ("no group", edit(REQUEST, "group_name: panda_arm\n", ""), "group_name: must be a non-empty string"),
    ("no goal", edit(REQUEST, "goal_constraints:", "goal_constraint:"), "goal_constraint: not a field"),
    ("a pose goal", edit(REQUEST, "  - joint_constraints:", "  - position_constraints: [{}]\n    joint_constraints:"),
     "goal_constraints[0].position_constraints: is not supported"),
    ("a NaN goal", edit(REQUEST, "position: 0.25", "position: .nan"), "joint_constraints[0].position: nan must be finite"),
    ("one position short", edit(REQUEST, "position: [0.5, -1]", "position: [0.5]"), "1 positions for 2 names"),
    ("a joint twice", edit(REQUEST, "joint_name: b", "joint_name: a"), "joint_constraints[1].joint_name: 'a' is constrained twice"),
    ("a moved base", edit(REQUEST, "start_state:\n", "start_state:\n  multi_dof_joint_state:\n    transforms: "
                          "[{translation: [1, 0, 0], rotation: [0, 0, 0, 1]}]\n"), "transforms[0]: a moved base"),
    ("path constraints", REQUEST + "path_constraints:\n  joint_constraints: [{joint_name: a, position: 0}]\n",
     "path_constraints.joint_constraints: is not supported"),
]


@pytest.mark.parametrize("text, expected", [(t, e) for _, t, e in BAD_REQUESTS], ids=[n for n, _, _ in BAD_REQUESTS])
def test_a_malformed_request_names_the_file_and_the_field(text, expected):
    with pytest.raises(MoveItError) as caught:
        parse_request(text, "bad_request.yaml")
    assert str(caught.value).startswith("bad_request.yaml: ")
    assert expected in str(caught.value)


def test_every_shared_mbm_file_reads_as_pyyaml_reads_it():
    with tarfile.open(PROBLEMS) as archive:
        members = [m for m in archive.getmembers() if m.isfile()]
        texts = {m.name: archive.extractfile(m).read().decode() for m in members}
    scenes = {n: t for n, t in texts.items() if n.rsplit("/", 1)[1].startswith("scene")}
    requests = {n: t for n, t in texts.items() if n.rsplit("/", 1)[1].startswith("request")}
    assert len(scenes) == len(requests) == 300
    for name, text in scenes.items():
        raw = yaml.load(text, Loader=yaml.CSafeLoader)["world"]["collision_objects"]
        scene = parse_scene(text, name)
        assert [o.id for o in scene.objects] == [o["id"] for o in raw]
        for obj, expected in zip(scene.objects, raw):
            (solid,) = obj.primitives
            assert solid.shape == expected["primitives"][0]["type"]
            assert list(solid.dimensions) == expected["primitives"][0]["dimensions"]
            assert close(solid.pose.position, expected["primitive_poses"][0]["position"])
        assert "robot_state" in scene.ignored and "allowed_collision_matrix" in scene.ignored
    for name, text in requests.items():
        raw = yaml.load(text, Loader=yaml.CSafeLoader)
        request = parse_request(text, name)
        assert request.group == raw["group_name"] == "panda_arm"
        assert [(v.name, v.position) for v in request.start] == \
            list(zip(raw["start_state"]["joint_state"]["name"], raw["start_state"]["joint_state"]["position"]))
        assert [v.name for v in request.goal] == [c["joint_name"] for c in raw["goal_constraints"][0]["joint_constraints"]]
        assert {"planner_id", "allowed_planning_time"} <= set(request.ignored)
