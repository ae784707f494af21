"""Reliability measurements: the discrete-checker trap, long runs, and how PTR's cost grows.

Three subcommands (``python -m studies.reliability CMD``), written up in
``docs/reliability.md``; the worlds they share are in :mod:`.worlds`, the scaling measurement in
:mod:`.scaling`:

``trap [--trials N] [--seed S]``
    OMPL's default ``DiscreteMotionValidator`` tests a segment at sample
    points ``resolution * maximum extent`` apart, so a shortcut may clip an
    obstacle's corner or jump a thin wall. For each world (the bundled maps
    and thin-wall worlds built here) an RRT path is planned with the exact
    checkers; OMPL's simplifiers and PTR then shorten copies of it on three
    ``SpaceInformation`` objects: the Python validity callback behind OMPL's
    discrete validator at the default resolution 0.01, the same at a coarser
    0.05, and ptr_ompl's exact validator. Every output segment is then tested
    exactly; the table counts those that collide.
``longrun [--cycles N]``
    ``N`` plan-and-rewire cycles (a fresh ``SimpleSetup``, RRT, PTR, an
    exact check of the result) in a child process; it samples its resident
    set size from ``/proc/self/status`` and the parent reads the child's
    stderr for nanobind's leak report at exit.
``scaling``
    Motion checks and time of PTR on dense valid paths of 10^2 .. 10^5
    waypoints, on the polygon fast path and through ``si.checkMotion``; and
    the worst case of Algorithm 1's repeated passes, a fan built so that every
    pass deletes one waypoint: ``n - 1`` passes and ``(n - 1)(n - 2) / 2``
    checks for ``n`` waypoints, which is also the upper bound.
"""

from __future__ import annotations

import argparse
import gc
import subprocess
import sys
import time

import numpy as np
import shapely
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl.adapters import path_from_array, path_to_array, seed_ompl
from ptr_ompl.errors import ParameterError
from ptr_ompl.maps import bundled_map_names, load_map
from ptr_ompl.postprocessors import PostTriangularRewiring
from .scaling import JITTER, format_scaling, format_worst_case, scaling, worst_case
from .worlds import DEFAULT_PLAN_TIME, discrete_space_information, plan_exact_path, thin_wall_world

__all__ = [
    "trap",
    "longrun",
    "format_trap",
    "format_inside",
    "format_lengths",
    "build_parser",
    "main",
]

DEFAULT_SEED = 0
DEFAULT_TRIALS = 20
COARSE_RESOLUTION = 0.05
ROPE_DELTA_SHARE = 0.015         # ropeShortcutPath's delta is absolute: ~9 px on a 600 x 600 map
DEFAULT_CYCLES = 10_000
DEFAULT_SAMPLES = 20
LEAK_MARKER = "nanobind: leaked"

VALIDATORS = ("discrete 0.01", "discrete 0.05", "exact")
SIMPLIFIERS = ("reduceVertices", "partialShortcutPath", "ropeShortcutPath", "simplifyMax", "PTR")


def _trap_worlds():
    worlds = [load_map(name) for name in bundled_map_names()]
    return worlds + [thin_wall_world(1.0), thin_wall_world(5.0)]


def _space_information(world, validator):
    if validator == "exact":
        return world.simple_setup().getSpaceInformation()
    return discrete_space_information(world, float(validator.split()[1]))


def _simplify(si, path, method):
    if method == "PTR":
        PostTriangularRewiring(si).shorten(path)
        return
    simplifier = og.PathSimplifier(si)
    if method == "ropeShortcutPath":
        simplifier.ropeShortcutPath(path, ROPE_DELTA_SHARE * si.getMaximumExtent())
    else:
        getattr(simplifier, method)(path)


# -- the trap --------------------------------------------------------------------------------------------

def trap(*, trials=DEFAULT_TRIALS, seed=DEFAULT_SEED, worlds=None, time_limit=DEFAULT_PLAN_TIME):
    """Count the output segments each simplifier x validator produces that the exact test rejects.

    Returns one dict per (world, validator, method) with ``paths`` (trials
    with a path), ``bad_paths`` (outputs with at least one colliding segment),
    ``bad_segments``, ``segments``, ``length_ratio`` (mean output / input
    length) and ``max_inside`` (the longest stretch of one colliding segment
    inside obstacles).
    """
    seed_ompl(seed)
    worlds = _trap_worlds() if worlds is None else worlds
    rows = []
    for world in worlds:
        inputs = [plan_exact_path(world, time_limit=time_limit) for _ in range(trials)]
        inputs = [xy for xy in inputs if xy is not None]
        for validator in VALIDATORS:
            si = _space_information(world, validator)
            for method in SIMPLIFIERS:
                row = dict(world=world.name, validator=validator, method=method, paths=len(inputs),
                           bad_paths=0, bad_segments=0, segments=0, length_ratio=0.0, max_inside=0.0)
                for xy in inputs:
                    path = path_from_array(si, xy)
                    _simplify(si, path, method)
                    out = path_to_array(path)
                    bad_rows = np.flatnonzero(~world.segments_free(out[:-1], out[1:]))
                    bad = len(bad_rows)
                    if bad:
                        row["max_inside"] = max(row["max_inside"], _inside_length(world, out, bad_rows))
                    row["bad_paths"] += bad > 0
                    row["bad_segments"] += bad
                    row["segments"] += len(out) - 1
                    row["length_ratio"] += _length(out) / _length(xy) / len(inputs)
                rows.append(row)
    return rows


def _inside_length(world, xy, rows):
    """The longest stretch of the segments ``rows`` of ``xy`` that lies inside the obstacle region."""
    lines = shapely.linestrings(np.stack([xy[rows], xy[rows + 1]], axis=1))
    return float(shapely.length(shapely.difference(lines, world.free_region)).max())


def _length(xy):
    return float(np.hypot(*np.diff(xy, axis=0).T).sum())


def _format_cells(rows, cell):
    lines = ["| world | validator | " + " | ".join(SIMPLIFIERS) + " |",
             "| --- | --- | " + " | ".join("---" for _ in SIMPLIFIERS) + " |"]
    cells = {(r["world"], r["validator"], r["method"]): r for r in rows}
    for world in dict.fromkeys(r["world"] for r in rows):
        for validator in VALIDATORS:
            entries = [cell(cells[(world, validator, method)]) for method in SIMPLIFIERS]
            lines.append(f"| {world} | {validator} | " + " | ".join(entries) + " |")
    return "\n".join(lines)


def format_trap(rows):
    """The trap's rows as a Markdown table: colliding output paths and segments per world and validator."""
    return _format_cells(rows, lambda r: f"{r['bad_paths']}/{r['paths']} ({r['bad_segments']}/{r['segments']})")


def format_inside(rows):
    """The longest part of a colliding segment inside an obstacle, per world, validator and method."""
    return _format_cells(rows, lambda r: f"{r['max_inside']:.1f}" if r["bad_segments"] else "-")


def format_lengths(rows):
    """Mean output/input length per world, validator and method, as a Markdown table."""
    return _format_cells(rows, lambda r: f"{100 * r['length_ratio']:.1f}%")


# -- long runs --------------------------------------------------------------------------------------------

def _rss_kib():
    with open("/proc/self/status", encoding="ascii") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise OSError("VmRSS not found in /proc/self/status")


def _plan_and_rewire(world, time_limit):
    """One cycle: a fresh SimpleSetup, RRT, PTR, and an exact check of the result. True if a path was found."""
    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    planner = og.RRT(si)
    planner.setRange(world.step)
    ss.setPlanner(planner)
    ss.solve(time_limit)
    if not ss.haveExactSolutionPath():
        return False
    path = ss.getSolutionPath()
    PostTriangularRewiring(si).shorten(path)
    if not world.path_free(path_to_array(path)):
        raise AssertionError(f"PTR returned a colliding path on {world.name}")
    return True


def longrun(*, cycles=DEFAULT_CYCLES, seed=DEFAULT_SEED, samples=DEFAULT_SAMPLES, time_limit=DEFAULT_PLAN_TIME,
            report=None):
    """Run ``cycles`` plan-and-rewire cycles over the bundled maps in this process; sample RSS.

    Returns ``dict(cycles, solved, rss_kib=[(cycle, kib), ...], seconds)``;
    ``report(line)`` is called at every sample when given.
    """
    if isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 1:
        raise ParameterError(f"cycles {cycles!r} must be an integer >= 1")
    seed_ompl(seed)
    worlds = [load_map(name) for name in bundled_map_names()]
    every = max(1, cycles // samples)
    rss, solved = [(0, _rss_kib())], 0
    start = time.perf_counter()
    for cycle in range(1, cycles + 1):
        solved += _plan_and_rewire(worlds[cycle % len(worlds)], time_limit)
        if cycle % every == 0 or cycle == cycles:
            gc.collect()
            rss.append((cycle, _rss_kib()))
            if report is not None:
                report(f"cycle {cycle}: RSS {rss[-1][1] / 1024:.1f} MiB")
    return dict(cycles=cycles, solved=solved, rss_kib=rss, seconds=time.perf_counter() - start)


def _longrun_child(args):
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    result = longrun(cycles=args.cycles, seed=args.seed, time_limit=args.time_limit,
                     report=lambda line: print(line, flush=True))
    # RSS after the first sample (imports, maps, OMPL's first allocations) is the baseline
    baseline = result["rss_kib"][1][1]
    values = [kib for _, kib in result["rss_kib"][1:]]
    print(f"cycles {result['cycles']}, solved {result['solved']}, {result['seconds']:.1f} s; "
          f"RSS MiB: start {result['rss_kib'][0][1] / 1024:.1f}, first sample {baseline / 1024:.1f}, "
          f"last {values[-1] / 1024:.1f}, max {max(values) / 1024:.1f}; "
          f"growth after the first sample {(values[-1] - baseline) / 1024:.1f} MiB", flush=True)
    return 0


def _run_longrun(args):
    command = [sys.executable, "-m", "studies.reliability", "longrun", "--in-process", "--cycles", str(args.cycles),
               "--seed", str(args.seed), "--time-limit", str(args.time_limit)]
    child = subprocess.run(command, capture_output=True, text=True)
    sys.stdout.write(child.stdout)
    leaks = [line for line in child.stderr.splitlines() if LEAK_MARKER in line]
    print(f"child exit status {child.returncode}; '{LEAK_MARKER}' lines on its stderr at exit: {len(leaks)}")
    if child.returncode != 0 or leaks:
        sys.stderr.write(child.stderr)
        return 1
    return 0


def _positive_int(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be an integer >= 1")
    return value


def _run_trap(args):
    rows = trap(trials=args.trials, seed=args.seed)
    print(f"Colliding outputs: paths with a colliding segment / paths (colliding segments / segments); "
          f"{args.trials} RRT paths per world, seed {args.seed}\n")
    print(format_trap(rows))
    print("\nLongest part of a colliding segment inside an obstacle (px)\n")
    print(format_inside(rows))
    print("\nMean output length / input length\n")
    print(format_lengths(rows))
    return 0


def _run_scaling(args):
    print(f"PTR on dense valid paths on map1 (RRT path subdivided, jittered by up to {JITTER:g} px; "
          f"seed {args.seed})\n")
    print(format_scaling(scaling(seed=args.seed)))
    print("\nWorst case of the repeated passes (fan_world)\n")
    print(format_worst_case(worst_case()))
    return 0


def build_parser():
    """The parser of ``python -m studies.reliability``."""
    parser = argparse.ArgumentParser(prog="python -m studies.reliability", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("trap", help="colliding segments from OMPL's discrete validator vs the exact one")
    p.add_argument("--trials", type=_positive_int, default=DEFAULT_TRIALS, help="RRT paths per world (default 20)")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, help="ptr_ompl seed (default 0)")
    p.set_defaults(func=_run_trap)
    p = sub.add_parser("longrun", help="plan-and-rewire cycles in a child process: RSS and nanobind leaks")
    p.add_argument("--cycles", type=_positive_int, default=DEFAULT_CYCLES, help="cycles (default 10000)")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, help="ptr_ompl seed (default 0)")
    p.add_argument("--time-limit", type=float, default=DEFAULT_PLAN_TIME, help="RRT time limit per cycle (s)")
    p.add_argument("--in-process", action="store_true", help="run the cycles here (the child's mode)")
    p.set_defaults(func=lambda a: _longrun_child(a) if a.in_process else _run_longrun(a))
    p = sub.add_parser("scaling", help="PTR's checks and time vs path size, and the worst case of its passes")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, help="ptr_ompl seed (default 0)")
    p.set_defaults(func=_run_scaling)
    return parser


def main(argv=None):
    """Entry point of ``python -m studies.reliability``."""
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
