"""A catalogue of hostile inputs and what ptr_ompl does with each: it reads as documentation.

Three tables, each a list of cases ``(id, input, expected exception, message fragments)``:

* ``MAP_FILE_CASES``: map files as a user may write them by hand. Every one
  that is refused raises :class:`MapError` whose message names the file, the
  offending value and the rule; ``ptr-ompl demo FILE`` then prints that
  message as one line on stderr and exits with status 2, never a traceback.
  Cases with ``None`` as the exception are accepted, and their row says what
  they mean (``accepted`` checks it).
* ``IMAGE_CASES``: image maps: bare PGM/PPM/PNG images (corrupt, truncated, empty, the wrong
  format, 16-bit, headers announcing more than ``MAX_PIXELS``), ROS map_server YAML (not a
  mapping, missing or bad fields, YAML bombs) and JSON image sources; each through ``load_map``
  and through ``ptr-ompl convert`` (which loads as ``demo`` does, without planning).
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
from worlds import bounded_si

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


# -- image maps: bare images, ROS map_server YAML, JSON image sources ---------------------------------
#
# Decisions recorded here (each row tests it):
#
# * An image above MAX_PIXELS (25 million) is refused from its header, before decoding: a 40-byte
#   PGM that announces 100000 x 100000 pixels is a MapError at once, never a MemoryError.
# * A ROS YAML above MAX_YAML_BYTES (64 KiB) is refused before parsing (PyYAML's pure-Python
#   parser takes seconds on larger hostile files); values quoted in messages are abridged, so a
#   billion-laughs alias is refused in milliseconds. An alias that is never used costs nothing.
# * Fields of a ROS YAML that ptr_ompl does not know are ignored, as map_server ignores them; a
#   field given twice keeps the last value (PyYAML's rule; unlike a JSON map file, which refuses it).
# * ``5e-2`` and ``1e-05`` (no dot) are numbers, as map_server's yaml-cpp reads them (PyYAML alone
#   follows YAML 1.1 and would make them strings); a quoted ``'0.05'`` is a string and refused.
# * A start or goal on the edge between an occupied and a free pixel is free (boundaries are free).
# * A JSON file without ``"image"`` is a polygon map file and is told so (missing width, ...).

IMAGE_GRID = np.array([[0, 0, 0, 0, 0, 0],
                       [0, 1, 1, 0, 0, 0],
                       [0, 1, 0, 0, 1, 0],
                       [0, 0, 0, 1, 0, 0]], dtype=bool)     # 6 x 4; (row 2, column 1) is occupied
IMAGE_QUERY = {"start": (0.5, 0.5), "goal": (5.5, 3.5)}     # free in the bare image and in the YAML


def pgm(grid=IMAGE_GRID):
    """A binary PGM (P5) of a boolean grid: occupied black, free white."""
    values = np.where(np.asarray(grid, dtype=bool), 0, 255).astype(np.uint8)
    return f"P5\n{values.shape[1]} {values.shape[0]}\n255\n".encode() + values.tobytes()


def png(array):
    """PNG bytes of a uint8 array (H x W or H x W x C), written by Pillow."""
    import io

    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.asarray(array, dtype=np.uint8)).save(buffer, format="PNG")
    return buffer.getvalue()


def _png_chunk(kind, data):
    import struct
    import zlib

    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_header_only(width, height, depth=8):
    """A PNG with an IHDR announcing ``width x height`` grey pixels of ``depth`` bits and no pixel data."""
    import struct

    ihdr = struct.pack(">IIBBBBB", width, height, depth, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", ihdr) + _png_chunk(b"IEND", b"")


def ros_yaml(**fields):
    """A map_server YAML naming ok.pgm at 1 m per pixel; ``field=...`` deletes a field."""
    data = {"image": "ok.pgm", "resolution": 1.0, "origin": [0.0, 0.0, 0.0], "negate": 0,
            "occupied_thresh": 0.65, "free_thresh": 0.196}
    for key, value in fields.items():
        if value is ...:
            del data[key]
        else:
            data[key] = value
    return "".join(f"{key}: {json.dumps(value)}\n" for key, value in data.items())   # JSON values are YAML


def image_source(**fields):
    """A JSON image source naming ok.pgm; ``field=...`` deletes a field."""
    data = {"format": "ptr-ompl-map", "version": 1, "image": "ok.pgm", "start": [0.5, 0.5], "goal": [5.5, 3.5]}
    for key, value in fields.items():
        if value is ...:
            del data[key]
        else:
            data[key] = value
    return json.dumps(data)


TRUNCATED_PNG = png(np.random.default_rng(0).integers(0, 255, (200, 200)))
TRUNCATED_PNG = TRUNCATED_PNG[: len(TRUNCATED_PNG) // 2]
BILLION_LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join(['*' + a] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi"))   # *i: 9**9 items
UNKNOWN_CELL = np.where(IMAGE_GRID, 0, 254).astype(np.uint8)
UNKNOWN_CELL[0, 3] = 205                                    # unknown in map_server's trinary rule


def _unknown_is_occupied(world):
    return not world.is_free((3.5, 3.5)) and world.is_free((2.5, 3.5))


def _grid_as_drawn(world):
    """The bare image in pixel units: pixel (r, c) is [c, c+1] x [r, r+1]."""
    return (world.bounds == (0.0, 0.0, 6.0, 4.0) and not world.is_free((2.5, 1.5)) and world.is_free((2.5, 2.5))
            and world.pinches == ((4.0, 3.0),))


def _yaml_flipped(world):
    """The ROS YAML: y up, row 0 at the top, so pixel (r, c) is [c, c+1] x [3-r, 4-r] (the bare image flipped)."""
    return (world.bounds == (0.0, 0.0, 6.0, 4.0) and not world.is_free((2.5, 2.5)) and world.is_free((2.5, 1.5))
            and world.pinches == ((4.0, 1.0),))


def image_case(id, files, error, fragments=(), *, open=None, query=IMAGE_QUERY, accepted=None, notes="",
               loader=None, cli=True, cli_fragments=None):
    """A row of IMAGE_CASES: ``files`` (name -> bytes or text) are written beside ok.pgm; the first is loaded."""
    return Case(id, files, error, fragments, accepted=accepted, notes=notes,
                extra={"open": open or next(iter(files)), "query": query, "loader": loader, "cli": cli,
                       "cli_fragments": cli_fragments})


IMAGE_CASES = [
    # bare images: files and formats
    image_case("image-empty", {"e.png": b""}, MapError, (FILE, "the image file is empty")),
    image_case("image-missing", {}, MapError, (FILE, "no such image file"), open="nope.pgm"),
    image_case("image-directory", {"d.pgm": DIRECTORY}, MapError, (FILE, "no such image file")),
    image_case("png-corrupt", {"c.png": b"\x89PNG\r\n\x1a\nnot really"}, MapError, (FILE, "not a readable PNG")),
    image_case("png-truncated", {"t.png": TRUNCATED_PNG}, MapError, (FILE, "corrupt or truncated")),
    image_case("png-bit-flip-in-data", {"f.png": TRUNCATED_PNG[:60] + bytes([TRUNCATED_PNG[60] ^ 0x10])
                                        + TRUNCATED_PNG[61:]}, MapError, (FILE,)),
    image_case("png-named-pgm", {"p.pgm": png(np.full((4, 6), 255))}, MapError,
               (FILE, "not a readable PGM image", "cannot identify")),
    image_case("pgm-named-png", {"p.png": pgm()}, MapError, (FILE, "not a readable PNG image")),
    image_case("pgm-header-only", {"h.pgm": b"P5"}, MapError, (FILE, "not a readable PGM image", "EOF")),
    image_case("pgm-pixels-truncated", {"t.pgm": pgm()[:-5]}, MapError, (FILE, "corrupt or truncated")),
    image_case("pgm-maxval-0", {"m.pgm": b"P5 6 4 0\n" + bytes(24)}, MapError, (FILE, "maxval")),
    image_case("pgm-16-bit", {"s.pgm": b"P5 6 4 65535\n" + b"\xff" * 48}, MapError,
               (FILE, "image mode 'I' is not supported", "8-bit images only")),
    image_case("png-16-bit", {"s.png": png_header_only(6, 4, depth=16)}, MapError,
               (FILE, "image mode 'I;16' is not supported")),
    image_case("pgm-ascii-p2", {"a.pgm": b"P2 6 4 255\n" + b"255 " * 24}, None, accepted=lambda w: len(w.obstacles) == 0,
               notes="plain (ASCII) PGM is PGM"),
    image_case("ppm-in-pgm-file", {"c.pgm": b"P6 6 4 255\n" + b"\xff" * 72}, None,
               accepted=lambda w: len(w.obstacles) == 0, notes="the .pgm/.ppm reader takes every PNM variant"),
    image_case("unsupported-bmp", {"x.bmp": b"BM"}, MapError, (FILE, "unsupported map format '.bmp'", "supported: .json")),
    # bare images: size limits (refused from the header, before decoding: never a MemoryError)
    image_case("pgm-100000-squared-header", {"big.pgm": b"P5 100000 100000 255\n\x00\x00"}, MapError,
               (FILE, "limit of 25000000 pixels", "before decoding")),
    image_case("pgm-one-side-over-limit", {"big.pgm": f"P5\n{int(25_000_000 ** 0.5) + 1} {int(25_000_000 ** 0.5) + 1}"
                                                      f"\n255\n".encode()}, MapError,
               (FILE, "5001 x 5001 = 25010001 pixels", "limit", "before decoding")),
    image_case("pgm-one-row-over-limit", {"row.pgm": b"P5 25000001 1 255\n" + bytes(10)}, MapError,
               (FILE, "25000001 x 1", "before decoding")),
    image_case("png-100000-squared-ihdr", {"big.png": png_header_only(100_000, 100_000)}, MapError,
               (FILE, "limit of 25000000 pixels", "before decoding")),
    image_case("pgm-size-digits-overflow", {"d.pgm": b"P5 99999999999999999999 1 255\n"}, MapError,
               (FILE, "not a readable PGM image", "Token too long")),
    # bare images: contents, start and goal
    image_case("all-occupied", {"full.pgm": pgm(np.ones((3, 3), bool))}, MapError,
               (FILE, "every cell of the 3 x 3 image is occupied")),
    image_case("start-outside", {"ok.pgm": pgm()}, MapError, (FILE, "start (-1, 0.5) lies outside the map [0, 6]"),
               query={"start": (-1, 0.5), "goal": (5.5, 3.5)}),
    image_case("goal-occupied", {"ok.pgm": pgm()}, MapError,
               (FILE, "goal (1.5, 2.5) lies in occupied cell (row 2, column 1)"),
               query={"start": (0.5, 0.5), "goal": (1.5, 2.5)}),
    image_case("start-equals-goal", {"ok.pgm": pgm()}, MapError, (FILE, "start and goal are both (0.5, 0.5)"),
               query={"start": (0.5, 0.5), "goal": (0.5, 0.5)}),
    image_case("start-on-occupied-pixel-edge", {"ok.pgm": pgm()}, None, query={"start": (1.0, 2.5), "goal": (5.5, 3.5)},
               accepted=lambda w: w.is_free((1.0, 2.5)) and not w.is_free((1.01, 2.5)),
               notes="the edge between a free and an occupied pixel is free"),
    image_case("start-on-map-corner", {"ok.pgm": pgm()}, None, query={"start": (0, 0), "goal": (6, 4)},
               accepted=lambda w: w.is_free(w.start) and w.is_free(w.goal)),
    image_case("start-nan", {"ok.pgm": pgm()}, MapError, (FILE, "start x nan must be finite"),
               query={"start": (math.nan, 0.5), "goal": (5.5, 3.5)}, cli=False,
               notes="the CLI refuses a NaN coordinate itself (argparse)"),
    image_case("start-three-numbers", {"ok.pgm": pgm()}, MapError, (FILE, "start (1, 2, 3) must be a pair"),
               query={"start": (1, 2, 3), "goal": (5.5, 3.5)}, cli=False),
    image_case("bare-image", {"ok.png": png(np.where(IMAGE_GRID, 0, 255))}, None, accepted=_grid_as_drawn),
    # ROS map_server YAML: the file
    image_case("yaml-list", {"a.yaml": "- 1\n- 2\n"}, MapError, (FILE, "must be a mapping of fields, not list")),
    image_case("yaml-empty", {"e.yaml": ""}, MapError, (FILE, "must be a mapping of fields, not NoneType")),
    image_case("yaml-set", {"s.yaml": "!!set {a, b}\n"}, MapError, (FILE, "mapping of fields, not set")),
    image_case("yaml-syntax", {"s.yaml": "image: [ok.pgm\n"}, MapError, (FILE, "not valid YAML")),
    image_case("yaml-two-documents", {"s.yaml": ros_yaml() + "---\nimage: x.pgm\n"}, MapError,
               (FILE, "not valid YAML", "single document")),
    image_case("yaml-python-tag", {"p.yaml": "image: !!python/object/apply:os.system [echo hi]\nresolution: 1.0\n"},
               MapError, (FILE, "not valid YAML", "could not determine a constructor"),
               notes="safe_load: no object is built, no code runs"),
    image_case("yaml-binary", {"b.yaml": bytes(range(256))}, MapError, (FILE, "cannot be read as UTF-8")),
    image_case("yaml-utf-16", {"u.yaml": ros_yaml().encode("utf-16")}, MapError, (FILE, "cannot be read as UTF-8")),
    image_case("yaml-missing", {}, MapError, (FILE, "no such map file"), open="nope.yaml"),
    image_case("yaml-above-size-limit", {"big.yaml": ros_yaml() + "# " + "x" * 70_000 + "\n"}, MapError,
               (FILE, "above the limit of 65536", "before parsing")),
    image_case("yaml-deeply-nested", {"n.yaml": "a: " + "[" * 3000 + "]" * 3000 + "\n" + ros_yaml()}, MapError,
               (FILE, "nested too deeply"), cli=False, notes="about 2 s in PyYAML: through the API only"),
    image_case("yaml-billion-laughs-unused", {"l.yaml": BILLION_LAUGHS + ros_yaml()}, None, accepted=_yaml_flipped,
               notes="aliases share one list: a billion laughs costs nothing until something walks it"),
    image_case("yaml-billion-laughs-as-origin", {"l.yaml": BILLION_LAUGHS + ros_yaml(origin=...) + "origin: *i\n"},
               MapError, (FILE, "origin [[[...], [...], [...], [...], ...]", "must be [x, y, yaw]"),
               notes="the message quotes the value abridged (a full repr took 150 s)"),
    image_case("yaml-billion-laughs-as-mode", {"l.yaml": BILLION_LAUGHS + ros_yaml() + "mode: *i\n"}, MapError,
               (FILE, "mode [[[...]", "is not supported")),
    image_case("yaml-recursive-alias", {"r.yaml": ros_yaml(negate=...) + "negate: &n [*n]\n"}, MapError,
               (FILE, "negate [[[...]]] must be 0 or 1")),
    image_case("yaml-integer-5000-digits", {"d.yaml": ros_yaml(resolution=...) + "resolution: " + "1" * 5000 + "\n"},
               MapError, (FILE, "not a valid map YAML", "4300 digits")),
    # ROS map_server YAML: the fields
    image_case("yaml-no-image", {"b.yaml": ros_yaml(image=...)}, MapError, (FILE, "missing field(s) 'image'")),
    image_case("yaml-no-resolution", {"b.yaml": ros_yaml(resolution=...)}, MapError,
               (FILE, "missing field(s) 'resolution'")),
    image_case("yaml-image-list", {"b.yaml": ros_yaml(image=["ok.pgm"])}, MapError,
               (FILE, "image ['ok.pgm'] must be a file name")),
    image_case("yaml-image-missing", {"b.yaml": ros_yaml(image="nope.pgm")}, MapError, ("nope.pgm", "no such image file")),
    image_case("yaml-image-is-yaml", {"b.yaml": ros_yaml(image="b.yaml")}, MapError,
               ("b.yaml", "unsupported image format '.yaml'")),
    image_case("yaml-image-bmp", {"b.yaml": ros_yaml(image="x.bmp"), "x.bmp": b"BM"}, MapError,
               ("x.bmp", "unsupported image format '.bmp'", "supported: .pgm, .ppm, .png")),
    image_case("resolution-zero", {"r.yaml": ros_yaml(resolution=0)}, MapError, (FILE, "resolution 0.0 must be > 0")),
    image_case("resolution-negative", {"r.yaml": ros_yaml(resolution=-1)}, MapError, (FILE, "resolution -1.0 must be > 0")),
    image_case("resolution-nan", {"r.yaml": ros_yaml(resolution=...) + "resolution: .nan\n"}, MapError,
               (FILE, "resolution nan must be finite")),
    image_case("resolution-inf", {"r.yaml": ros_yaml(resolution=...) + "resolution: .inf\n"}, MapError,
               (FILE, "resolution inf must be finite")),
    image_case("resolution-string", {"r.yaml": ros_yaml(resolution="0.05")}, MapError,
               (FILE, "resolution '0.05' must be a number")),
    image_case("resolution-400-digits", {"r.yaml": ros_yaml(resolution=int("9" * 400))}, MapError,
               (FILE, "resolution is too large for a float")),
    image_case("resolution-exponent-without-dot", {"r.yaml": ros_yaml(resolution=..., origin=...)
                                                   + "resolution: 5e-2\norigin: [0, 1e-05, 0]\n"}, None,
               query={"start": (0.025, 0.025), "goal": (0.275, 0.175)},
               accepted=lambda w: w.bounds == pytest.approx((0, 1e-05, 0.3, 0.20001)),
               notes="found by the YAML fuzz: Python writes 0.00001 as 1e-05"),
    image_case("origin-yaw", {"o.yaml": ros_yaml(origin=[0, 0, 0.5])}, MapError, (FILE, "origin yaw 0.5", "yaw must be 0")),
    image_case("origin-one-number", {"o.yaml": ros_yaml(origin=[0])}, MapError, (FILE, "origin [0] must be [x, y, yaw]")),
    image_case("origin-nan", {"o.yaml": ros_yaml(origin=...) + "origin: [.nan, 0, 0]\n"}, MapError,
               (FILE, "origin x nan must be finite")),
    image_case("negate-2", {"n.yaml": ros_yaml(negate=2)}, MapError, (FILE, "negate 2 must be 0 or 1")),
    image_case("negate-half", {"n.yaml": ros_yaml(negate=0.5)}, MapError, (FILE, "negate 0.5 must be 0 or 1")),
    image_case("occupied-thresh-above-1", {"t.yaml": ros_yaml(occupied_thresh=1.5)}, MapError,
               (FILE, "occupied_thresh 1.5 must lie in [0, 1]")),
    image_case("free-thresh-negative", {"t.yaml": ros_yaml(free_thresh=-0.1)}, MapError,
               (FILE, "free_thresh -0.1 must lie in [0, 1]")),
    image_case("free-thresh-nan", {"t.yaml": ros_yaml(free_thresh=...) + "free_thresh: .nan\n"}, MapError,
               (FILE, "free_thresh nan must be finite")),
    image_case("thresholds-equal", {"t.yaml": ros_yaml(occupied_thresh=0.3, free_thresh=0.3)}, MapError,
               (FILE, "free_thresh 0.3 must be below occupied_thresh 0.3")),
    image_case("mode-raw", {"m.yaml": ros_yaml(mode="raw")}, MapError, (FILE, "mode 'raw' is not supported")),
    image_case("mode-number", {"m.yaml": ros_yaml(mode=3)}, MapError, (FILE, "mode 3 is not supported")),
    image_case("yaml-unknown-field", {"u.yaml": ros_yaml(colour="red")}, None, accepted=_yaml_flipped,
               notes="map_server ignores fields it does not know; so does ptr_ompl"),
    image_case("yaml-field-twice", {"u.yaml": ros_yaml() + "image: nope.pgm\n"}, MapError,
               ("nope.pgm", "no such image file"), notes="the last one wins (PyYAML), unlike a JSON map file"),
    image_case("yaml-unknown-cell-occupied", {"k.yaml": ros_yaml(image="k.pgm"), "k.pgm": b"P5\n6 4\n255\n" + UNKNOWN_CELL.tobytes()}, None,
               accepted=_unknown_is_occupied, query={"start": (0.5, 0.5), "goal": (5.5, 0.5)}),
    image_case("yaml", {"m.yaml": ros_yaml()}, None, accepted=_yaml_flipped),
    # JSON image sources
    image_case("source-no-image", {"s.json": image_source(image=...)}, MapError,
               (FILE, "missing field(s) 'width', 'height', 'obstacles'"), query=None,
               notes="without 'image' the file is a polygon map file"),
    image_case("source-no-start", {"s.json": image_source(start=...)}, MapError, (FILE, "missing field(s) 'start'"),
               query=None),
    image_case("source-no-goal", {"s.json": image_source(goal=...)}, MapError, (FILE, "missing field(s) 'goal'"),
               query=None),
    image_case("source-absolute-image", {"s.json": image_source(image="/etc/ok.pgm")}, MapError,
               (FILE, "image '/etc/ok.pgm' must be a path relative to the map file's folder"), query=None),
    image_case("source-image-number", {"s.json": image_source(image=3)}, MapError, (FILE, "image 3 must be a path"),
               query=None),
    image_case("source-unknown-field", {"s.json": image_source(colour="red")}, MapError,
               (FILE, "unknown field(s) 'colour' for an image source", "allowed:"), query=None),
    image_case("source-image-missing", {"s.json": image_source(image="nope.pgm")}, MapError,
               ("nope.pgm", "no such image file"), query=None),
    image_case("source-image-bmp", {"s.json": image_source(image="x.bmp"), "x.bmp": b"BM"}, MapError,
               ("x.bmp", "unsupported map format '.bmp'"), query=None),
    image_case("source-unknown-free-string", {"s.json": image_source(unknown_free="yes")}, MapError,
               (FILE, "unknown_free 'yes' must be true or false"), query=None),
    image_case("source-unknown-free-1", {"s.json": image_source(unknown_free=1)}, MapError,
               (FILE, "unknown_free 1 must be true or false"), query=None),
    image_case("source-version-2", {"s.json": image_source(version=2)}, MapError, (FILE, "version 2 is not supported"),
               query=None),
    image_case("source-start-occupied", {"s.json": image_source(start=[1.5, 2.5])}, MapError,
               ("ok.pgm", "start (1.5, 2.5) lies in occupied cell (row 2, column 1)"), query=None),
    image_case("source-names-bad-yaml", {"s.json": image_source(image="m.yaml"), "m.yaml": ros_yaml(mode="raw")},
               MapError, ("m.yaml", "mode 'raw' is not supported"), query=None),
    image_case("source", {"s.json": image_source(step=0.5)}, None, query=None,
               accepted=lambda w: _grid_as_drawn(w) and w.step == 0.5 and w.name == "s"),
    image_case("source-unknown-free", {"s.json": image_source(image="k.yaml", unknown_free=True, goal=[5.5, 0.5]),
                                       "k.yaml": ros_yaml(image="k.pgm"),
                                       "k.pgm": b"P5\n6 4\n255\n" + UNKNOWN_CELL.tobytes()}, None, query=None,
               accepted=lambda w: w.is_free((3.5, 3.5))),
]


def _write_image_case(case, directory):
    (directory / "ok.pgm").write_bytes(pgm())
    for name, content in case.input.items():
        path = directory / name
        if content is DIRECTORY:
            path.mkdir()
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    return directory / case.extra["open"]


def _image_fragments(fragments, path):
    return [f.replace(FILE, path.name) for f in fragments]


@pytest.mark.parametrize("case", IMAGE_CASES, ids=lambda c: c.id)
def test_image_map(case, tmp_path):
    path = _write_image_case(case, tmp_path)
    query = case.extra["query"] or {}
    from ptr_ompl.maps.images import load_image_map

    loader = load_image_map if case.extra["loader"] == "load_image_map" else load_map
    if case.error is None:
        world = loader(path, **query)
        assert bool(case.accepted(world)) is True
        return
    with pytest.raises(case.error) as info:
        loader(path, **query)
    message = str(info.value)
    for fragment in _image_fragments(case.fragments, path):
        assert fragment in message, f"{fragment!r} not in {message!r}"
    assert "\n" not in message and len(message) < 1000


def _convert_args(case, path, out):
    args = ["convert", str(path), "-o", str(out)]
    for key in ("start", "goal"):
        if case.extra["query"]:
            args += [f"--{key}", *map(str, case.extra["query"][key])]
    return args


IMAGE_CLI_CASES = [c for c in IMAGE_CASES if c.extra["cli"]]


@pytest.mark.parametrize("case", IMAGE_CLI_CASES, ids=lambda c: c.id)
def test_cli_on_image_maps(case, tmp_path, capsys):
    """``ptr-ompl convert`` (loads as ``demo`` does, without planning): one line and exit 2, or the map written."""
    path = _write_image_case(case, tmp_path)
    out = tmp_path / "out.json"
    code = cli.main(_convert_args(case, path, out))
    captured = capsys.readouterr()
    if case.error is None:
        assert code == 0 and captured.err == "", captured.err
        assert case.accepted(PolygonMap.from_file(out))
        return
    assert captured.out == "" and not out.exists()
    assert_one_line_error(code, captured.err, _image_fragments(case.extra["cli_fragments"] or case.fragments, path))


IMAGE_SUBPROCESS_IDS = ["pgm-100000-squared-header", "yaml-billion-laughs-as-origin", "source-absolute-image"]


def test_cli_subprocess_refuses_bad_image_maps_in_one_line(tmp_path):
    """A few rows through ``ptr-ompl demo`` in a fresh interpreter, as a user runs it."""
    cases = [c for c in IMAGE_CASES if c.id in IMAGE_SUBPROCESS_IDS]
    assert len(cases) == len(IMAGE_SUBPROCESS_IDS)
    runs = []
    for case in cases:
        directory = tmp_path / case.id
        directory.mkdir()
        path = _write_image_case(case, directory)
        args = ["demo", str(path), "--time-limit", "0.2"] + _convert_args(case, path, "x")[4:]
        runs.append((case, path, args))
    with ThreadPoolExecutor(max_workers=3) as pool:
        results = list(pool.map(lambda r: _cli(*r[2]), runs))
    for (case, path, _), run in zip(runs, results):
        assert_one_line_error(run.returncode, run.stderr, _image_fragments(case.fragments, path))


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
    return bounded_si(space_factory(), dim, 100.0, setup=setup)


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
            ptr.shorten(path)
        for fragment in case.fragments:
            assert fragment in str(info.value), f"{fragment!r} not in {info.value}"
        return
    before = path_to_array(path)
    changed = ptr.shorten(path)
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
        PostTriangularRewiring(si).shorten(path_from_array(si, [(10, 10), (90, 90), (95, 95)]))
    with pytest.raises(PathError, match="state 1 of the input path is invalid"):
        PostTriangularRewiring(si).shorten(path_from_array(si, [(10, 10), (50, 50), (95, 95)]))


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
