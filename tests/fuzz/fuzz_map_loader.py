"""Fuzz harness of the map loader: hostile dicts and files raise MapError, and nothing else.

Three generators of JSON map files, from structured to raw: valid maps with
random fields replaced by arbitrary JSON values; the JSON text of such maps
with bytes inserted, deleted or replaced; and arbitrary JSON values. Whatever
:meth:`PolygonMap.from_dict` or :meth:`PolygonMap.from_file` does with them,
it either raises :class:`MapError` or returns a map that keeps the format's
promises (free, distinct start and goal; obstacles inside the map; a
lossless round trip through the file format).

Two generators of image maps (:func:`ptr_ompl.load_map` on a ``.pgm``/``.png``
or a ROS ``.yaml``): small valid PGM and PNG images, then truncated, bit-flipped,
with bytes inserted or deleted, or with header edits (sizes up to 10**20, among
them headers announcing far more than ``MAX_PIXELS`` over a few bytes of data,
odd maxvals, bit depths and colour types); and valid ROS YAML naming a valid image, then
with fields replaced by wrong types, NaN, infinities, negative or out-of-range
values, huge integers, deleted, extra, a non-mapping document, bytes edited, or
YAML bombs (nesting a few hundred deep, billion-laughs aliases, recursive
aliases). Each must raise :class:`MapError` (naming the file) or return a
map whose start and goal are free; a valid input must load with the bounds it
was drawn with.

About half the dicts, files, images and YAML files are valid maps left as
drawn: each must load, and each of these four generators must make at least
``MIN_VALID_SHARE`` of valid and of loaded maps (25%), so a loader that
refuses everything fails.

Pure Python (no OMPL), so it runs inside pytest. On demand:
``python tests/fuzz/fuzz_map_loader.py --seconds 600``.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))     # tests/: worlds.py and fuzz/

from fuzz import budget  # noqa: E402
from fuzz.budget import EXAMPLES_PER_ROUND, fuzz_seconds, run_for  # noqa: E402
from worlds import obstacles  # noqa: E402

from ptr_ompl import MapError, PolygonMap, load_map  # noqa: E402
from ptr_ompl.maps import FORMAT_NAME  # noqa: E402

DEFAULT_SECONDS = 6.0
FIELDS = ("format", "version", "name", "description", "width", "height", "step", "start", "goal", "obstacles")

FUZZ_SETTINGS = settings(max_examples=EXAMPLES_PER_ROUND, deadline=None, database=None, derandomize=False,
                         suppress_health_check=list(HealthCheck))

numbers = st.one_of(
    st.integers(-10, 200), st.integers(), st.just(10**400), st.just(-(10**400)),
    st.floats(allow_nan=True, allow_infinity=True), st.floats(-1.0, 101.0),
    st.sampled_from([0.0, -0.0, 1e-320, 5e-324, 1e-7, 1e9, 1e10, 1e308, 100.0, 99.99999999999999]),
)
json_scalars = st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=8))
json_values = st.recursive(
    json_scalars,
    lambda children: st.lists(children, max_size=5) | st.dictionaries(st.text(max_size=6), children, max_size=4),
    max_leaves=25,
)
points = st.one_of(st.tuples(numbers, numbers).map(list), json_values)


# About half the draws (hypothesis' choice of an integer in 0-9 below 5: it leans to small ones).
LEAVE_AS_DRAWN = st.integers(0, 9).map(lambda k: k < 5)
GRID = [(x + 0.5, y + 0.5) for x in range(0, 100, 7) for y in range(0, 100, 7)]


@st.composite
def valid_map_dicts(draw):
    """A map dict and whether it is valid: start and goal are free, distinct grid points whenever the
    obstacles leave two, else any two points (and the map may well be invalid)."""
    import shapely

    obs = draw(obstacles())
    region = shapely.union_all([shapely.Polygon(o) for o in obs]) if obs else shapely.Polygon()
    free = [p for p in GRID if not region.intersects(shapely.Point(p))]
    if len(free) >= 2:
        i, j = draw(st.lists(st.integers(0, len(free) - 1), min_size=2, max_size=2, unique=True))
        start, goal, valid = list(free[i]), list(free[j]), True
    else:
        start = draw(st.tuples(st.floats(0, 100), st.floats(0, 100)).map(list))
        goal = draw(st.tuples(st.floats(0, 100), st.floats(0, 100)).map(list))
        valid = False
    return {"format": FORMAT_NAME, "version": 1, "name": "fuzz", "width": 100.0, "height": 100.0, "step": 30.0,
            "start": start, "goal": goal, "obstacles": [[list(v) for v in o] for o in obs]}, valid


@st.composite
def mutated_map_dicts(draw):
    """A valid-looking map with a few fields, obstacles or vertices replaced by hostile values."""
    return draw(flagged_map_dicts())[0]


@st.composite
def flagged_map_dicts(draw):
    """``(data, valid)``: about half the maps are left as drawn (valid ones must load), the rest mutated."""
    data, valid = draw(valid_map_dicts())
    if draw(LEAVE_AS_DRAWN):
        return data, valid
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["field", "delete", "extra", "obstacle", "vertex", "coordinate", "point"]))
        if kind == "field":
            data[draw(st.sampled_from(FIELDS))] = draw(json_values)
        elif kind == "delete" and data:
            del data[draw(st.sampled_from(sorted(data)))]
        elif kind == "extra":
            data[draw(st.text(max_size=6))] = draw(json_values)
        elif kind == "point":
            data[draw(st.sampled_from(["start", "goal"]))] = draw(points)
        elif isinstance(data.get("obstacles"), list) and data["obstacles"]:
            obs = data["obstacles"]
            i = draw(st.integers(0, len(obs) - 1))
            if kind == "obstacle":
                obs[i] = draw(st.one_of(json_values, st.lists(points, max_size=6)))
            elif isinstance(obs[i], list) and obs[i]:
                k = draw(st.integers(0, len(obs[i]) - 1))
                if kind == "vertex":
                    obs[i][k] = draw(points)
                elif isinstance(obs[i][k], list) and obs[i][k]:
                    obs[i][k][draw(st.integers(0, len(obs[i][k]) - 1))] = draw(numbers)
    return data, False


@st.composite
def mutated_map_texts(draw):
    """The JSON text of a (mutated) map with bytes inserted, deleted or replaced."""
    return draw(flagged_map_texts())[0]


@st.composite
def flagged_map_texts(draw):
    """``(raw, valid)``: about half are the text of a map as drawn, the rest a mutated map with bytes edited."""
    if draw(LEAVE_AS_DRAWN):
        data, valid = draw(valid_map_dicts())
        return json.dumps(data).encode("utf-8"), valid
    data = draw(mutated_map_dicts())
    raw = bytearray(json.dumps(data, allow_nan=True).encode("utf-8"))
    for _ in range(draw(st.integers(0, 5))):
        position = draw(st.integers(0, len(raw)))
        kind = draw(st.sampled_from(["insert", "delete", "replace"]))
        chunk = draw(st.one_of(st.binary(min_size=1, max_size=4),
                               st.sampled_from([b"[", b"]", b"{", b"}", b",", b'"', b"NaN", b"1e999", b"\\ud800",
                                                b"-", b"0" * 30, b"\xff", b"\x00"])))
        if kind == "insert":
            raw[position:position] = chunk
        elif kind == "delete":
            del raw[position:position + len(chunk)]
        else:
            raw[position:position + len(chunk)] = chunk
    return bytes(raw), False


# -- image maps -----------------------------------------------------------------------------------------

@st.composite
def free_grids(draw):
    """``(grid, free_cells)``: a small boolean grid (True = occupied) with at least two free cells."""
    import numpy as np

    h, w = draw(st.integers(1, 10)), draw(st.integers(2, 10))
    bits = draw(st.lists(st.booleans(), min_size=h * w, max_size=h * w))
    grid = np.array(bits, dtype=bool).reshape(h, w)
    grid.flat[0] = grid.flat[-1] = False
    free = [tuple(int(v) for v in rc) for rc in np.argwhere(~grid)]
    i, j = draw(st.lists(st.integers(0, len(free) - 1), min_size=2, max_size=2, unique=True))
    return grid, (free[i], free[j])


def _png_bytes(values):
    import io

    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(values).save(buffer, format="PNG")
    return buffer.getvalue()


def _pgm_bytes(values, width=None, height=None, maxval=255, magic="P5"):
    h, w = values.shape[:2]
    header = f"{magic}\n{w if width is None else width} {h if height is None else height}\n{maxval}\n"
    return header.encode() + values.tobytes()


def _png_with_ihdr(raw, width, height, depth, colour, fix_crc):
    import struct
    import zlib

    if len(raw) < 33 or raw[12:16] != b"IHDR":
        return raw
    ihdr = struct.pack(">IIBB", min(width, 2**32 - 1), min(height, 2**32 - 1), depth, colour) + raw[26:29]
    crc = struct.pack(">I", zlib.crc32(b"IHDR" + ihdr)) if fix_crc else raw[29:33]
    return raw[:16] + ihdr + crc + raw[33:]


SIZES = st.one_of(st.integers(0, 20), st.sampled_from([4999, 5000, 5001, 100_000, 25_000_001, 2**31 - 1, 2**31,
                                                        2**32 - 1, 10**20]))

HUGE_SIZES = st.sampled_from([(5001, 5001), (25_000_001, 1), (1, 25_000_001), (100_000, 100_000), (2**31 - 1, 2),
                              (2**31 - 1, 2**31 - 1), (65_536, 65_536), (10**20, 10**20)])


@st.composite
def flagged_images(draw):
    """``(raw, suffix, start, goal, bounds, valid)``: a PGM or PNG of a small grid, about half left as drawn."""
    import numpy as np

    grid, ((r0, c0), (r1, c1)) = draw(free_grids())
    values = np.where(grid, 0, 255).astype(np.uint8)
    suffix = draw(st.sampled_from([".pgm", ".png"]))
    if suffix == ".png" and draw(st.booleans()):
        values = np.repeat(values[:, :, None], draw(st.sampled_from([2, 3, 4])), axis=2)   # LA, RGB, RGBA
        values[:, :, -1] |= 128 if values.shape[2] in (2, 4) else 0                         # alpha above 127
    raw = _pgm_bytes(values) if suffix == ".pgm" else _png_bytes(values)
    start, goal = (c0 + 0.5, r0 + 0.5), (c1 + 0.5, r1 + 0.5)
    bounds = (0.0, 0.0, float(grid.shape[1]), float(grid.shape[0]))
    if draw(LEAVE_AS_DRAWN):
        return raw, suffix, start, goal, bounds, True
    raw = bytearray(raw)
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["truncate", "flip", "insert", "delete", "header"]))
        if kind == "truncate":
            del raw[draw(st.integers(0, len(raw))):]
        elif kind == "flip" and raw:
            for _ in range(draw(st.integers(1, 4))):
                raw[draw(st.integers(0, len(raw) - 1))] ^= 1 << draw(st.integers(0, 7))
        elif kind == "insert":
            position = draw(st.integers(0, len(raw)))
            raw[position:position] = draw(st.binary(min_size=1, max_size=8))
        elif kind == "delete" and raw:
            position = draw(st.integers(0, len(raw) - 1))
            del raw[position:position + draw(st.integers(1, 8))]
        elif kind == "header" and suffix == ".pgm":
            raw = bytearray(_pgm_bytes(values[:, :, 0] if values.ndim == 3 else values, draw(SIZES), draw(SIZES),
                                       draw(st.sampled_from([0, 1, 127, 255, 256, 65535, 65536, -1])),
                                       draw(st.sampled_from(["P5", "P5", "P2", "P6", "P4", "P1", "Pf", "P7"]))))
        elif kind == "header":
            raw = bytearray(_png_with_ihdr(bytes(raw), draw(SIZES), draw(SIZES), draw(st.sampled_from([1, 2, 8, 16, 3])),
                                           draw(st.sampled_from([0, 2, 3, 4, 6, 5])), draw(st.booleans())))
    if draw(st.integers(0, 2)) == 0:     # last, a header announcing more than MAX_PIXELS over the few bytes left
        width, height = draw(HUGE_SIZES)
        if suffix == ".pgm":
            raw = bytearray(_pgm_bytes(values[:, :, 0] if values.ndim == 3 else values, width, height))
        else:
            raw = bytearray(_png_with_ihdr(_png_bytes(values), width, height, 8, 0, True))
    return bytes(raw), suffix, start, goal, bounds, False


YAML_SPECIALS = [".nan", ".inf", "-.inf", "-1", "0", "-0.0", "1.5", "2", "1e400", "5e-2", "9" * 400, "1" * 5000,
                 "'0.5'", "true", "null", "~", "[]", "{}", "[1, 2]", "[0.0, 0.0, 0.5]", "{a: 1}", "!!binary aGk=",
                 "2001-01-01", "0x10", "1:30", "!!python/name:os.system", "*i", "&r [*r]", '"\\ud800"', "raw",
                 "scale", "trinary", "fuzz.pgm", "missing.pgm", "fuzz.yaml", "/dev/null", "x.bmp", "''",
                 "[" * 200 + "]" * 200]
BILLION_LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join(['*' + a] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi"))
ROS_FIELDS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")


@st.composite
def flagged_ros_yaml(draw):
    """``(yaml_text, image_bytes, start, goal, bounds, valid)``: a map_server YAML naming a valid PGM."""
    import numpy as np

    grid, ((r0, c0), (r1, c1)) = draw(free_grids())
    negate = draw(st.sampled_from([0, 1]))
    free_value, occupied_value = (254, 0) if negate == 0 else (0, 254)
    image = _pgm_bytes(np.where(grid, occupied_value, free_value).astype(np.uint8))
    resolution = draw(st.sampled_from([0.05, 0.1, 1.0, 2.5]) | st.floats(0.01, 10.0))
    x0, y0 = draw(st.floats(-100, 100)), draw(st.floats(-100, 100))
    free_thresh = draw(st.floats(0.01, 0.5))
    occupied_thresh = draw(st.floats(free_thresh, 0.99).filter(lambda v: v > free_thresh))
    h, w = grid.shape
    fields = {"image": "fuzz.pgm", "resolution": repr(resolution), "origin": f"[{x0!r}, {y0!r}, 0.0]",
              "negate": str(negate), "occupied_thresh": repr(occupied_thresh), "free_thresh": repr(free_thresh),
              "mode": draw(st.sampled_from(["trinary", "scale"]))}
    for optional in ("occupied_thresh", "free_thresh", "mode"):
        if draw(st.integers(0, 3)) == 0:
            del fields[optional]                        # the defaults (0.65, 0.196, trinary) are valid too
    if not float(fields.get("free_thresh", 0.196)) < float(fields.get("occupied_thresh", 0.65)):
        fields["occupied_thresh"], fields["free_thresh"] = repr(occupied_thresh), repr(free_thresh)
    centre = lambda r, c: (x0 + (c + 0.5) * resolution, y0 + (h - 1 - r + 0.5) * resolution)   # noqa: E731
    start, goal = centre(r0, c0), centre(r1, c1)
    bounds = (x0, y0, x0 + w * resolution, y0 + h * resolution)
    text = "".join(f"{k}: {v}\n" for k, v in fields.items())
    if draw(LEAVE_AS_DRAWN):
        return text.encode(), image, start, goal, bounds, True
    prefix = ""
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["special", "json", "delete", "extra", "laughs", "document", "bytes"]))
        if kind == "special":
            fields[draw(st.sampled_from(ROS_FIELDS))] = draw(st.sampled_from(YAML_SPECIALS))
        elif kind == "json":
            fields[draw(st.sampled_from(ROS_FIELDS))] = json.dumps(draw(json_values))   # JSON is YAML
        elif kind == "delete" and fields:
            del fields[draw(st.sampled_from(sorted(fields)))]
        elif kind == "extra":
            fields[draw(st.sampled_from(["colour", "name", "1", "image2", "<<"]))] = draw(st.sampled_from(YAML_SPECIALS))
        elif kind == "laughs":
            prefix = BILLION_LAUGHS
            fields[draw(st.sampled_from(ROS_FIELDS))] = draw(st.sampled_from(["*i", "[*i, 0, 0]", "[0, *i]"]))
        elif kind == "document":
            prefix, fields = "", {}
            text = draw(st.sampled_from(["", "- 1\n- 2\n", "42\n", "~\n", "!!set {a, b}\n", "&a [*a]\n",
                                         "image: a\n---\nimage: b\n", "[" * 300 + "]" * 300 + "\n"]))
    if fields or prefix:
        text = prefix + "".join(f"{k}: {v}\n" for k, v in fields.items())
    raw = bytearray(text.encode("utf-8", "surrogatepass"))
    if kind == "bytes" or draw(st.integers(0, 4)) == 0:
        for _ in range(draw(st.integers(1, 4))):
            position = draw(st.integers(0, len(raw)))
            chunk = draw(st.one_of(st.binary(min_size=1, max_size=3),
                                   st.sampled_from([b":", b"-", b"[", b"]", b"{", b"&a", b"*a", b"\t", b"\n", b"'",
                                                    b'"', b"!!", b"#", b"\xff", b"\x00", b"\xef\xbb\xbf"])))
            if draw(st.booleans()):
                raw[position:position] = chunk
            else:
                raw[position:position + len(chunk)] = chunk
    return bytes(raw), image, start, goal, bounds, False


def check_image_map(world, start, goal, bounds, valid):
    """The promises of an accepted image map; a valid one keeps the bounds and query it was drawn with."""
    import math

    assert isinstance(world, PolygonMap)
    assert world.is_free(world.start) and world.is_free(world.goal) and world.start != world.goal
    if valid:
        assert world.start == start and world.goal == goal
        assert all(math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9) for a, b in zip(world.bounds, bounds)), \
            (world.bounds, bounds)


def declared_pixels(path, suffix):
    """Width x height as the file's header declares them (Pillow, its bomb check off, nothing decoded), or None."""
    from PIL import Image

    limit = Image.MAX_IMAGE_PIXELS
    Image.MAX_IMAGE_PIXELS = None
    try:
        with Image.open(path, formats=["PPM" if suffix == ".pgm" else "PNG"]) as image:
            return image.size[0] * image.size[1]
    except Exception:        # the oracle's own reading; the loader's errors are checked below
        return None
    finally:
        Image.MAX_IMAGE_PIXELS = limit


def load_image_bytes(raw, suffix, start, goal, bounds, valid, directory):
    from ptr_ompl.maps.images import MAX_PIXELS

    path = Path(directory) / f"fuzz{suffix}"
    path.write_bytes(raw)
    declared = declared_pixels(path, suffix)
    huge = declared is not None and declared > MAX_PIXELS
    OUTCOMES["mutated images"]["headers above MAX_PIXELS"] += huge
    try:
        world = load_map(path, start=start, goal=goal)
    except MapError as exc:
        assert "fuzz" in str(exc) and len(str(exc)) < 2000, str(exc)[:2000]
        assert not huge or "before decoding" in str(exc), f"{declared} pixels declared, not refused from the header: {exc}"
        return "refused"
    assert not huge, f"{declared} pixels declared, above MAX_PIXELS, and loaded"
    check_image_map(world, start, goal, bounds, valid)
    return "accepted"


def load_yaml_bytes(raw, image, start, goal, bounds, valid, directory):
    (Path(directory) / "fuzz.pgm").write_bytes(image)
    path = Path(directory) / "fuzz.yaml"
    path.write_bytes(raw)
    try:
        world = load_map(path, start=start, goal=goal)
    except MapError as exc:
        message = str(exc)
        assert ("fuzz" in message or message.startswith("/")) and len(message) < 2000, message[:2000]  # names a file
        return "refused"
    check_image_map(world, start, goal, bounds, valid)
    return "accepted"


def check_map(world):
    """The promises of an accepted map."""
    assert isinstance(world, PolygonMap)
    assert world.is_free(world.start) and world.is_free(world.goal)
    assert world.start != world.goal
    for polygon in world.obstacles:
        assert polygon.is_valid and polygon.area > 0
        xmin, ymin, xmax, ymax = polygon.bounds
        assert 0 <= xmin and 0 <= ymin and xmax <= world.width and ymax <= world.height
    again = PolygonMap.from_dict(json.loads(json.dumps(world.to_dict())))
    assert again.to_dict() == world.to_dict()


def load_dict(data):
    try:
        world = PolygonMap.from_dict(data, source="fuzz.json")
    except MapError as exc:
        assert "fuzz.json" in str(exc)
        return "refused"
    check_map(world)
    return "accepted"


def load_bytes(raw, directory):
    path = Path(directory) / "fuzz.json"
    path.write_bytes(raw)
    try:
        world = PolygonMap.from_file(path)
    except MapError as exc:
        assert "fuzz.json" in str(exc)
        return "refused"
    check_map(world)
    return "accepted"


# Per generator: examples accepted and refused, and how many were valid by construction ("must accept").
OUTCOMES = collections.defaultdict(collections.Counter)
# The mutated dicts and files must each be at least this share valid maps (each of which must load) and
# loaded maps, so a loader that refuses everything fails, and so does a generator that stops making valid
# maps. About half of each are left as drawn. Measured, one round (50 examples) with seed bases 0-15:
# 40-90% of the dicts and 36-84% of the files valid; 52-90% of the images valid (and loaded), 36-78% of the
# ROS YAML files valid and 38-80% loaded. Arbitrary JSON values are refused (no minimum).
MIN_VALID_SHARE = {"mutated dicts": 0.25, "mutated files": 0.25, "mutated images": 0.25,
                   "mutated ROS YAML": 0.25}


def _tally(target, outcome, valid):
    assert outcome == "accepted" or not valid, "a valid map was refused"
    OUTCOMES[target][outcome] += 1
    OUTCOMES[target]["must accept"] += valid


@FUZZ_SETTINGS
@given(flagged_map_dicts())
def fuzz_mutated_dicts(case):
    data, valid = case
    _tally("mutated dicts", load_dict(data), valid)


@FUZZ_SETTINGS
@given(json_values)
def fuzz_arbitrary_json(data):
    _tally("arbitrary JSON", load_dict(data), False)


def fuzz_files(directory):
    @FUZZ_SETTINGS
    @given(flagged_map_texts())
    def fuzz_mutated_files(case):
        raw, valid = case
        _tally("mutated files", load_bytes(raw, directory), valid)

    return fuzz_mutated_files


def fuzz_images(directory):
    @FUZZ_SETTINGS
    @given(flagged_images())
    def fuzz_mutated_images(case):
        raw, suffix, start, goal, bounds, valid = case
        _tally("mutated images", load_image_bytes(raw, suffix, start, goal, bounds, valid, directory), valid)

    return fuzz_mutated_images


def fuzz_ros_yaml(directory):
    @FUZZ_SETTINGS
    @given(flagged_ros_yaml())
    def fuzz_mutated_ros_yaml(case):
        raw, image, start, goal, bounds, valid = case
        _tally("mutated ROS YAML", load_yaml_bytes(raw, image, start, goal, bounds, valid, directory), valid)

    return fuzz_mutated_ros_yaml


def check_shares():
    """Raise AssertionError unless each generator with a minimum made and loaded enough valid maps."""
    budget.check_shares(OUTCOMES, MIN_VALID_SHARE)


def run(seconds):
    """Run the five generators for ``seconds`` in all; returns rounds per generator."""
    OUTCOMES.clear()
    with tempfile.TemporaryDirectory() as directory:
        targets = {"mutated dicts": fuzz_mutated_dicts, "arbitrary JSON": fuzz_arbitrary_json,
                   "mutated files": fuzz_files(directory), "mutated images": fuzz_images(directory),
                   "mutated ROS YAML": fuzz_ros_yaml(directory)}
        share = seconds / len(targets)
        return {name: run_for(share, target) for name, target in targets.items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=None,
                        help=f"time budget (default ${'PTR_OMPL_FUZZ_SECONDS'} or {DEFAULT_SECONDS:g})")
    args = parser.parse_args(argv)
    seconds = args.seconds if args.seconds is not None else fuzz_seconds(DEFAULT_SECONDS)
    rounds = run(seconds)
    print(", ".join(f"{name}: {n * EXAMPLES_PER_ROUND} examples" for name, n in rounds.items()))
    for name in rounds:
        counts = OUTCOMES[name]
        total = counts["accepted"] + counts["refused"]
        print(f"{name}: accepted {counts['accepted']} of {total}, valid by construction {counts['must accept']}")
    print(f"mutated images: {OUTCOMES['mutated images']['headers above MAX_PIXELS']} headers declared more than "
          "MAX_PIXELS (each refused before decoding)")
    check_shares()
    return 0


if __name__ == "__main__":
    sys.exit(main())
