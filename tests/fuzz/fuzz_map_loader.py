"""Fuzz harness of the map loader: hostile dicts and files raise MapError, and nothing else.

Three generators, from structured to raw: valid maps with random fields
replaced by arbitrary JSON values; the JSON text of such maps with bytes
inserted, deleted or replaced; and arbitrary JSON values. Whatever
:meth:`PolygonMap.from_dict` or :meth:`PolygonMap.from_file` does with them,
it either raises :class:`MapError` or returns a map that keeps the format's
promises (free, distinct start and goal; obstacles inside the map; a
lossless round trip through the file format).

About half the dicts and files are valid maps left as drawn: each must load,
and each of these two generators must make at least ``MIN_VALID_SHARE`` of
valid and of loaded maps (25%), so a loader that refuses everything fails.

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

from fuzz.budget import EXAMPLES_PER_ROUND, fuzz_seconds, run_for  # noqa: E402
from worlds import obstacles  # noqa: E402

from ptr_ompl import MapError, PolygonMap  # noqa: E402
from ptr_ompl.maps import FORMAT_NAME  # noqa: E402

DEFAULT_SECONDS = 4.0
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
# 40-90% of the dicts and 36-84% of the files valid. Arbitrary JSON values are refused (no minimum).
MIN_VALID_SHARE = {"mutated dicts": 0.25, "mutated files": 0.25}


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


def shares(target):
    """(valid share, accepted share) of one generator's examples so far."""
    counts = OUTCOMES[target]
    total = counts["accepted"] + counts["refused"]
    return (counts["must accept"] / total, counts["accepted"] / total) if total else (0.0, 0.0)


def check_shares():
    """Raise AssertionError unless each generator with a minimum made and loaded enough valid maps."""
    for target, minimum in MIN_VALID_SHARE.items():
        valid, accepted = shares(target)
        assert valid >= minimum and accepted >= minimum, \
            f"{target}: {valid:.0%} valid, {accepted:.0%} accepted (minimum {minimum:.0%} each)"


def run(seconds):
    """Run the three generators for ``seconds`` in all; returns rounds per generator."""
    OUTCOMES.clear()
    with tempfile.TemporaryDirectory() as directory:
        targets = {"mutated dicts": fuzz_mutated_dicts, "arbitrary JSON": fuzz_arbitrary_json,
                   "mutated files": fuzz_files(directory)}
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
    check_shares()
    return 0


if __name__ == "__main__":
    sys.exit(main())
