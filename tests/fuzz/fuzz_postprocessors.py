"""Fuzz harness of the path post-processors: hostile paths give a project error or a sound result.

Run as a script (``python tests/fuzz/fuzz_postprocessors.py --seconds S``):
it touches OMPL, and OMPL's stale state views crash the interpreter instead
of raising, so the pytest wrapper runs it in a subprocess and a segfault
fails the test instead of killing pytest.

Each example is a random polygon world, a path built from a valid random
walk and then damaged (NaN or infinite values, points inside obstacles or
outside the map, duplicates, shuffles, truncation to 0-2 states), random
options (``check_input``, ``clearance`` including invalid ones), and one of
three spaces: the exact polygon space, the same world behind OMPL's default
discrete motion validator (the generic ``si.checkMotion`` path), or a path
from a foreign space (R^3, SE(2)). About half the examples are instead left
valid (the walk as drawn, the polygon space, a clearance the post-processor
supports): each of those must be processed, and the run fails unless valid
inputs and processed ones each make up at least 40% of the examples
(``MIN_VALID_SHARE``, ``MIN_PROCESSED_SHARE``), so that refusing every path
cannot pass. Every registered post-processor must then
either raise a :class:`PtrOmplError` or return a bool with the path

* keeping its end points,
* valid (exact test) whenever the input was checked, and never longer,
* each segment either an input segment kept as it was or a new one that
  keeps the clearance (so with ``check_input=False`` a collision can only
  survive in a kept input segment),
* a subsequence of the input for PTR, and a fixpoint on a second call.
"""

from __future__ import annotations

import argparse
import collections
import math
import sys
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))     # tests/: worlds.py and fuzz/

from fuzz.budget import EXAMPLES_PER_ROUND, fuzz_seconds, run_for  # noqa: E402
from worlds import obstacles, polyline_length, probe_world, random_walk  # noqa: E402

from ompl import base as ob  # noqa: E402
from ompl import geometric as og  # noqa: E402
from ompl import util as ou  # noqa: E402

import ptr_ompl  # noqa: E402
from ptr_ompl import PolygonMap, PostTriangularRewiring, PtrOmplError  # noqa: E402
from ptr_ompl.adapters import path_from_array, path_to_array  # noqa: E402

DEFAULT_SECONDS = 8.0
LENGTH_TOLERANCE = 1e-9
CLEARANCES = [0.0, 0.0, 0.0, 0.5, 2.0, -1.0, math.nan, math.inf]
DAMAGE = ["none", "none", "nan", "inf", "inside", "outside", "duplicate", "shuffle", "truncate", "jitter"]
SPACES = ["polygon", "polygon", "discrete", "r3", "se2"]

FUZZ_SETTINGS = settings(max_examples=EXAMPLES_PER_ROUND, deadline=None, database=None, derandomize=False,
                         suppress_health_check=list(HealthCheck))


@st.composite
def hostile_cases(draw):
    obs = draw(obstacles())
    probe = probe_world(obs)
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    start = tuple(rng.uniform(0, 100, 2))
    assume(probe.is_free(start))
    points = random_walk(probe, start, rng, steps=draw(st.integers(1, 40)))
    assume(len(points) >= 2 and points[0] != points[-1])
    world = PolygonMap(100, 100, obs, points[0], points[-1], name="fuzz")
    xy = np.array(points, dtype=float)
    name = draw(st.sampled_from(sorted(ptr_ompl.POST_PROCESSORS)))
    if draw(st.booleans()):         # about half the cases: the valid walk, in a space and with options it supports
        return dict(world=world, xy=xy, space="polygon", check_input=draw(st.booleans()),
                    clearance=draw(st.sampled_from(supported_clearances(name))), name=name, undamaged=True)
    kinds = [draw(st.sampled_from(DAMAGE)) for _ in range(draw(st.integers(0, 3)))]
    for kind in kinds:
        xy = damage(xy, kind, rng, world)
    return dict(world=world, xy=xy, space=draw(st.sampled_from(SPACES)), check_input=draw(st.booleans()),
                clearance=draw(st.sampled_from(CLEARANCES)), name=name,
                undamaged=all(kind == "none" for kind in kinds))


# Documented to take clearance 0 only: the taut string, and TautDropIn (its tests are si.isValid's).
ZERO_CLEARANCE_ONLY = ("HomotopicShortestPath", "TautDropIn")


def supported_clearances(name):
    """The valid clearances of CLEARANCES for a post-processor (those of ZERO_CLEARANCE_ONLY: 0 only)."""
    return (0.0,) if name in ZERO_CLEARANCE_ONLY else (0.0, 0.5, 2.0)


def damage(xy, kind, rng, world):
    """One kind of damage to a path's coordinates (returns a new array)."""
    xy = xy.copy()
    if len(xy) == 0:
        return xy
    i = int(rng.integers(len(xy)))
    if kind == "nan":
        xy[i, int(rng.integers(2))] = math.nan
    elif kind == "inf":
        xy[i, int(rng.integers(2))] = math.inf * rng.choice([-1, 1])
    elif kind == "inside" and world.obstacles:
        xy[i] = world.obstacles[int(rng.integers(len(world.obstacles)))].representative_point().coords[0]
    elif kind == "outside":
        xy[i] = rng.choice([-5.0, 105.0, 1e300]), xy[i, 1]
    elif kind == "duplicate":
        xy = np.insert(xy, i, xy[i], axis=0)
    elif kind == "shuffle":
        rng.shuffle(xy)
    elif kind == "truncate":
        xy = xy[: int(rng.integers(0, 3))]
    elif kind == "jitter":
        xy = xy + rng.normal(0, 3, xy.shape)
    return xy


def _bounded_space(space, dim):
    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(0.0)
    bounds.setHigh(100.0)
    space.setBounds(bounds)
    return space


def discrete_si(world):
    """The world behind a Python validity callback and OMPL's default discrete motion validator."""
    si = ob.SpaceInformation(_bounded_space(ob.RealVectorStateSpace(2), 2))
    si.setStateValidityChecker(lambda state: world.is_free((state[0], state[1])))
    si.setup()
    return si


def foreign_path(kind, xy):
    """A path over the same coordinates from an R^3 or SE(2) space (its own si, set up)."""
    if kind == "r3":
        si = ob.SpaceInformation(_bounded_space(ob.RealVectorStateSpace(3), 3))
    else:
        si = ob.SpaceInformation(_bounded_space(ob.SE2StateSpace(), 2))
    si.setStateValidityChecker(lambda state: True)
    si.setup()
    path = og.PathGeometric(si)
    state = si.allocState()
    for x, y in xy:
        if kind == "r3":
            state[0], state[1], state[2] = float(x), float(y), 1.0
        else:
            state.setX(float(x))
            state.setY(float(y))
            state.setYaw(0.0)
        path.append(state)
    return path


def is_subsequence(part, whole):
    """True when the rows of ``part`` appear in ``whole`` in order (repeated rows matched greedily)."""
    rows = iter(whole)
    return all(any(row == candidate for candidate in rows) for row in part)


def must_be_processed(case):
    """A case its post-processor may not refuse: the valid walk as drawn, in the exact polygon space, a
    clearance it supports (see ZERO_CLEARANCE_ONLY), any check_input."""
    return case["undamaged"] and case["space"] == "polygon" and case["clearance"] in supported_clearances(case["name"])


# Outcomes of the examples checked in this process: check_case's answers, and "must process" cases.
OUTCOMES = collections.Counter()
# Valid inputs (cases that must be processed) make up at least MIN_VALID_SHARE of the examples, and at least
# MIN_PROCESSED_SHARE are processed (not refused): refusing everything, or a generator that stops making
# valid inputs, fails the run. About half the draws are valid by construction. Measured: one round (50
# examples) with seed bases 0-11: 46-72% valid, 50-78% processed; 6 s runs with bases 0, 100, ..., 400:
# 47-64% valid, 53-70% processed. The generator without its valid half: 20-34% valid.
MIN_VALID_SHARE = 0.40
MIN_PROCESSED_SHARE = 0.40


def check_case(case):
    outcome = _check_case(case)
    assert outcome == "processed" or not must_be_processed(case), f"a valid case was {outcome}"
    return outcome


def _check_case(case):
    world, xy = case["world"], case["xy"]
    cls = ptr_ompl.POST_PROCESSORS[case["name"]]
    if case["space"] in ("polygon", "r3", "se2"):
        si = world.simple_setup().getSpaceInformation()
    else:
        si = discrete_si(world)
    try:
        processor = cls(si, clearance=case["clearance"], check_input=case["check_input"])
    except PtrOmplError:
        return "refused options"
    path = foreign_path(case["space"], xy) if case["space"] in ("r3", "se2") else path_from_array(si, xy)
    try:
        changed = processor.shorten(path)
    except PtrOmplError:
        return "refused path"
    assert case["space"] not in ("r3", "se2"), "a foreign path was accepted"
    assert isinstance(changed, bool)
    after = path_to_array(path)
    finite = np.isfinite(xy).all()
    assert finite and len(xy) >= 2, "a NaN, infinite or too short path was accepted"
    assert after[0].tolist() == xy[0].tolist() and after[-1].tolist() == xy[-1].tolist()
    assert changed or after.tolist() == xy.tolist()
    eps = processor.segment_clearance
    if case["check_input"]:
        if case["space"] == "polygon":   # validated against the map's own checker (clearance 0)
            assert world.path_free(xy), "a colliding input path was accepted"
            assert world.path_free(after), "the result collides"
        assert polyline_length(after) <= polyline_length(xy) * (1 + LENGTH_TOLERANCE) + LENGTH_TOLERANCE
    if case["space"] == "polygon":
        inputs = {(tuple(a), tuple(b)) for a, b in zip(xy.tolist(), xy.tolist()[1:])}
        for a, b in zip(after.tolist(), after.tolist()[1:]):
            assert world.segment_free(a, b, eps) or (tuple(a), tuple(b)) in inputs, \
                "a new segment breaks the clearance or collides"
    if cls is PostTriangularRewiring:
        assert is_subsequence(after.tolist(), xy.tolist()), "PTR's result is not a subsequence"
        if case["check_input"]:
            assert processor.shorten(path) is False, "PTR did not reach a fixpoint"
    return "processed"


@FUZZ_SETTINGS
@given(hostile_cases())
def fuzz_post_processors(case):
    outcome = check_case(case)
    OUTCOMES[outcome] += 1
    OUTCOMES["must process"] += must_be_processed(case)


def report(outcomes):
    """One line of counts and shares, e.g. ``examples 300: processed 90 (30%), ...``."""
    total = sum(outcomes[k] for k in ("processed", "refused path", "refused options"))
    parts = [f"{k} {outcomes[k]} ({outcomes[k] / max(total, 1):.0%})"
             for k in ("processed", "refused path", "refused options", "must process")]
    return f"examples {total}: " + ", ".join(parts)


def shares(outcomes):
    """(valid share, processed share) of the examples counted in ``outcomes``."""
    total = sum(outcomes[k] for k in ("processed", "refused path", "refused options"))
    return (outcomes["must process"] / total, outcomes["processed"] / total) if total else (0.0, 0.0)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=None,
                        help=f"time budget (default $PTR_OMPL_FUZZ_SECONDS or {DEFAULT_SECONDS:g})")
    args = parser.parse_args(argv)
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    seconds = args.seconds if args.seconds is not None else fuzz_seconds(DEFAULT_SECONDS)
    rounds = run_for(seconds, fuzz_post_processors)
    print(f"post-processors {sorted(ptr_ompl.POST_PROCESSORS)}: {rounds} rounds of {EXAMPLES_PER_ROUND}")
    print(report(OUTCOMES))
    valid, processed = shares(OUTCOMES)
    if valid < MIN_VALID_SHARE or processed < MIN_PROCESSED_SHARE:
        print(f"{valid:.0%} of the examples were valid (minimum {MIN_VALID_SHARE:.0%}) and {processed:.0%} "
              f"processed (minimum {MIN_PROCESSED_SHARE:.0%}): the generator stopped making valid inputs, "
              "or the post-processors refuse them", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
