"""A catalogue of hostile inputs and what ptr_ompl does with each: it reads as documentation.

Three tables, each a list of cases ``(id, input, expected exception, message fragments)``:

* ``MAP_FILE_CASES``: map files as a user may write them by hand. Every one
  that is refused raises :class:`MapError` whose message names the file, the
  offending value and the rule; ``ptr-ompl demo FILE`` then prints that
  message as one line on stderr and exits with status 2, never a traceback.
  Cases with ``None`` as the exception are accepted, and their row says what
  they mean (``accepted`` checks it).
* ``CLI_CASES``: command lines that are wrong in other ways than the map.
* ``PATH_CASES``: paths handed to :class:`PostTriangularRewiring` (from other
  planners, other spaces, with NaN, colliding, degenerate or huge).

Decisions recorded here (each row below tests it):

* A clockwise polygon is accepted and means the same region as its
  counter-clockwise twin; its vertices are kept in the order given.
* A closing vertex equal to the first is optional; a repeated consecutive
  vertex is accepted (it does not change the region).
* ``"version": 1.0`` equals 1 and is accepted; ``"1"``, ``true`` and 2 are not.
* A field given twice is refused (JSON parsers keep the last one silently,
  which would drop a whole obstacle list).
* A UTF-8 byte-order mark is refused (the file must be plain UTF-8 JSON).
* A start or goal on an obstacle's boundary or the map's border is accepted
  (boundaries are free); one on an edge shared by two abutting obstacles is
  inside the obstacle region and refused.
* A colliding input path raises :class:`PathError` with ``check_input=True``
  (the default). With ``check_input=False`` PTR trusts the input and only
  tests the segments it creates: every output segment is either a new segment
  that passed the exact test or an input segment kept as it was. So a
  colliding segment with no free bypass survives (the collision stays
  visible), and a state in collision that a free shortcut jumps over is
  deleted (the collision is hidden): ``check_input=False`` is for paths the
  caller has already validated.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import pytest
import shapely
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl import cli
from ptr_ompl import (MapError, ParameterError, PathError, PolygonMap, PostTriangularRewiring, PtrOmplError,
                      StateSpaceError, load_map)
from ptr_ompl.adapters import path_from_array, path_to_array
from fuzz.fuzz_postprocessors import is_subsequence

ou.setLogLevel(ou.LogLevel.LOG_ERROR)

SQUARE = [[40, 40], [60, 40], [60, 60], [40, 60]]
GOOD_MAP = {"format": "ptr-ompl-map", "version": 1, "name": "hostile", "width": 100, "height": 100, "step": 30,
            "start": [10, 10], "goal": [90, 90], "obstacles": [SQUARE]}
FILE = "{file}"    # placeholder in message fragments: the map file's name


def with_(**changes):
    """GOOD_MAP with some fields replaced; a value of ``...`` deletes the field."""
    data = dict(GOOD_MAP)
    for key, value in changes.items():
        if value is ...:
            del data[key]
        else:
            data[key] = value
    return data


def json_with(key, literal):
    """GOOD_MAP as JSON text with one field's value replaced by a raw JSON literal."""
    return json.dumps(with_(**{key: "@@"})).replace('"@@"', literal)


@dataclass
class Case:
    """One hostile input: its id, the input, the expected exception (None: accepted), message fragments."""

    id: str
    input: object
    error: type | None
    fragments: tuple = ()
    accepted: object = None          # for accepted inputs: a check of what they mean
    notes: str = ""
    extra: dict = field(default_factory=dict)


# -- map files ---------------------------------------------------------------------------------------

DIRECTORY = object()     # the "file" is a directory
MISSING = object()       # no file at all


def _clockwise_means_the_same(world):
    ccw = PolygonMap.from_dict(GOOD_MAP)
    assert world.obstacles[0].equals(ccw.obstacles[0])
    assert world.to_dict()["obstacles"][0] == SQUARE[::-1]          # kept as given
    assert not world.is_free((50, 50)) and world.is_free((40, 50))
    return True


MAP_FILE_CASES = [
    # files
    Case("missing-file", MISSING, MapError, (FILE, "no such map file")),
    Case("directory", DIRECTORY, MapError, (FILE, "cannot be read", "Is a directory")),
    Case("binary", bytes(range(256)), MapError, (FILE, "cannot be read as UTF-8")),
    Case("utf-16", json.dumps(GOOD_MAP).encode("utf-16"), MapError, (FILE, "cannot be read as UTF-8")),
    Case("utf-8-bom", b"\xef\xbb\xbf" + json.dumps(GOOD_MAP).encode(), MapError, (FILE, "not valid JSON", "BOM")),
    Case("empty", "", MapError, (FILE, "not valid JSON", "line 1 column 1")),
    Case("whitespace-only", "  \n\t\n", MapError, (FILE, "not valid JSON")),
    Case("truncated", json.dumps(GOOD_MAP)[:40], MapError, (FILE, "not valid JSON", "line 1")),
    Case("trailing-garbage", json.dumps(GOOD_MAP) + " ]", MapError, (FILE, "not valid JSON", "Extra data")),
    Case("nul-bytes", b'{"version": \x00 1}', MapError, (FILE, "not valid JSON")),
    Case("deeply-nested-array", "[" * 100_000 + "]" * 100_000, MapError, (FILE, "nested too deeply")),
    Case("deeply-nested-object", '{"a":' * 100_000 + "1" + "}" * 100_000, MapError, (FILE, "nested too deeply")),
    Case("deeply-nested-obstacle", json_with("obstacles", "[" * 3000 + "]" * 3000), MapError,
         (FILE, "nested too deeply")),
    Case("nested-vertex", json_with("obstacles", "[[[[40, 40]], [60, 40], [60, 60]]]"), MapError,
         (FILE, "obstacle 0 vertex 0", "[[40, 40]]", "pair of numbers")),
    # the top level
    Case("top-level-list", "[]", MapError, (FILE, "top level must be a JSON object", "list")),
    Case("top-level-string", '"map"', MapError, (FILE, "top level must be a JSON object", "str")),
    Case("top-level-null", "null", MapError, (FILE, "top level must be a JSON object", "NoneType")),
    # fields
    Case("missing-obstacles", with_(obstacles=...), MapError, (FILE, "missing field(s) 'obstacles'")),
    Case("missing-everything", {}, MapError, (FILE, "missing field(s) 'version', 'width'")),
    Case("misspelled-field", dict(with_(obstacles=...), obstacle=[SQUARE]), MapError,
         (FILE, "missing field(s) 'obstacles'")),
    Case("unknown-field", with_(colour="red"), MapError, (FILE, "unknown field(s) 'colour'", "allowed:")),
    Case("field-twice", json.dumps(GOOD_MAP)[:-1] + ', "obstacles": []}', MapError,
         (FILE, "field 'obstacles' appears twice")),
    Case("other-format", with_(format="svg"), MapError, (FILE, "format 'svg' is not 'ptr-ompl-map'")),
    # versions
    Case("version-2", with_(version=2), MapError, (FILE, "version 2 is not supported", "reads version 1")),
    Case("version-string", with_(version="1"), MapError, (FILE, "version '1' is not supported")),
    Case("version-true", with_(version=True), MapError, (FILE, "version True is not supported")),
    Case("version-null", with_(version=None), MapError, (FILE, "version None is not supported")),
    Case("version-1.0", with_(version=1.0), None, accepted=lambda w: w.to_dict() == square_world().to_dict(),
         notes="1.0 == 1 in JSON's number model"),
    # types
    Case("width-string", with_(width="100"), MapError, (FILE, "width '100' must be a number")),
    Case("width-bool", with_(width=True), MapError, (FILE, "width True must be a number")),
    Case("width-null", with_(width=None), MapError, (FILE, "width None must be a number")),
    Case("start-string", with_(start="10,10"), MapError, (FILE, "start '10,10' must be a pair of numbers")),
    Case("start-one-number", with_(start=[10]), MapError, (FILE, "start [10]", "pair of numbers")),
    Case("start-3d", with_(start=[10, 10, 0]), MapError, (FILE, "start [10, 10, 0]", "pair of numbers")),
    Case("start-object", with_(start={"x": 10, "y": 10}), MapError, (FILE, "start {'x': 10, 'y': 10}", "pair")),
    Case("start-y-string", with_(start=[10, "a"]), MapError, (FILE, "start y 'a' must be a number")),
    Case("obstacles-object", with_(obstacles={}), MapError, (FILE, "obstacles {}", "list of polygons")),
    Case("obstacle-flat-list", with_(obstacles=[[40, 40, 60, 40, 60, 60]]), MapError,
         (FILE, "obstacle 0 vertex 0 40", "pair of numbers")),
    Case("obstacle-object", with_(obstacles=[{"points": SQUARE}]), MapError, (FILE, "obstacle 0", "must have a 'shell'")),
    Case("vertex-3d", with_(obstacles=[[[40, 40, 1], [60, 40, 1], [60, 60, 1]]]), MapError,
         (FILE, "obstacle 0 vertex 0 [40, 40, 1]", "pair")),
    Case("name-number", with_(name=3), MapError, (FILE, "name 3 must be a string")),
    Case("name-lone-surrogate", json_with("name", '"\\ud800"'), MapError, (FILE, "lone surrogate", "Unicode")),
    Case("description-list", with_(description=["a"]), MapError, (FILE, "description ['a'] must be a string")),
    # non-finite and out-of-range numbers
    Case("nan-literal", json_with("width", "NaN"), MapError, (FILE, "NaN is not allowed", "finite")),
    Case("infinity-literal", json_with("height", "Infinity"), MapError, (FILE, "Infinity is not allowed")),
    Case("minus-infinity-vertex", json_with("obstacles", "[[[40, -Infinity], [60, 40], [60, 60]]]"), MapError,
         (FILE, "-Infinity is not allowed")),
    Case("1e400", json_with("width", "1e400"), MapError, (FILE, "width inf must be finite")),
    Case("integer-beyond-float", json_with("goal", "[1" + "0" * 400 + ", 90]"), MapError,
         (FILE, "goal x is too large for a float")),
    Case("integer-beyond-digit-limit", json_with("width", "1" * 5000), MapError,
         (FILE, "not a valid map file", "digits")),
    Case("width-zero", with_(width=0), MapError, (FILE, "size 0.0 x 100.0 must be positive")),
    Case("height-negative", with_(height=-100), MapError, (FILE, "size 100.0 x -100.0 must be positive")),
    Case("width-1e10", with_(width=1e10), MapError, (FILE, "size 1e+10 x 100", "must lie in [1e-06, 1e+09]")),
    Case("width-1e-9", with_(width=1e-9, obstacles=[], start=[0, 10], goal=[0, 90]), MapError,
         (FILE, "size 1e-09 x 100", "must lie in")),
    Case("step-zero", with_(step=0), MapError, (FILE, "step 0.0 must be positive")),
    Case("step-nan", json_with("step", "NaN"), MapError, (FILE, "NaN is not allowed")),
    # polygons
    Case("empty-obstacle", with_(obstacles=[[]]), MapError, (FILE, "obstacle 0 has 0 distinct vertices")),
    Case("two-vertices", with_(obstacles=[[[40, 40], [60, 60]]]), MapError,
         (FILE, "obstacle 0 has 2 distinct vertices", "at least 3")),
    Case("one-vertex-thrice", with_(obstacles=[[[40, 40]] * 3]), MapError, (FILE, "obstacle 0 has 1 distinct")),
    Case("collinear", with_(obstacles=[[[40, 40], [50, 50], [60, 60]]]), MapError,
         (FILE, "obstacle 0 has zero area", "collinear")),
    Case("self-intersecting-bowtie", with_(obstacles=[[[40, 40], [60, 60], [60, 40], [40, 60]]]), MapError,
         (FILE, "obstacle 0 is not a simple polygon", "Self-intersection[50 50]")),
    Case("self-touching-spike", with_(obstacles=[[[40, 40], [60, 40], [60, 60], [50, 40]]]), MapError,
         (FILE, "obstacle 0 is not a simple polygon", "Self-intersection")),
    Case("second-obstacle-bad", with_(obstacles=[SQUARE, [[1, 1], [2, 2]]]), MapError,
         (FILE, "obstacle 1 has 2 distinct")),
    Case("partly-outside", with_(obstacles=[[[90, 40], [110, 40], [110, 60], [90, 60]]]), MapError,
         (FILE, "obstacle 0 extends outside the map [0, 100] x [0, 100]")),
    Case("negative-coordinates", with_(obstacles=[[[-20, 40], [-10, 40], [-10, 60]]]), MapError,
         (FILE, "obstacle 0 extends outside the map")),
    Case("clockwise", with_(obstacles=[SQUARE[::-1]]), None, accepted=_clockwise_means_the_same,
         notes="orientation does not matter; vertices are kept as given"),
    Case("closing-vertex", with_(obstacles=[SQUARE + [SQUARE[0]]]), None,
         accepted=lambda w: len(w.to_dict()["obstacles"][0]) == 4),
    Case("repeated-vertex", with_(obstacles=[[SQUARE[0], SQUARE[1], SQUARE[1], SQUARE[2], SQUARE[3]]]), None,
         accepted=lambda w: w.obstacles[0].area == 400.0),
    Case("touches-the-border", with_(obstacles=[[[0, 40], [20, 40], [20, 60], [0, 60]]]), None,
         accepted=lambda w: not w.is_free((0, 50))),      # the border edge is inside the obstacle region
    Case("no-obstacles", with_(obstacles=[]), None, accepted=lambda w: w.segment_free((0, 0), (100, 100))),
    # start and goal
    Case("start-in-obstacle", with_(start=[50, 50]), MapError, (FILE, "start (50.0, 50.0) lies inside obstacle 0")),
    Case("goal-in-second-obstacle", with_(obstacles=[SQUARE, [[80, 80], [95, 80], [95, 95], [80, 95]]]), MapError,
         (FILE, "goal (90.0, 90.0) lies inside obstacle 1")),
    Case("start-on-shared-edge", with_(obstacles=[[[40, 40], [50, 40], [50, 60], [40, 60]],
                                                  [[50, 40], [60, 40], [60, 60], [50, 60]]], start=[50, 50]),
         MapError, (FILE, "start (50.0, 50.0) lies in the obstacle region")),
    Case("start-outside", with_(start=[-1, 10]), MapError, (FILE, "start (-1.0, 10.0) lies outside the map")),
    Case("goal-outside", with_(goal=[90, 100.5]), MapError, (FILE, "goal (90.0, 100.5) lies outside the map")),
    Case("start-equals-goal", with_(goal=[10, 10]), MapError, (FILE, "start and goal are both (10.0, 10.0)")),
    Case("start-on-boundary", with_(start=[40, 50]), None, accepted=lambda w: w.is_free(w.start)),
    Case("start-on-map-corner", with_(start=[0, 0]), None, accepted=lambda w: w.is_free(w.start)),
]


def _write_case(case, directory):
    path = directory / f"{case.id}.json"
    if case.input is MISSING:
        return path
    if case.input is DIRECTORY:
        path.mkdir()
    elif isinstance(case.input, bytes):
        path.write_bytes(case.input)
    elif isinstance(case.input, str):
        path.write_text(case.input, encoding="utf-8")
    else:
        path.write_text(json.dumps(case.input), encoding="utf-8")
    return path


def _fragments(case, path):
    return [f.replace(FILE, path.name) for f in case.fragments]


@pytest.mark.parametrize("case", MAP_FILE_CASES, ids=lambda c: c.id)
def test_map_file(case, tmp_path):
    path = _write_case(case, tmp_path)
    if case.error is None:
        world = PolygonMap.from_file(path)
        assert bool(case.accepted(world)) is True      # every check returns a bool (or True after its asserts)
        assert load_map(path).to_dict() == world.to_dict()
        return
    with pytest.raises(case.error) as info:
        PolygonMap.from_file(path)
    assert isinstance(info.value, PtrOmplError) and isinstance(info.value, ValueError)
    message = str(info.value)
    for fragment in _fragments(case, path):
        assert fragment in message, f"{fragment!r} not in {message!r}"
    assert "\n" not in message


# -- the command line ----------------------------------------------------------------------------------

def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ptr_ompl", *args], capture_output=True, text=True,
                          timeout=300, cwd=cwd)


def assert_one_line_error(code, stderr, fragments):
    assert code == 2, stderr
    assert "Traceback" not in stderr
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("ptr-ompl")
    for fragment in fragments:
        assert fragment in lines[0], f"{fragment!r} not in {lines[0]!r}"


def _cli_fragments(case, path):
    if case.input is MISSING or case.input is DIRECTORY:
        # load_map looks for a bundled name or an existing file first
        return [path.name, "neither a bundled map", "nor an existing file"]
    return _fragments(case, path)


REFUSED_MAP_FILES = [c for c in MAP_FILE_CASES if c.error is not None]


@pytest.mark.parametrize("case", REFUSED_MAP_FILES, ids=lambda c: c.id)
def test_cli_refuses_bad_map_in_one_line(case, tmp_path, capsys):
    """The whole table through ``cli.main`` in this process (an escaping exception fails the test)."""
    path = _write_case(case, tmp_path)
    code = cli.main(["demo", str(path), "--time-limit", "1"])
    captured = capsys.readouterr()
    assert captured.out == ""
    assert_one_line_error(code, captured.err, _cli_fragments(case, path))


# One case of each kind also through a fresh interpreter, as a user runs it.
SUBPROCESS_IDS = ["missing-file", "binary", "deeply-nested-array", "field-twice", "integer-beyond-digit-limit",
                  "name-lone-surrogate", "self-intersecting-bowtie", "start-on-shared-edge", "width-1e10"]


def test_cli_subprocess_refuses_bad_maps_in_one_line(tmp_path):
    cases = [c for c in REFUSED_MAP_FILES if c.id in SUBPROCESS_IDS]
    assert len(cases) == len(SUBPROCESS_IDS)
    paths = [_write_case(c, tmp_path) for c in cases]
    with ThreadPoolExecutor(max_workers=3) as pool:
        runs = list(pool.map(lambda p: _cli("demo", str(p), "--time-limit", "1"), paths))
    for case, path, run in zip(cases, paths, runs):
        assert_one_line_error(run.returncode, run.stderr, _cli_fragments(case, path))


CLI_CASES = [
    Case("unknown-bundled-name", ["demo", "map9"], MapError, ("map 'map9'", "neither a bundled map", "map1")),
    Case("negative-seed", ["demo", "map1", "--seed", "-1"], ParameterError, ("seed -1", "integer in [0, 4294967294]")),
    Case("seed-beyond-32-bits", ["demo", "map1", "--seed", str(2**64)], ParameterError,
         (str(2**64), "[0, 4294967294]")),
    Case("seed-not-integer", ["demo", "map1", "--seed", "1.5"], SystemExit, ("--seed", "invalid int value: '1.5'")),
    Case("time-limit-nan", ["demo", "map1", "--time-limit", "nan"], SystemExit, ("time limit 'nan'", "finite")),
    Case("time-limit-inf", ["demo", "map1", "--time-limit", "inf"], SystemExit, ("time limit 'inf'",)),
    Case("time-limit-zero", ["demo", "map1", "--time-limit", "0"], SystemExit, ("time limit '0'", "> 0")),
    Case("time-limit-negative", ["demo", "map1", "--time-limit", "-3"], SystemExit, ("time limit '-3'",)),
    Case("time-limit-word", ["demo", "map1", "--time-limit", "soon"], SystemExit, ("time limit 'soon'",)),
    Case("unknown-command", ["plan"], SystemExit, ("invalid choice: 'plan'",)),
    Case("extra-argument", ["demo", "map1", "map2"], SystemExit, ("unrecognized arguments: map2",)),
]


@pytest.mark.parametrize("case", CLI_CASES, ids=lambda c: c.id)
def test_cli_refuses_bad_arguments_in_one_line(case, capsys):
    """argparse refuses malformed arguments (SystemExit); the library refuses bad values (a PtrOmplError)."""
    if case.error is SystemExit:
        with pytest.raises(SystemExit) as info:
            cli.main(case.input)
        code = info.value.code
    else:
        code = cli.main(case.input)
    assert_one_line_error(code, capsys.readouterr().err, case.fragments)


def test_cli_subprocess_refuses_bad_arguments_in_one_line():
    cases = [c for c in CLI_CASES if c.id in ("seed-beyond-32-bits", "time-limit-nan", "unknown-command")]
    with ThreadPoolExecutor(max_workers=3) as pool:
        runs = list(pool.map(lambda c: _cli(*c.input), cases))
    for case, run in zip(cases, runs):
        assert_one_line_error(run.returncode, run.stderr, case.fragments)


def test_cli_unsolvable_map_says_so_on_stdout_with_exit_1(tmp_path):
    """A valid map whose goal is walled off is not a usage error: exit 1, the reason on stdout."""
    path = tmp_path / "walled.json"
    path.write_text(json.dumps(with_(obstacles=[[[0, 50], [100, 50], [100, 55], [0, 55]]])), encoding="utf-8")
    run = _cli("demo", str(path), "--time-limit", "0.3")
    assert run.returncode == 1
    assert "Traceback" not in run.stderr
    assert "RRT found no exact solution in 0.3 s" in run.stdout


# -- constructing maps from Python ----------------------------------------------------------------------

API_MAP_CASES = [
    Case("polygon-with-hole", dict(obstacles=[shapely.Polygon([(20, 20), (80, 20), (80, 80), (20, 80)],
                                                             [[(30, 30), (70, 30), (70, 70), (30, 70)]])]),
         None, accepted=lambda w: w.is_free((50, 50)) and not w.is_free((25, 50))),
    Case("multipolygon", dict(obstacles=[shapely.MultiPolygon([shapely.box(40, 40, 50, 50)])]), MapError,
         ("obstacle 0 is a MultiPolygon", "must be Polygons")),
    Case("obstacles-string", dict(obstacles="square"), MapError, ("obstacles 'square' must be a list of polygons",)),
    Case("numpy-nan-width", dict(width=np.float64("nan")), MapError, ("width nan must be finite",)),
    Case("nan-vertex", dict(obstacles=[[(40, 40), (60, math.nan), (60, 60)]]), MapError,
         ("obstacle 0 vertex 1 y nan must be finite",)),
    Case("numpy-start", dict(start=np.array([10.0, 10.0])), None, accepted=lambda w: w.start == (10.0, 10.0)),
]


@pytest.mark.parametrize("case", API_MAP_CASES, ids=lambda c: c.id)
def test_map_from_python(case):
    kwargs = dict(width=100, height=100, obstacles=[SQUARE], start=(10, 10), goal=(90, 90), name="api")
    kwargs.update(case.input)
    args = [kwargs.pop(k) for k in ("width", "height", "obstacles", "start", "goal")]
    if case.error is None:
        assert case.accepted(PolygonMap(*args, **kwargs))
        return
    with pytest.raises(case.error) as info:
        PolygonMap(*args, **kwargs)
    for fragment in case.fragments:
        assert fragment in str(info.value)


@pytest.mark.parametrize("value, fragment", [(3, "map 3 must be a bundled map name or a file path"),
                                             (None, "map None must be")])
def test_load_map_refuses_other_types(value, fragment):
    with pytest.raises(MapError, match=fragment):
        load_map(value)


# -- paths given to PTR -------------------------------------------------------------------------------------

def square_world():
    return PolygonMap.from_dict(GOOD_MAP)


def _space_information(space_factory, dim, *, setup=True):
    space = space_factory()
    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(0.0)
    bounds.setHigh(100.0)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda state: True)
    if setup:
        si.setup()
    return si


def se2_path(_si):
    si = _space_information(ob.SE2StateSpace, 2)
    path = og.PathGeometric(si)
    state = si.allocState()
    for x in (10.0, 50.0, 90.0):
        state.setX(x)
        state.setY(10.0)
        state.setYaw(0.0)
        path.append(state)
    return path


def real_vector_path(dim, points, *, setup=True):
    def build(_si):
        return path_from_array(_space_information(lambda: ob.RealVectorStateSpace(dim), dim, setup=setup), points)
    return build


def points(*xy):
    return lambda si: path_from_array(si, xy)


def hundred_thousand_states(si):
    """A dense valid zig-zag under the square (y in [5, 15]) from (10, 10) to (90, 10)."""
    x = np.linspace(10.0, 90.0, 100_000)
    y = 10.0 + 5.0 * np.sin(x * 7.0)
    y[0] = y[-1] = 10.0
    return path_from_array(si, np.column_stack([x, y]))


def kept_as_is(before, after, changed):
    return not changed and after.tolist() == before.tolist()


def valid_subsequence(world):
    def check(before, after, changed):
        return (world.path_free(after) and is_subsequence(after.tolist(), before.tolist())
                and after[0].tolist() == before[0].tolist() and after[-1].tolist() == before[-1].tolist())
    return check


def only_checked_or_input_segments(world):
    """check_input=False: each output segment passed the exact test or is an input segment kept as it was."""
    def check(before, after, changed):
        inputs = {(tuple(a), tuple(b)) for a, b in zip(before.tolist(), before.tolist()[1:])}
        return all(world.segment_free(a, b) or (tuple(a), tuple(b)) in inputs
                   for a, b in zip(after.tolist(), after.tolist()[1:]))
    return check


def _no_duplicates(before, after, changed):
    return changed and after.tolist() == [[10, 10], [90, 10]]


def _collision_hidden(before, after, changed):
    world = square_world()
    return changed and not world.path_free(before) and world.path_free(after) and [50, 50] not in after.tolist()


def _collision_kept(before, after, changed):
    world = square_world()
    return not world.path_free(after) and [10, 10] in after.tolist()


PATH_CASES = [
    Case("no-states", points(), PathError, ("the path has 0 state(s)", "at least a start and a goal")),
    Case("one-state", points((10, 10)), PathError, ("the path has 1 state(s)",)),
    Case("one-state-unchecked", points((10, 10)), PathError, ("1 state(s)",), extra={"check_input": False}),
    Case("two-states", points((10, 10), (90, 10)), None, accepted=kept_as_is),
    Case("two-states-colliding", points((10, 10), (90, 90)), PathError,
         ("segment 0 of the input path", "collides", "hide the collision")),
    Case("two-states-colliding-unchecked", points((10, 10), (90, 90)), None, accepted=kept_as_is,
         notes="nothing to delete: the colliding segment is returned as it came", extra={"check_input": False}),
    Case("duplicate-consecutive", points((10, 10), (10, 10), (10, 10), (90, 10), (90, 10)), None,
         accepted=_no_duplicates),
    Case("all-states-equal", points((10, 10), (10, 10), (10, 10)), None,
         accepted=lambda b, a, changed: changed and a.tolist() == [[10, 10], [10, 10]]),
    Case("state-in-obstacle", points((10, 10), (50, 50), (90, 10)), PathError,
         ("state 1 of the input path", "50.0", "in collision")),
    Case("state-in-obstacle-unchecked", points((10, 10), (50, 50), (90, 10)), None, accepted=_collision_hidden,
         notes="PTR deletes the colliding state: the collision is hidden", extra={"check_input": False}),
    Case("segment-through-obstacle-unchecked", points((10, 10), (90, 90), (95, 95)), None,
         accepted=_collision_kept, notes="no free bypass: the colliding segment stays", extra={"check_input": False}),
    Case("segment-through-obstacle", points((10, 10), (30, 50), (70, 50), (90, 90)), PathError,
         ("segment 1 of the input path", "collides")),
    Case("state-outside-map", points((10, 10), (-5, 50), (10, 90)), PathError, ("state 1", "in collision")),
    Case("nan-state", points((10, 10), (math.nan, 50), (90, 90)), PathError,
         ("state 1 of the path has a NaN or infinite value",)),
    Case("nan-state-unchecked", points((10, 10), (math.nan, 50), (90, 90)), PathError, ("state 1", "NaN"),
         extra={"check_input": False}),
    Case("infinite-state", points((10, 10), (50, math.inf), (90, 90)), PathError, ("state 1", "infinite")),
    Case("se2-path", se2_path, PathError, ("3 coordinate(s)", "dimension 2", "same SpaceInformation")),
    Case("r3-path", real_vector_path(3, [(10, 10, 0), (10, 50, 0), (10, 90, 0)]), PathError,
         ("the path's states have 3 coordinate(s)", "dimension 2")),
    Case("r1-path", real_vector_path(1, [(10,), (50,), (90,)]), PathError, ("1 coordinate(s)", "dimension 2")),
    Case("r3-path-space-not-set-up", real_vector_path(3, [(10, 10, 0), (10, 50, 30), (10, 90, 0)], setup=False),
         PathError, ("measures", "in its own space", "same SpaceInformation")),
    Case("none-no-solution", lambda si: None, PathError, ("NoneType", "not an og.PathGeometric", "no solution")),
    Case("list-of-points", lambda si: [(10, 10), (90, 10)], PathError, ("the path is a list",)),
    Case("100000-states", hundred_thousand_states, None, accepted=lambda b, a, c: c and len(a) < 100 and
         valid_subsequence(square_world())(b, a, c)),
]


@pytest.mark.parametrize("case", PATH_CASES, ids=lambda c: c.id)
def test_path(case):
    world = square_world()
    si = world.simple_setup().getSpaceInformation()
    path = case.input(si)
    ptr = PostTriangularRewiring(si, **case.extra)
    if case.error is not None:
        with pytest.raises(case.error) as info:
            ptr.rewire(path)
        for fragment in case.fragments:
            assert fragment in str(info.value), f"{fragment!r} not in {info.value}"
        return
    before = path_to_array(path)
    changed = ptr.rewire(path)
    after = path_to_array(path)
    assert case.accepted(before, after, changed)
    if case.extra.get("check_input", True):
        assert valid_subsequence(world)(before, after, changed)
    else:
        assert only_checked_or_input_segments(world)(before, after, changed)


def test_generic_space_colliding_path_is_refused():
    """Without a PolygonMap (a plain validity callback) the check goes through si.checkMotion."""
    si = _space_information(lambda: ob.RealVectorStateSpace(2), 2, setup=False)
    si.setStateValidityChecker(lambda s: not (40 < s[0] < 60 and 40 < s[1] < 60))
    si.setup()
    with pytest.raises(PathError, match="motion 0 -> 1 of the input path is invalid"):
        PostTriangularRewiring(si).rewire(path_from_array(si, [(10, 10), (90, 90), (95, 95)]))
    with pytest.raises(PathError, match="state 1 of the input path is invalid"):
        PostTriangularRewiring(si).rewire(path_from_array(si, [(10, 10), (50, 50), (95, 95)]))


OPTION_CASES = [
    Case("clearance-negative", {"clearance": -1}, ParameterError, ("clearance -1", ">= 0")),
    Case("clearance-nan", {"clearance": math.nan}, ParameterError, ("clearance nan", "finite")),
    Case("clearance-string", {"clearance": "1"}, ParameterError, ("clearance '1'", "real number")),
    Case("clearance-bool", {"clearance": True}, ParameterError, ("clearance True",)),
]


@pytest.mark.parametrize("case", OPTION_CASES, ids=lambda c: c.id)
def test_bad_options(case):
    si = square_world().simple_setup().getSpaceInformation()
    with pytest.raises(case.error) as info:
        PostTriangularRewiring(si, **case.input)
    for fragment in case.fragments:
        assert fragment in str(info.value)


def test_simple_setup_instead_of_si_is_refused():
    ss = square_world().simple_setup()
    with pytest.raises(StateSpaceError, match="not SimpleSetup.*ss.getSpaceInformation"):
        PostTriangularRewiring(ss)


def test_clearance_on_a_space_without_polygon_map_is_refused():
    si = _space_information(ob.SE2StateSpace, 2)
    with pytest.raises(StateSpaceError, match="clearance 1 is honoured exactly only when si comes from a PolygonMap"):
        PostTriangularRewiring(si, clearance=1.0)
