"""Measure the interpolating post-processors against PTR and OMPL's simplifiers on RRT paths.

Run ``python -m studies.interpolation_study [--trials N] [--seed S] [--maps ...] [--methods ...]``.

For every map and trial ``k`` OMPL is seeded with ``seed + k``
(:func:`~ptr_ompl.adapters.seed_ompl`), stock ``og.RRT`` (range = the
map's step) plans on :meth:`PolygonMap.simple_setup` until its first exact
solution, and every method then post-processes its own copy of that path, one
after the other in the same process, so a noisy machine slows them alike. Per
method the table gives:

* ``len/taut``: mean length over the taut string of the RRT path (the
  shortest path homotopic to it, :func:`ptr_ompl.algorithms.taut_string.homotopic_shortest_path_length`);
  below 1 means the method found a shorter homotopy class;
* ``len/opt``: mean length over the map's exact optimum;
* ``worst``: the largest ``len/taut`` of all trials;
* ``ms`` and ``/RRT``, ``/smax``: median time, and the medians of its per-trial
  ratios to RRT's planning time and to ``simplifyMax`` on the same path;
* ``checks``: mean number of segment tests;
* ``invalid``: results that fail the exact ``world.path_free`` test.

Methods ending in ``@si`` run the same post-processor on a ``SpaceInformation``
whose motion validator is a plain Python ``ob.MotionValidator`` (the same
exact test, one segment per call), so they take the general path through
``si.checkMotion`` and the state space's ``interpolate`` that every non-polygon
space takes.
"""

from __future__ import annotations

import argparse
import numbers
import sys
import time
from typing import NamedTuple

import numpy as np

from ptr_ompl.errors import ParameterError, PtrOmplError

__all__ = ["DEFAULT_METHODS", "DEFAULT_MAPS", "MethodResult", "run_study", "format_study", "main"]

DEFAULT_MAPS = ("map1", "map2", "map3", "map4")
DEFAULT_TRIALS = 5
DEFAULT_SEED = 0
DEFAULT_TIME_LIMIT = 10.0
ROPE_DELTA = 5.0               # the ropeShortcutPath setting, in map units (px)

OMPL_SIMPLIFIERS = ("reduceVertices", "collapseCloseVertices", "partialShortcutPath",
                    "ropeShortcutPath(5)", "simplifyMax")
OURS = ("PTR", "MidpointInterpolation", "BidirectionalInterpolation", "VertexPulling")
THROUGH_SI = ("PTR@si", "VertexPulling@si")
DEFAULT_METHODS = OMPL_SIMPLIFIERS + OURS + THROUGH_SI


class MethodResult(NamedTuple):
    """One method on one map: per-trial arrays."""

    method: str
    lengths: np.ndarray
    taut: np.ndarray
    optimum: float
    times: np.ndarray
    rrt_times: np.ndarray
    smax_times: np.ndarray
    checks: np.ndarray
    invalid: int


def _post_processor(name):
    from ptr_ompl.postprocessors import BidirectionalInterpolation, MidpointInterpolation, VertexPulling
    from ptr_ompl.postprocessors import PostTriangularRewiring

    return {"PTR": PostTriangularRewiring, "MidpointInterpolation": MidpointInterpolation,
            "BidirectionalInterpolation": BidirectionalInterpolation, "VertexPulling": VertexPulling}[name]


def _plain_validator_si(world):
    """A SpaceInformation over ``world`` whose motion validator is not a PolygonMotionValidator."""
    from ompl import base as ob

    class PlainMotionValidator(ob.MotionValidator):
        def __init__(self, si):
            super().__init__(si)
            self.checks = 0

        def checkMotion(self, s1, s2):
            self.checks += 1
            return world.motion_free(s1[0], s1[1], s2[0], s2[1])

    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    si.setMotionValidator(PlainMotionValidator(si))
    return ss, si


def _run_method(name, path, si, plain_si):
    """Post-process a copy of ``path`` with ``name``; return (copy, seconds, checks)."""
    from ompl import geometric as og

    if name.endswith("@si"):
        si = plain_si
    validator = si.getMotionValidator()
    copy = og.PathGeometric(si)
    for state in path.getStates():
        copy.append(state)                 # append clones, into the method's own si
    before = validator.checks
    if name in OMPL_SIMPLIFIERS:
        simplifier = og.PathSimplifier(si)
        method = {"reduceVertices": simplifier.reduceVertices,
                  "collapseCloseVertices": simplifier.collapseCloseVertices,
                  "partialShortcutPath": simplifier.partialShortcutPath,
                  "ropeShortcutPath(5)": lambda p: simplifier.ropeShortcutPath(p, ROPE_DELTA),
                  "simplifyMax": simplifier.simplifyMax}[name]
        start = time.perf_counter()
        method(copy)
        seconds = time.perf_counter() - start
        checks = validator.checks - before
    else:
        processor = _post_processor(name.removesuffix("@si"))(si)
        start = time.perf_counter()
        processor.shorten(copy)
        seconds = time.perf_counter() - start
        checks = processor.last_stats.checks + processor.last_stats.input_checks
    return copy, seconds, checks


def _check_count(value, what, minimum):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ParameterError(f"{what} {value!r} must be an integer >= {minimum}")
    return int(value)


def run_study(maps=DEFAULT_MAPS, *, methods=DEFAULT_METHODS, trials=DEFAULT_TRIALS, seed=DEFAULT_SEED,
              time_limit=DEFAULT_TIME_LIMIT, progress=None):
    """Run the study; return ``{map name: [MethodResult, ...]}`` in ``methods`` order.

    ``simplifyMax`` is always run (the time ratios need it) but reported only
    when listed. ``progress(text)`` is called after each trial when given.
    """
    from ompl import geometric as og
    from ompl import util as ou

    from ptr_ompl.algorithms import homotopic_shortest_path_length
    from ptr_ompl.adapters import path_to_array, seed_ompl
    from ptr_ompl.maps import load_map
    from ptr_ompl.algorithms import shortest_path_length

    trials = _check_count(trials, "trials", 1)
    seed = _check_count(seed, "seed", 0)
    unknown = [m for m in methods if m not in DEFAULT_METHODS]
    if unknown:
        raise ParameterError(f"unknown method(s) {', '.join(unknown)}; choose from {', '.join(DEFAULT_METHODS)}")
    run = list(dict.fromkeys([*methods, "simplifyMax"]))
    results = {}
    for map_name in maps:
        world = load_map(map_name)
        optimum = shortest_path_length(world)
        rows = {m: {"len": [], "taut": [], "t": [], "rrt": [], "checks": [], "invalid": 0} for m in run}
        for k in range(trials):
            ou.setLogLevel(ou.LogLevel.LOG_NONE)      # a late reseed logs an error; it still applies
            seed_ompl(seed + k)
            ou.setLogLevel(ou.LogLevel.LOG_WARN)
            ss = world.simple_setup()
            si = ss.getSpaceInformation()
            planner = og.RRT(si)
            planner.setRange(world.step)
            ss.setPlanner(planner)
            ss.solve(float(time_limit))
            if not ss.haveExactSolutionPath():
                raise PtrOmplError(f"{world.name}: RRT found no exact path in {time_limit} s (trial {k})")
            rrt_time = ss.getLastPlanComputationTime()
            path = ss.getSolutionPath()
            taut = homotopic_shortest_path_length(world, path_to_array(path))
            _, plain_si = _plain_validator_si(world)
            for name in run:
                result, seconds, checks = _run_method(name, path, si, plain_si)
                xy = path_to_array(result)
                row = rows[name]
                row["len"].append(float(np.hypot(*np.diff(xy, axis=0).T).sum()))
                row["taut"].append(taut)
                row["t"].append(seconds)
                row["rrt"].append(rrt_time)
                row["checks"].append(checks)
                row["invalid"] += int(not world.path_free(xy))
                del result
            if progress is not None:
                progress(f"{world.name} trial {k + 1}/{trials}")
        smax = np.array(rows["simplifyMax"]["t"])
        results[world.name] = [
            MethodResult(m, np.array(rows[m]["len"]), np.array(rows[m]["taut"]), optimum, np.array(rows[m]["t"]),
                         np.array(rows[m]["rrt"]), smax, np.array(rows[m]["checks"], dtype=float),
                         rows[m]["invalid"])
            for m in methods
        ]
    return results


def format_study(results):
    """The study as Markdown tables, one per map."""
    lines = []
    for map_name, rows in results.items():
        lines.append(f"### {map_name} (optimum {rows[0].optimum:.1f}, {len(rows[0].lengths)} trials)")
        lines.append("")
        lines.append("| method | len/taut | len/opt | worst | ms | /RRT | /smax | checks | invalid |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            ratio = r.lengths / r.taut
            lines.append(
                f"| {r.method} | {ratio.mean():.4f} | {r.lengths.mean() / r.optimum:.4f} | {ratio.max():.4f} "
                f"| {1e3 * np.median(r.times):.2f} | {np.median(r.times / r.rrt_times):.3f} "
                f"| {np.median(r.times / r.smax_times):.2f} | {r.checks.mean():.0f} | {r.invalid} |"
            )
        lines.append("")
    return "\n".join(lines)


def _parse(argv):
    parser = argparse.ArgumentParser(
        prog="python -m studies.interpolation_study",
        description="Interpolating post-processors vs PTR and OMPL's simplifiers on RRT paths.",
    )
    parser.add_argument("--trials", type=int, default=DEFAULT_TRIALS, help=f"trials per map (default {DEFAULT_TRIALS})")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help="seed of trial 0 (default 0)")
    parser.add_argument("--maps", nargs="+", default=list(DEFAULT_MAPS),
                        help="bundled map names or map files (default: map1 .. map4)")
    parser.add_argument("--methods", nargs="+", default=list(DEFAULT_METHODS), choices=DEFAULT_METHODS,
                        metavar="METHOD", help=f"methods to run (default: all of {', '.join(DEFAULT_METHODS)})")
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    return parser.parse_args(argv)


def main(argv=None):
    """Command-line entry point; returns the exit status."""
    args = _parse(argv)
    progress = None if args.quiet else (lambda text: print(text, file=sys.stderr, flush=True))
    try:
        results = run_study(args.maps, methods=args.methods, trials=args.trials, seed=args.seed, progress=progress)
    except PtrOmplError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"python -m studies.interpolation_study --trials {args.trials} --seed {args.seed}"
          + ("" if list(args.maps) == list(DEFAULT_MAPS) else " --maps " + " ".join(args.maps)))
    print()
    print(format_study(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
