"""Fuzz harness of the MoveIt loader: hostile scenes, requests and archives raise MoveItError, and nothing else.

Five generators, from structured to raw:

* **scenes**: valid planning scenes (0-4 objects of 1-3 boxes, spheres and
  cylinders, types as names or SolidPrimitive codes, poses as lists or
  mappings, an object pose or none, extreme but legal sizes among them), then
  with values anywhere in the document replaced (NaN, infinities, huge
  integers, strings, booleans, nulls, lists, mappings, a zero quaternion),
  deleted, or unknown fields added; then the YAML text with bytes inserted,
  deleted or replaced, YAML specials spliced in, or billion-laughs aliases;
* **requests**: the same for motion-plan requests (start joint state, joint goal);
* **arbitrary YAML** values as either file;
* **archives**: a ``.tar.bz2`` of one or two valid problems, truncated, bit-flipped
  or with bytes inserted, read by :func:`read_problem_set`;
* **pybullet**: valid scenes (sizes from 1e-300 m to 1e4 m) built into a
  :class:`MoveItScene` with pybullet_data's Panda (``check=False``): it builds,
  and ``faults`` is empty exactly when the start and the goal pass its checker.

Each input must raise :class:`MoveItError` (naming its file, in less than 2,000
characters) or give data that keeps the format's promises: finite numbers within
``MAX_COORDINATE``, unit quaternions, positive dimensions of the shape's count,
unique object ids and joint names. A valid input left as drawn must load with the
values it was drawn with, its poses checked against rotation matrices composed by
numpy; each generator of valid inputs must make at least ``MIN_VALID_SHARE`` of
valid and of loaded inputs.

On demand: ``python tests/fuzz/fuzz_moveit_loader.py --seconds 600``.
"""

from __future__ import annotations

import argparse
import collections
import copy
import io
import math
import sys
import tarfile
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))     # tests/: fuzz/

from fuzz import budget  # noqa: E402
from fuzz.budget import EXAMPLES_PER_ROUND, fuzz_seconds, run_for  # noqa: E402

from ptr_ompl.errors import MoveItError  # noqa: E402
from ptr_ompl.robots.moveit_yaml import MAX_COORDINATE, SHAPES, parse_request, parse_scene  # noqa: E402
from ptr_ompl.robots.problem_set import read_problem_set  # noqa: E402

DEFAULT_SECONDS = 8.0
FUZZ_SETTINGS = settings(max_examples=EXAMPLES_PER_ROUND, deadline=None, database=None, derandomize=False,
                         suppress_health_check=list(HealthCheck))
PYBULLET_SETTINGS = settings(FUZZ_SETTINGS, max_examples=max(1, EXAMPLES_PER_ROUND // 5))
LEAVE_AS_DRAWN = st.integers(0, 9).map(lambda k: k < 5)
ARM = [f"panda_joint{i}" for i in range(1, 8)]
READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
CODES = {"box": 1, "sphere": 2, "cylinder": 3}

hostile = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 0, -0.0, -1, 1e308, 10**400, 2**63, 5e-324, MAX_COORDINATE * 2,
                     True, False, None, "", "x", "box", "cone", "0.5", [], {}, [0, 0, 0, 0], [1, 2], [[1]], {"x": 1}]
                    ).map(copy.deepcopy),       # a later mutation may edit inside it: never the shared list
    st.floats(allow_nan=True, allow_infinity=True), st.integers(), st.text(max_size=5),
    st.lists(st.floats(-10, 10), max_size=5),
)
hostile_numbers = st.sampled_from([math.nan, math.inf, -math.inf, 10**400, -(10**400), 1e308, -1e-320, 0.0, -1.0,
                                   MAX_COORDINATE * 1.5, True, None, "1.0", [1.0]]).map(copy.deepcopy)
YAML_SPECIALS = [".nan", ".inf", "-.inf", "1e400", "9" * 400, "1" * 5000, "!!binary aGk=", "!!python/name:os.system",
                 "*i", "&r [*r]", '"\\ud800"', "2001-01-01", "0x10", "1:30", "{a: 1}", "[" * 200 + "]" * 200, "~",
                 "? [a]\n  : b"]
BILLION_LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join(['*' + a] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi"))


# -- valid documents --------------------------------------------------------------------------------------------

coordinates = st.floats(-3.0, 3.0)
sizes = st.one_of(st.floats(0.001, 2.0), st.sampled_from([1e-300, 5e-324, 1e-6, MAX_COORDINATE]))


@st.composite
def quaternions(draw):
    q = draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
        lambda v: math.sqrt(sum(x * x for x in v)) > 0.1))
    return q


@st.composite
def poses(draw):
    """``(yaml value, position, quaternion)``: a pose as lists or as mappings."""
    p, q = draw(st.lists(coordinates, min_size=3, max_size=3)), draw(quaternions())
    position = p if draw(st.booleans()) else dict(zip("xyz", p))
    orientation = q if draw(st.booleans()) else dict(zip("xyzw", q))
    return {"position": position, "orientation": orientation}, p, q


@st.composite
def valid_scenes(draw):
    """``(document, expected)``: expected is ``[(id, [(shape, dims, position, rotation matrix)])]``."""
    objects, expected = [], []
    for k in range(draw(st.integers(0, 4))):
        solids, prims, prim_poses = [], [], []
        base = draw(st.none() | poses())
        for _ in range(draw(st.integers(1, 3))):
            shape = draw(st.sampled_from(sorted(SHAPES)))
            dims = draw(st.lists(sizes, min_size=SHAPES[shape], max_size=SHAPES[shape]))
            kind = draw(st.sampled_from([shape, shape.upper(), CODES[shape]]))
            pose, p, q = draw(poses())
            prims.append({"type": kind, "dimensions": dims})
            prim_poses.append(pose)
            solids.append((shape, dims, p, q))
        obj = {"id": f"object{k}", "primitives": prims, "primitive_poses": prim_poses}
        if base is not None:
            obj["pose"] = base[0]
        if draw(st.booleans()):
            obj["header"] = {"frame_id": draw(st.sampled_from(["", "world", "panda_link0"]))}
        objects.append(obj)
        expected.append((obj["id"], [composed(base, s) for s in solids]))
    document = {"world": {"collision_objects": objects}}
    if draw(st.booleans()):
        document.update({"name": "fuzz", "robot_state": {"joint_state": {"name": ["j"], "position": [0]}},
                         "allowed_collision_matrix": {"entry_names": ["a"]}})
    return document, expected


def rotation(q):
    import numpy as np

    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def composed(base, solid):
    """The solid's pose in the scene's frame, by rotation matrices (the oracle of Pose.compose)."""
    import numpy as np

    shape, dims, p, q = solid
    if base is None:
        return shape, dims, np.asarray(p, dtype=float), rotation(q)
    _, bp, bq = base
    return shape, dims, rotation(bq) @ np.asarray(p, dtype=float) + np.asarray(bp, dtype=float), rotation(bq) @ rotation(q)


@st.composite
def valid_requests(draw):
    """``(document, (start, goal))``: the arm's start and goal as name -> value."""
    start = draw(st.lists(st.floats(-3.0, 3.0), min_size=7, max_size=7))
    goal = draw(st.lists(st.floats(-3.0, 3.0), min_size=7, max_size=7))
    names = draw(st.permutations(ARM))
    document = {"group_name": "panda_arm",
                "start_state": {"joint_state": {"name": names + ["panda_finger_joint1"], "position": start + [0.04]}},
                "goal_constraints": [{"joint_constraints": [{"joint_name": n, "position": v} for n, v in zip(ARM, goal)]}]}
    if draw(st.booleans()):
        document.update({"planner_id": "RRTConnect", "allowed_planning_time": 5, "num_planning_attempts": 1})
    return document, (dict(zip(names + ["panda_finger_joint1"], start + [0.04])), dict(zip(ARM, goal)))


# -- mutations ----------------------------------------------------------------------------------------------------

def slots(value, out=None):
    """Every ``(container, key)`` of a nested document, for replacing or deleting what it holds."""
    out = [] if out is None else out
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, child in items:
        out.append((value, key))
        slots(child, out)
    return out


@st.composite
def flagged_texts(draw, documents):
    """``(text, valid, expected)``: about half the documents dumped as drawn, the rest mutated."""
    document, expected = draw(documents)
    if draw(LEAVE_AS_DRAWN):
        return yaml.safe_dump(document, default_flow_style=draw(st.booleans())), True, expected
    for _ in range(draw(st.integers(1, 3))):
        places = slots(document)
        kind = draw(st.sampled_from(["replace", "number", "number", "delete", "extra"]))
        numbers = [(c, k) for c, k in places if isinstance(c[k], (int, float)) and not isinstance(c[k], bool)]
        if kind == "number" and numbers:
            container, key = numbers[draw(st.integers(0, len(numbers) - 1))]
            container[key] = draw(hostile_numbers)
            continue
        if not places:
            break
        container, key = places[draw(st.integers(0, len(places) - 1))]
        if kind in ("replace", "number"):
            container[key] = draw(hostile)
        elif kind == "delete":
            del container[key]
        elif isinstance(container, dict):
            container[draw(st.sampled_from(["typo", "pose", "id", "meshes", "operation", "octomap"]))] = draw(hostile)
    text = yaml.safe_dump(document, default_flow_style=draw(st.booleans()), allow_unicode=True)
    if draw(st.booleans()):
        target = draw(st.sampled_from(["0.5", "position", "dimensions", "-", ":", "[", "]", "name", "1"]))
        where = text.find(target)
        special = draw(st.sampled_from(YAML_SPECIALS))
        if where >= 0:
            text = text[:where] + special + text[where + len(target):]
        if draw(st.booleans()):
            text = BILLION_LAUGHS + text.replace(": 0.", ": *i #", 1)
    raw = bytearray(text.encode("utf-8", "surrogatepass"))
    for _ in range(draw(st.integers(0, 3))):
        position = draw(st.integers(0, len(raw)))
        chunk = draw(st.binary(min_size=1, max_size=3) | st.sampled_from([b":", b"-", b"[", b"{", b"&a", b"*a", b"\t",
                                                                          b"\n", b"'", b"\xff", b"\x00"]))
        if draw(st.booleans()):
            raw[position:position] = chunk
        else:
            raw[position:position + len(chunk)] = chunk
    return raw.decode("utf-8", "replace"), False, None


# -- checks -------------------------------------------------------------------------------------------------------

def refused(exc, source):
    message = str(exc)
    assert message.startswith(source) and len(message) < 2000, message[:2000]
    return "refused"


def check_number(v):
    assert isinstance(v, float) and math.isfinite(v) and abs(v) <= MAX_COORDINATE, v


def check_scene(scene, expected):
    import numpy as np

    ids = [o.id for o in scene.objects]
    assert len(set(ids)) == len(ids) and all(isinstance(i, str) and i for i in ids)
    for obj in scene.objects:
        assert obj.primitives
        for solid in obj.primitives:
            assert solid.shape in SHAPES and len(solid.dimensions) == SHAPES[solid.shape]
            assert all(d > 0 for d in solid.dimensions)
            for v in (*solid.dimensions, *solid.pose.position, *solid.pose.orientation):
                check_number(v)
            assert abs(math.sqrt(sum(v * v for v in solid.pose.orientation)) - 1.0) < 1e-9
    if expected is not None:
        assert [(o.id, len(o.primitives)) for o in scene.objects] == [(i, len(s)) for i, s in expected]
        for obj, (_, solids) in zip(scene.objects, expected):
            for solid, (shape, dims, position, matrix) in zip(obj.primitives, solids):
                assert solid.shape == shape and list(solid.dimensions) == [float(d) for d in dims]
                assert np.allclose(solid.pose.position, position, atol=1e-9)
                assert np.allclose(rotation(solid.pose.orientation), matrix, atol=1e-9)


def check_request(request, expected):
    for values in (request.start, request.goal):
        names = [v.name for v in values]
        assert len(set(names)) == len(names) and all(isinstance(n, str) and n for n in names)
        for v in values:
            check_number(v.position)
    assert request.goal and isinstance(request.group, str) and request.group
    if expected is not None:
        start, goal = expected
        assert {v.name: v.position for v in request.start} == start
        assert {v.name: v.position for v in request.goal} == goal


def load(parse, check, text, expected, source):
    """``"accepted"`` (the data checked) or ``"refused"`` (a MoveItError naming ``source``) for one file's text."""
    try:
        data = parse(text, source)
    except MoveItError as exc:
        return refused(exc, source)
    check(data, expected)
    return "accepted"


def load_scene(text, expected):
    return load(parse_scene, check_scene, text, expected, "fuzz_scene.yaml")


def load_request(text, expected):
    return load(parse_request, check_request, text, expected, "fuzz_request.yaml")


def archive_bytes(problems):
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w:bz2") as archive:
        for number, (scene, request) in enumerate(problems, 1):
            for name, document in ((f"scene{number:04d}.yaml", scene), (f"request{number:04d}.yaml", request)):
                raw = yaml.safe_dump(document).encode()
                info = tarfile.TarInfo(f"problems/fuzz_panda/{name}")
                info.size = len(raw)
                archive.addfile(info, io.BytesIO(raw))
    return buffer.getvalue()


@st.composite
def flagged_archives(draw):
    """``(bytes, valid, count)``: a tar.bz2 of one or two valid problems, about half mutated."""
    problems = [(draw(valid_scenes())[0], draw(valid_requests())[0]) for _ in range(draw(st.integers(1, 2)))]
    raw = bytearray(archive_bytes(problems))
    if draw(LEAVE_AS_DRAWN):
        return bytes(raw), True, len(problems)
    kind = draw(st.sampled_from(["truncate", "flip", "insert"]))
    if kind == "truncate":
        del raw[draw(st.integers(0, len(raw) - 1)):]
    elif kind == "flip":
        for _ in range(draw(st.integers(1, 4))):
            raw[draw(st.integers(0, len(raw) - 1))] ^= 1 << draw(st.integers(0, 7))
    else:
        position = draw(st.integers(0, len(raw)))
        raw[position:position] = draw(st.binary(min_size=1, max_size=16))
    return bytes(raw), False, len(problems)


def load_archive(raw, valid, count, directory):
    path = Path(directory) / "fuzz.tar.bz2"
    path.write_bytes(raw)
    try:
        problems = read_problem_set(path)
    except MoveItError as exc:
        return refused(exc, str(path))
    if valid:
        assert [p.name for p in problems] == [f"fuzz/{n:04d}" for n in range(1, count + 1)]
    for problem in problems:
        check_scene(problem.scene, None)
        check_request(problem.request, None)
    return "accepted"


def build_in_pybullet(document, request):
    from ptr_ompl.robots.moveit_scene import MoveItScene

    with MoveItScene(parse_scene(yaml.safe_dump(document), "fuzz_scene.yaml"), request, check=False) as scene:
        start, goal = scene.start_goal()
        assert isinstance(scene.faults, list) and all(isinstance(f, str) for f in scene.faults)
        in_limits = scene.within_limits(start) and scene.within_limits(goal)
        assert bool(scene.faults) == (not in_limits or not scene.is_valid(start) or not scene.is_valid(goal)), \
            scene.faults
    return "accepted"


# -- the harness --------------------------------------------------------------------------------------------------

OUTCOMES = collections.defaultdict(collections.Counter)
# Measured, one round (50 examples) with seed bases 0-7: 40-64% of the scenes, requests and archives valid as
# drawn (each of which must load) and about as many loaded. Arbitrary YAML is refused or loads (no minimum).
MIN_VALID_SHARE = {"scenes": 0.25, "requests": 0.25, "archives": 0.25}


def _tally(target, outcome, valid):
    assert outcome == "accepted" or not valid, "a valid input was refused"
    OUTCOMES[target][outcome] += 1
    OUTCOMES[target]["must accept"] += valid


@FUZZ_SETTINGS
@given(flagged_texts(valid_scenes()))
def fuzz_scenes(case):
    text, valid, expected = case
    _tally("scenes", load_scene(text, expected), valid)


@FUZZ_SETTINGS
@given(flagged_texts(valid_requests()))
def fuzz_requests(case):
    text, valid, expected = case
    _tally("requests", load_request(text, expected), valid)


@FUZZ_SETTINGS
@given(st.recursive(st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=6),
                    lambda c: st.lists(c, max_size=4) | st.dictionaries(st.text(max_size=8), c, max_size=4),
                    max_leaves=20))
def fuzz_arbitrary(value):
    text = yaml.safe_dump(value)
    _tally("arbitrary YAML", load_scene(text, None), False)
    _tally("arbitrary YAML", load_request(text, None), False)


def fuzz_archives(directory):
    @FUZZ_SETTINGS
    @given(flagged_archives())
    def fuzz_archive(case):
        raw, valid, count = case
        _tally("archives", load_archive(raw, valid, count, directory), valid)

    return fuzz_archive


@PYBULLET_SETTINGS
@given(valid_scenes())
def fuzz_pybullet(case):
    goal = "".join(f"      - {{joint_name: {n}, position: {v}}}\n" for n, v in zip(ARM, (0.5, -0.3, 0.2, -2.0, 0.1, 1.8, 0.7)))
    request = parse_request("group_name: panda_arm\nstart_state:\n  joint_state:\n    name: [" + ", ".join(ARM)
                            + f"]\n    position: {READY}\ngoal_constraints:\n  - joint_constraints:\n" + goal, "r.yaml")
    _tally("pybullet", build_in_pybullet(case[0], request), True)


def check_shares():
    """Raise AssertionError unless each generator with a minimum made and loaded enough valid inputs."""
    budget.check_shares(OUTCOMES, MIN_VALID_SHARE)


def run(seconds):
    """Run the five generators for ``seconds`` in all; returns rounds per generator."""
    OUTCOMES.clear()
    with tempfile.TemporaryDirectory() as directory:
        targets = {"scenes": fuzz_scenes, "requests": fuzz_requests, "arbitrary YAML": fuzz_arbitrary,
                   "archives": fuzz_archives(directory), "pybullet": fuzz_pybullet}
        share = seconds / len(targets)
        return {name: run_for(share, target) for name, target in targets.items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=None,
                        help=f"time budget (default $PTR_OMPL_FUZZ_SECONDS or {DEFAULT_SECONDS:g})")
    args = parser.parse_args(argv)
    rounds = run(args.seconds if args.seconds is not None else fuzz_seconds(DEFAULT_SECONDS))
    for name in rounds:
        counts = OUTCOMES[name]
        total = counts["accepted"] + counts["refused"]
        print(f"{name}: {rounds[name]} rounds, accepted {counts['accepted']} of {total}, "
              f"valid by construction {counts['must accept']}")
    check_shares()
    return 0


if __name__ == "__main__":
    sys.exit(main())
