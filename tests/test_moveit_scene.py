"""ptr_ompl.robots.moveit_scene and .problem_set: MoveIt problems as pybullet robot scenes, on MBM's and our own files.

The MotionBenchMaker data is ``shared/outside/mbm-panda`` (found by tests/worlds.py); the small scenes are
written here, with obstacles placed where the hand is (read from pybullet by a scene with no obstacle).
"""

import io
import shutil
import tarfile
from xml.etree import ElementTree

import numpy as np
import pybullet_data
import pytest

from ompl import base as ob

from ptr_ompl.errors import MoveItError
from ptr_ompl.robots import RobotScene
from ptr_ompl.robots.moveit_scene import MoveItScene, screen_problems
from ptr_ompl.robots.moveit_yaml import parse_request, parse_scene
from ptr_ompl.robots.problem_set import problem_families, read_problem_set

from worlds import MBM_PROBLEMS as PROBLEMS, MBM_SPHERE_URDF as SPHERE_URDF, MBM_SRDF as SRDF

PANDA = f"{pybullet_data.getDataPath()}/franka_panda/panda.urdf"
ARM = [f"panda_joint{i}" for i in range(1, 8)]
READY = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
ARM_GROUP = "<group name='panda_arm'><chain base_link='panda_link0' tip_link='panda_link8'/></group>"


def urdf_limits(path):
    """``name -> (lower, upper)`` read from the URDF's XML, not through pybullet."""
    root = ElementTree.parse(path).getroot()
    return {j.get("name"): (float(j.find("limit").get("lower")), float(j.find("limit").get("upper")))
            for j in root.findall("joint") if j.find("limit") is not None}


def request_text(start=READY, goal=READY, names=ARM, fingers=(0.065, 0.065), group="panda_arm"):
    joints = ARM + ["panda_finger_joint1", "panda_finger_joint2"][:len(fingers)]
    constraints = "".join(f"      - {{joint_name: {n}, position: {v}}}\n" for n, v in zip(names, goal))
    return (f"group_name: {group}\nstart_state:\n  joint_state:\n    name: [{', '.join(joints)}]\n"
            f"    position: [{', '.join(str(v) for v in (*start, *fingers))}]\n"
            f"goal_constraints:\n  - joint_constraints:\n{constraints}")


def scene_text(*objects):
    """A scene of ``(id, yaml of one object's fields)`` pairs."""
    body = "".join(f"    - id: {name}\n" + "".join(f"      {line}\n" for line in fields.strip().splitlines())
                   for name, fields in objects)
    return "world:\n  collision_objects:\n" + body if objects else "world: {}\n"


def build(scene="world: {}\n", request=None, **options):
    return MoveItScene(parse_scene(scene, "mine_scene.yaml"), parse_request(request or request_text(), "mine_request.yaml"),
                       **options)


@pytest.fixture(scope="module")
def hand():
    """The hand's position at READY in pybullet_data's Panda (fingers open)."""
    with build() as empty:
        return tuple(float(v) for v in empty.ee_xyz([READY])[0])


@pytest.fixture(scope="module")
def first_problems():
    return read_problem_set(PROBLEMS, count=2)


def test_an_mbm_problem_under_the_sphere_model_and_the_srdf(first_problems):
    problem = first_problems[0]
    with MoveItScene.from_problem(problem, urdf=SPHERE_URDF, srdf=SRDF) as scene:
        assert isinstance(scene, RobotScene)
        assert scene.joint_names == tuple(ARM) and scene.kind == f"moveit {problem.name}"
        limits = urdf_limits(SPHERE_URDF)
        assert scene.limits == tuple(limits[n] for n in ARM)
        start = {v.name: v.position for v in problem.request.start}
        goal = {v.name: v.position for v in problem.request.goal}
        assert scene.start_goal() == (tuple(start[n] for n in ARM), tuple(goal[n] for n in ARM))
        assert all("a fixed joint in panda_spherized.urdf" in note for note in scene.notes) and len(scene.notes) == 2
        space = scene.make_space()
        bounds = space.getBounds()
        assert [(bounds.low[i], bounds.high[i]) for i in range(7)] == list(scene.limits)
        test, si = scene.make_state_test(), ob.SpaceInformation(space)
        state = si.allocState()
        rng = np.random.default_rng(0)
        for q in rng.uniform(*np.array(scene.limits).T, size=(20, 7)):
            for i, v in enumerate(q):
                state[i] = v
            assert test(state) == scene.is_valid(q)


def test_pybullet_datas_fingers_are_held_at_their_limit_and_joint_4_is_its_own(first_problems):
    with MoveItScene.from_problem(first_problems[0]) as scene:
        assert scene.urdf.name == "panda.urdf"
        assert scene.limits[3] == urdf_limits(PANDA)["panda_joint4"] != urdf_limits(SPHERE_URDF)["panda_joint4"]
        assert scene.notes == [f"panda_finger_joint{i}: the request's 0.065 lies outside [0, 0.04] in panda.urdf; "
                               "held at 0.04" for i in (1, 2)]


def test_table_pick_49_is_out_of_bounds_under_pybullet_datas_panda_and_41_collides_under_the_sphere_model():
    picked = [p for p in read_problem_set(PROBLEMS, families=["table_pick"], count=49) if p.number in (41, 49)]
    with pytest.raises(MoveItError, match=r"request0049\.yaml: goal_constraints\[0\]\.joint_constraints\[3\]\.position: "
                                          r"panda_joint4 = 0\.0166\d* lies outside its limits \[-3\.1416, 0\] in panda\.urdf"):
        MoveItScene.from_problem(picked[1])
    with pytest.raises(MoveItError, match=r"request0041\.yaml: goal_constraints\[0\]: the goal .* is in collision in "
                                          r"panda_spherized\.urdf: link panda_\w+ penetrates Object\d"):
        MoveItScene.from_problem(picked[0], urdf=SPHERE_URDF, srdf=SRDF)
    valid, rejected = screen_problems(picked, urdf=SPHERE_URDF, srdf=SRDF)
    assert [p.number for p in valid] == [49] and [(p.number, len(f)) for p, f in rejected] == [(41, 1)]
    valid, rejected = screen_problems(picked)
    assert [p.number for p in valid] == [41] and rejected[0][0].number == 49


def test_every_start_and_goal_of_the_first_problems_is_valid_under_both_models(first_problems):
    assert [p.name for p in first_problems] == [f"{f}/000{i}" for f in ("bookshelf_small", "box", "table_pick") for i in (1, 2)]
    for options in ({}, {"urdf": SPHERE_URDF, "srdf": SRDF}):
        valid, rejected = screen_problems(first_problems, **options)
        assert rejected == [] and valid == first_problems


OBSTACLES_AT = {
    # name: the fields of an object whose solid is centred at (x, y, z)
    "sphere": lambda x, y, z: (f"primitives: [{{type: sphere, dimensions: [0.05]}}]\n"
                               f"primitive_poses: [{{position: [{x}, {y}, {z}], orientation: [0, 0, 0, 1]}}]"),
    "cylinder": lambda x, y, z: (f"primitives: [{{type: cylinder, dimensions: [0.3, 0.04]}}]\nprimitive_poses: "
                                 f"[{{position: {{x: {x}, y: {y}, z: {z}}}, orientation: {{x: 0.7071068, y: 0, z: 0, w: 0.7071068}}}}]"),
    # turned half a turn about z at (x - 0.3, y, 0): the box's local (-0.3, 0, z) lands at (x, y, z); without the
    # object's rotation it would land 0.6 m short of the hand
    "object pose": lambda x, y, z: (f"pose: {{position: [{x - 0.3}, {y}, 0.0], orientation: [0, 0, 1, 0]}}\n"
                                    f"primitives: [{{type: box, dimensions: [0.1, 0.1, 0.1]}}]\n"
                                    f"primitive_poses: [{{position: [-0.3, 0.0, {z}], orientation: [0, 0, 0, 1]}}]"),
}


@pytest.mark.parametrize("shape", sorted(OBSTACLES_AT))
def test_an_obstacle_at_the_hand_collides_and_the_same_obstacle_away_does_not(hand, shape):
    placed = OBSTACLES_AT[shape]
    with pytest.raises(MoveItError, match=r"mine_request\.yaml: start_state: the start \(0, -0\.785.* is in collision in "
                                          r"panda\.urdf: link panda_\w+ penetrates thing by"):
        build(scene_text(("thing", placed(*hand))))
    with build(scene_text(("thing", placed(hand[0], hand[1] + 0.6, hand[2]))), check=False) as away:
        assert away.faults == [] and away.is_valid(READY)


def test_an_obstacle_in_another_frame_is_refused(hand):
    fields = "header: {frame_id: camera}\nprimitives: [{type: sphere, dimensions: [0.05]}]\n" \
             "primitive_poses: [{position: [1, 1, 1], orientation: [0, 0, 0, 1]}]"
    with pytest.raises(MoveItError, match=r"mine_scene\.yaml: world\.collision_objects\[0\]\.header\.frame_id: 'camera' "
                                          r"is not the robot's base link 'panda_link0'"):
        build(scene_text(("thing", fields)))


@pytest.mark.parametrize("request_yaml, message", [
    (request_text(names=ARM[:6] + ["elbow"]), r"goal_constraints\[0\]\.joint_constraints\[6\]\.joint_name: 'elbow' is not a joint of panda\.urdf"),
    (request_text(names=ARM[:6] + ["panda_hand_joint"]), r"goal_constraints\[0\]\.joint_constraints\[6\]\.joint_name: 'panda_hand_joint' is a fixed"),
    (request_text().replace("name: [panda_joint1,", "name: [shoulder,"),
     r"start_state\.joint_state\.name\[0\]: 'shoulder' is not a joint"),
    (request_text().replace("name: [panda_joint1, panda_joint2,", "name: [panda_finger_joint1, panda_finger_joint2,")
     .replace(", panda_finger_joint1, panda_finger_joint2]", "]").replace("position: [0.0, -0.785,", "position: ["),
     r"start_state\.joint_state\.name: no value for panda_joint1"),
    (request_text(goal=(0.0, -0.785, 0.0, 0.5, 0.0, 1.571, 0.785)),
     r"goal_constraints\[0\]\.joint_constraints\[3\]\.position: panda_joint4 = 0\.5 lies outside its limits"),
    (request_text(start=(0.0, 2.5, 0.0, -2.356, 0.0, 1.571, 0.785)),
     r"start_state\.joint_state\.position\[1\]: panda_joint2 = 2\.5 lies outside its limits \[-1\.8326, 1\.8326\]"),
], ids=["unknown-goal-joint", "fixed-goal-joint", "unknown-start-joint", "missing-start-joint", "goal-out-of-limits",
        "start-out-of-limits"])
def test_a_request_that_does_not_fit_the_robot_names_the_file_and_the_field(request_yaml, message):
    with pytest.raises(MoveItError, match=r"^mine_request\.yaml: " + message):
        build(request=request_yaml)


def test_with_an_srdf_the_goal_must_move_the_groups_joints():
    with pytest.raises(MoveItError, match=r"goal_constraints\[0\]\.joint_constraints: the goal constrains panda_joint1, .*"
                                          r"panda_joint6; group 'panda_arm' of .*panda\.srdf moves panda_joint1, .*panda_joint7"):
        build(request=request_text(names=ARM[:6], goal=READY[:6]), urdf=SPHERE_URDF, srdf=SRDF)
    with pytest.raises(MoveItError, match=r"group_name: SRDF .*: no group 'arm'"):
        build(request=request_text(group="arm"), urdf=SPHERE_URDF, srdf=SRDF)


def test_the_srdfs_pairs_replace_the_scenes_own_self_collision_rule(tmp_path):
    folded = (0.0, -0.785, 0.0, -2.356, 0.0, -0.0873, 0.785)     # joint 6 at its lower limit: the wrist on the forearm
    with build(check=False) as own:
        links = sorted(set(own.link_names.values()))
        hits = own.collisions(folded)
    assert hits and all("penetrates its link" in hit for hit in hits)
    everything = tmp_path / "all.srdf"
    everything.write_text(f"<robot name='panda'>{ARM_GROUP}" + "".join(
        f"<disable_collisions link1='{a}' link2='{b}' reason='Never'/>" for a in links for b in links if a < b) + "</robot>")
    nothing = tmp_path / "none.srdf"
    nothing.write_text(f"<robot name='panda'>{ARM_GROUP}</robot>")
    with build(srdf=everything) as exempt, build(srdf=nothing, check=False) as strict:
        assert exempt.is_valid(folded) and not strict.is_valid(folded)


def test_a_problem_set_from_a_folder_picks_families_and_counts(tmp_path):
    with tarfile.open(PROBLEMS) as archive:
        archive.extractall(tmp_path, filter="data")
    root = tmp_path / "problems"
    assert problem_families(root) == problem_families(PROBLEMS) == {"bookshelf_small": 100, "box": 100, "table_pick": 100}
    from_folder = read_problem_set(root, families=["box_panda", "table_pick"], count=3)
    from_archive = read_problem_set(PROBLEMS, families=["box", "table_pick"], count=3)
    assert [p.name for p in from_folder] == [p.name for p in from_archive] == \
        ["box/0001", "box/0002", "box/0003", "table_pick/0001", "table_pick/0002", "table_pick/0003"]
    assert [(p.scene.objects, p.request.goal) for p in from_folder] == [(p.scene.objects, p.request.goal) for p in from_archive]
    one = tmp_path / "one"
    shutil.copytree(root / "box_panda", one)
    assert [p.name for p in read_problem_set(one, count=1)] == ["one/0001"]
    (one / "request0002.yaml").unlink()
    with pytest.raises(MoveItError, match=r"scene0002\.yaml: problem one/0002 has no request0002\.yaml beside it"):
        read_problem_set(one, count=2)
    with pytest.raises(MoveItError, match=r"no family 'cage' \(families: bookshelf_small, box, table_pick\)"):
        read_problem_set(PROBLEMS, families=["cage"])
    with pytest.raises(MoveItError, match="family 'box' has 100 problems; count 101 asks for more"):
        read_problem_set(PROBLEMS, families=["box"], count=101)
    with pytest.raises(MoveItError, match="no such problem set"):
        read_problem_set(tmp_path / "nowhere")


def test_a_truncated_or_corrupt_archive_names_itself(tmp_path):
    raw = PROBLEMS.read_bytes()
    cut = tmp_path / "cut.tar.bz2"
    cut.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(MoveItError, match=r"cut\.tar\.bz2: not a readable tar archive"):
        read_problem_set(cut)
    noise = tmp_path / "noise.tar"
    noise.write_bytes(b"\x00\x01not a tar" * 100)
    with pytest.raises(MoveItError, match=r"noise\.tar: "):
        read_problem_set(noise)
    bad = tmp_path / "bad.tar"
    with tarfile.open(bad, "w") as archive:
        for name, text in (("fam/scene0001.yaml", "world: ["), ("fam/request0001.yaml", request_text())):
            info = tarfile.TarInfo(name)
            info.size = len(text.encode())
            archive.addfile(info, io.BytesIO(text.encode()))
    with pytest.raises(MoveItError, match=r"bad\.tar:fam/scene0001\.yaml: not valid YAML"):
        read_problem_set(bad)
