"""The example scripts run, print a before/after pair per scenario, and PTR never lengthens;
the examples in docs/algorithm.md hold.

Each script runs as a subprocess with this interpreter, as a user would run
it; its output is parsed, not compared with recorded numbers.
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from ptr_ompl import PolygonMap, bundled_map_names

from known_noise import without_known_noise

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
TIMEOUT = 300  # seconds; the scripts take a few, the machine is shared
LENGTH = r"length ([0-9.eE+-]+), (\d+) states"
BEFORE = re.compile(r"before PTR: " + LENGTH)
AFTER = re.compile(r"after PTR: +" + LENGTH + r".*path valid: (\w+)")


def run_example(name, *args):
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True,
                            timeout=TIMEOUT, cwd=EXAMPLES.parent)
    assert "nanobind: leaked" not in result.stderr, result.stderr
    assert result.returncode == 0, f"exit status {result.returncode}\n{result.stdout}\n{result.stderr}"
    return result


def before_after(stdout):
    """One ``(before_length, before_states, after_length, after_states, valid)`` per scenario printed."""
    befores, afters = BEFORE.findall(stdout), AFTER.findall(stdout)
    assert len(befores) == len(afters), stdout
    return [(float(bl), int(bs), float(al), int(as_), valid == "True")
            for (bl, bs), (al, as_, valid) in zip(befores, afters)]


def assert_ptr_shortened(stdout, scenarios):
    rows = before_after(stdout)
    assert len(rows) == scenarios, stdout
    for before_length, before_states, after_length, after_states, valid in rows:
        assert after_length <= before_length, stdout
        assert 2 <= after_states <= before_states, stdout
        assert valid, stdout


def walls_map(tmp_path):
    """A map file the test writes itself: three walls between the corners of a 600 x 600 map."""
    world = PolygonMap(600, 600, [
        [(100, 0), (140, 0), (140, 450), (100, 450)],
        [(250, 150), (290, 150), (290, 600), (250, 600)],
        [(400, 0), (440, 0), (440, 450), (400, 450)],
    ], (30, 30), (570, 570), name="walls")
    path = tmp_path / "walls.json"
    world.to_file(path)
    return path


def test_drop_in_with_defaults_runs_both_scenarios():
    if "map1" not in bundled_map_names():
        pytest.fail("the bundled map map1 (the default of drop_in.py) is missing from maps/")
    result = run_example("drop_in.py")
    assert result.stderr == ""
    assert_ptr_shortened(result.stdout, scenarios=2)
    assert "polygon map 'map1'" in result.stdout
    assert "OMPL circles world (70 circles" in result.stdout


def test_drop_in_on_a_map_file(tmp_path):
    result = run_example("drop_in.py", "--world", "polygon", "--map", str(walls_map(tmp_path)))
    assert_ptr_shortened(result.stdout, scenarios=1)
    assert "polygon map 'walls'" in result.stdout


def test_drop_in_on_ompl_circles_with_another_seed():
    result = run_example("drop_in.py", "--world", "circles", "--seed", "3")
    assert_ptr_shortened(result.stdout, scenarios=1)


def test_drop_in_reports_a_missing_map_in_one_line(tmp_path):
    missing = tmp_path / "nowhere.json"
    result = subprocess.run([sys.executable, str(EXAMPLES / "drop_in.py"), "--world", "polygon",
                             "--map", str(missing)], capture_output=True, text=True, timeout=TIMEOUT)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert str(missing) in result.stderr


def test_other_spaces_with_defaults():
    result = run_example("other_spaces.py")
    assert result.stderr == ""
    assert_ptr_shortened(result.stdout, scenarios=2)
    assert "SE(2)" in result.stdout and "R^3" in result.stdout
    assert "a clearance is refused here" in result.stdout


def test_other_spaces_validator_count_matches_ptr_stats():
    result = run_example("other_spaces.py", "--space", "r3", "--seed", "2")
    match = re.search(r"saw (\d+) checkMotion calls during PTR \(= (\d+) \+ (\d+)\)", result.stdout)
    assert match, result.stdout
    seen, rewiring, validation = map(int, match.groups())
    assert seen == rewiring + validation


def test_algorithm_doc_examples_hold():
    # In its own process: the doc seeds OMPL, which only works before any planner exists.
    doc = EXAMPLES.parent / "docs" / "algorithm.md"
    result = subprocess.run([sys.executable, "-m", "doctest", str(doc)], capture_output=True, text=True,
                            timeout=TIMEOUT, cwd=EXAMPLES.parent)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout == "" and result.stderr == "", result.stdout + result.stderr


PIXEL_ROW = re.compile(r"^(RRT|OMPL simplifyMax|ptr_ompl PTR|ptr_ompl TautDropIn) +(-|\d+) +([0-9.]+) +([0-9.]+) +(\d+)  (\w+)$",
                       re.MULTILINE)


def test_pixel_checker_shortens_an_rrt_path_through_the_users_own_checker():
    result = run_example("pixel_checker.py", "--seed", "1")
    found = PIXEL_ROW.findall(result.stdout)
    rows = {name: (calls, float(length), int(states), valid == "True") for name, calls, _, length, states, valid in found}
    assert all(float(ms) > 0 for _, _, ms, _, _, _ in found), result.stdout      # each method's time is printed
    assert set(rows) == {"RRT", "OMPL simplifyMax", "ptr_ompl PTR", "ptr_ompl TautDropIn"}, result.stdout
    raw_length = rows["RRT"][1]
    for name, (calls, length, states, valid) in rows.items():
        if not name.startswith("OMPL"):             # OMPL's simplifyMax may return an invalid path
            assert valid and length <= raw_length + 1e-9, result.stdout
        if name != "RRT":
            assert int(calls) > 0, result.stdout        # counted in the user's checker, not by ptr_ompl
    assert rows["ptr_ompl TautDropIn"][1] < rows["ptr_ompl PTR"][1], result.stdout


def test_pixel_checker_refuses_a_start_on_an_occupied_pixel(tmp_path):
    from PIL import Image

    image = tmp_path / "wall.ppm"
    pixels = Image.new("RGB", (20, 10), (255, 255, 255))
    for y in range(10):
        pixels.putpixel((10, y), (0, 0, 0))
    pixels.save(image)
    result = subprocess.run([sys.executable, str(EXAMPLES / "pixel_checker.py"), "--image", str(image),
                             "--start", "10.5", "3", "--goal", "15", "3"], capture_output=True, text=True,
                            timeout=TIMEOUT)
    assert result.returncode == 2 and "start (10.5, 3) lies on an occupied pixel" in result.stderr


ARM_ROW = re.compile(r"^(planner|OMPL simplifyMax|ptr_ompl PTR|ptr_ompl TautDropIn) +([0-9.]+) +(\d+) +([0-9.]+)  (True|False)$",
                     re.MULTILINE)


def arm_rows(*args):
    result = run_example("arm_pybullet.py", *args)
    assert without_known_noise(result.stderr) == "", result.stderr
    rows = {name: (float(length), int(calls), float(seconds), fine == "True")
            for name, length, calls, seconds, fine in ARM_ROW.findall(result.stdout)}
    assert set(rows) == {"planner", "OMPL simplifyMax", "ptr_ompl PTR", "ptr_ompl TautDropIn"}, result.stdout
    return result.stdout, rows


@pytest.mark.parametrize("args", [(), ("--planner", "RRT", "--seed", "1")], ids=["RRTConnect", "RRT"])
def test_arm_pybullet_shortens_one_path_three_ways(args):
    stdout, rows = arm_rows(*args)
    assert "panda.urdf: 7 joints" in stdout and ("RRT," if args else "RRTConnect,") in stdout
    raw_length, raw_calls, _, _ = rows["planner"]
    assert raw_calls > 0
    for name in ("ptr_ompl PTR", "ptr_ompl TautDropIn"):
        length, calls, _, _ = rows[name]
        assert length <= raw_length + 1e-9 and calls > 0, stdout
    # the straight motion from start to goal collides: no method may reach the straight line's length
    assert rows["ptr_ompl TautDropIn"][0] < rows["ptr_ompl PTR"][0], stdout


def test_arm_pybullet_names_a_missing_urdf_in_one_line(tmp_path):
    missing = tmp_path / "arm.urdf"
    result = subprocess.run([sys.executable, str(EXAMPLES / "arm_pybullet.py"), "--urdf", str(missing)],
                            capture_output=True, text=True, timeout=TIMEOUT)
    assert result.returncode == 2
    lines = without_known_noise(result.stderr).splitlines()
    assert len(lines) == 1 and str(missing) in lines[0] and "no such file" in lines[0], result.stderr


def test_arm_pybullet_refuses_a_bad_seed_in_one_line():
    result = subprocess.run([sys.executable, str(EXAMPLES / "arm_pybullet.py"), "--seed", "-1"],
                            capture_output=True, text=True, timeout=TIMEOUT)
    assert result.returncode == 2
    assert without_known_noise(result.stderr).splitlines() == [
        "arm_pybullet.py: error: seed -1 must be an integer in [0, 4294967294]"]


MOVEIT_LINES = {
    "lengths": re.compile(r"^length before: ([0-9.]+) rad, after: ([0-9.]+) rad$", re.MULTILINE),
    "calls": re.compile(r"^validity calls: (\d+), time: ([0-9.]+) ms$", re.MULTILINE),
    "own": re.compile(r"^valid under the run's checker: before (True|False), after (True|False)$", re.MULTILINE),
    "fine": re.compile(r"^valid at 10x the resolution: before (True|False), after (True|False)$", re.MULTILINE),
}


def moveit_figures(*args):
    result = run_example("moveit_scene.py", *args)
    assert without_known_noise(result.stderr) == "", result.stderr
    found = {name: pattern.findall(result.stdout) for name, pattern in MOVEIT_LINES.items()}
    assert all(len(v) == 1 for v in found.values()), result.stdout
    return result.stdout, {name: v[0] for name, v in found.items()}


def test_moveit_scene_plans_and_shortens_one_mbm_problem():
    stdout, figures = moveit_figures()
    assert stdout.startswith("MotionBenchMaker box/0001: panda_spherized.urdf with panda.srdf, R^7"), stdout
    assert "simplify_solution: TautDropIn" in stdout
    before, after = map(float, figures["lengths"])
    assert 0 < after <= before
    assert int(figures["calls"][0]) > 0 and float(figures["calls"][1]) > 0
    assert figures["own"] == ("True", "True"), stdout       # RRTConnect's path and ptr_ompl's result pass the run's checker


def test_moveit_scene_on_the_users_own_files(tmp_path):
    (tmp_path / "scene.yaml").write_text(
        "world:\n  collision_objects:\n    - id: ball\n      primitives: [{type: sphere, dimensions: [0.1]}]\n"
        "      primitive_poses: [{position: {x: 0.45, y: 0.0, z: 0.45}, orientation: {x: 0, y: 0, z: 0, w: 1}}]\n")
    (tmp_path / "request.yaml").write_text(
        "group_name: panda_arm\nstart_state:\n  joint_state:\n    name: [" + ", ".join(f"panda_joint{i}" for i in range(1, 8))
        + "]\n    position: [-1.2, -0.785, 0, -2.356, 0, 1.571, 0.785]\ngoal_constraints:\n  - joint_constraints:\n"
        + "".join(f"      - {{joint_name: panda_joint{i}, position: {v}}}\n"
                  for i, v in enumerate((1.2, -0.785, 0, -2.356, 0, 1.571, 0.785), 1)))
    stdout, figures = moveit_figures("--scene", str(tmp_path / "scene.yaml"), "--request", str(tmp_path / "request.yaml"),
                                     "--seed", "2")
    assert f"{tmp_path / 'scene.yaml'} + {tmp_path / 'request.yaml'}: panda.urdf, R^7" in stdout
    assert float(figures["lengths"][1]) <= float(figures["lengths"][0]) and figures["own"][1] == "True"


def test_moveit_scene_names_a_missing_file_in_one_line(tmp_path):
    missing = tmp_path / "scene.yaml"
    result = subprocess.run([sys.executable, str(EXAMPLES / "moveit_scene.py"), "--scene", str(missing), "--request",
                             str(missing)], capture_output=True, text=True, timeout=TIMEOUT)
    assert result.returncode == 2
    assert without_known_noise(result.stderr).splitlines() == [f"moveit_scene.py: error: {missing}: no such file"]
