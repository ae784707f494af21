"""Validity-checker calls and lengths of post-processors through a plain ``si`` (the drop-in case).

``python -m studies.dropin_study [--trials N] [--seed S] [--maps map1 ...] [--methods ...]``

For each bundled map, ``N`` RRT paths (range ``world.step``) are planned with
the exact checkers; each post-processor then shortens a copy of every path on
a ``SpaceInformation`` that has only the map's state checker (``world.is_free``
as a counted Python callable) behind OMPL's default ``DiscreteMotionValidator``
at resolution 0.01. Reported per map and method: median validity-checker calls
(counted inside the checker), mean length / the best mean length of a method
whose results all pass the run's own checker, median time, and how many
results collide when re-checked on the same states at 10x the resolution
(0.001) and exactly (``world.segment_free`` on every segment). A second table
gives a drop-in post-processor's median calls per phase (``DropInCounts.phase_calls``:
input validation, jumps, corner cuts, final gate). ``--mazes N``: generated raster
mazes with a pixel checker instead (:func:`run_mazes`).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl.adapters import path_from_array, path_to_array, seed_ompl
from ptr_ompl.maps import bundled_map_names, load_map

from .worlds import (DEFAULT_RESOLUTION, counted_space_information, discrete_space_information, plan_exact_path,
                     space_information)

__all__ = ["run_study", "run_mazes", "make_maze", "maze_space_information", "format_table", "format_phases", "main",
           "METHODS"]

RECHECK_FACTOR = 10
METHODS = ("reduceVertices", "simplifyMax", "PTR", "VertexPulling", "TautDropIn")


def _run_method(si, path, method):
    from ptr_ompl.postprocessors import POST_PROCESSORS
    if method == "input":                   # the planner's path itself, for reference
        return
    if method in ("reduceVertices", "simplifyMax", "partialShortcutPath"):
        getattr(og.PathSimplifier(si), method)(path)
    else:
        name, _, options = method.partition(":")
        kwargs = {}
        for item in filter(None, options.split(",")):
            key, _, value = item.partition("=")
            kwargs[key] = None if value == "None" else (float(value) if "." in value else int(value))
        processor = POST_PROCESSORS[name](si, **kwargs)
        processor.shorten(path)
        return processor.last_stats.extras             # TautDropIn's DropInCounts, else None


def _path_length(xy):
    return float(np.hypot(*np.diff(xy, axis=0).T).sum())


def _segments_ok(si, xy):
    path = path_from_array(si, xy)
    states = path.getStates()
    ok = all(si.isValid(s) for s in states) and all(si.checkMotion(states[i], states[i + 1])
                                                      for i in range(len(states) - 1))
    del states
    return ok


def _measure(name, methods, inputs, si, counter, fine, exact_free, seed_base, report):
    """One row per method on the planned ``inputs``: calls, lengths, times and re-check failures.

    ``fine`` is the 10x finer space, ``exact_free(xy)`` the exact check of a result. Every method sees
    the same OMPL random stream per trial (``seed_base + trial``: simplifyMax is randomized).
    """
    rows = []
    for method in methods:
        row = dict(map=name, method=method, calls=[], lengths=[], seconds=[], own_fail=0, fine_fail=0,
                   exact_fail=0, paths=len(inputs), phases=[])
        for trial, xy in enumerate(inputs):
            seed_ompl((seed_base + trial) % 1_000_000)
            path = path_from_array(si, xy)
            counter.reset()
            start = time.perf_counter()
            dstats = _run_method(si, path, method)
            row["seconds"].append(time.perf_counter() - start)
            if dstats is not None:
                row["phases"].append(dict(dstats.phase_calls))
            row["calls"].append(counter.calls)
            out = path_to_array(path)
            del path
            row["lengths"].append(_path_length(out))
            row["own_fail"] += not _segments_ok(si, out)
            row["fine_fail"] += not _segments_ok(fine, out)
            row["exact_fail"] += not exact_free(out)
        rows.append(row)
        if report is not None:
            report(row)
    return rows


def run_study(*, trials=20, seed=0, maps=None, methods=METHODS, resolution=DEFAULT_RESOLUTION,
              time_limit=2.0, report=None):
    """One row per (map, method): calls, lengths, times and re-check failures (lists, one entry per trial).

    A method is an OMPL simplifier's name or a registered post-processor's,
    optionally with keywords: ``"TautDropIn:recheck=2"``.
    """
    maps = list(bundled_map_names()) if maps is None else list(maps)
    rows = []
    for name in maps:
        world = load_map(name)
        seed_ompl(seed * 31 + maps.index(name))
        inputs = [plan_exact_path(world, time_limit=time_limit) for _ in range(trials)]
        inputs = [xy for xy in inputs if xy is not None]
        si, counter = counted_space_information(world, resolution)
        fine = discrete_space_information(world, resolution / RECHECK_FACTOR)
        rows += _measure(name, methods, inputs, si, counter, fine, world.path_free,
                         seed * 7919 + 1000 * maps.index(name), report)
    return rows


# -- raster mazes with a pixel checker (as OMPL's Point2DPlanning.py), drawn by nobody here ---------------

def make_maze(cells, corridor, rng):
    """A perfect maze (depth-first) of ``cells`` x ``cells``: bool ``free[y, x]``, corridors ``corridor`` px wide."""
    size = cells * 2 + 1
    grid = np.zeros((size, size), dtype=bool)
    stack, seen = [(0, 0)], {(0, 0)}
    grid[1, 1] = True
    while stack:
        x, y = stack[-1]
        options = [(x + dx, y + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                   if 0 <= x + dx < cells and 0 <= y + dy < cells and (x + dx, y + dy) not in seen]
        if not options:
            stack.pop()
            continue
        nx, ny = options[int(rng.integers(len(options)))]
        grid[2 * ny + 1, 2 * nx + 1] = True
        grid[y + ny + 1, x + nx + 1] = True
        seen.add((nx, ny))
        stack.append((nx, ny))
    return np.kron(grid, np.ones((corridor, corridor), dtype=bool))


def maze_space_information(free, resolution=None):
    """R^2 over a raster: a counted pixel-lookup checker behind OMPL's discrete validator (default 1/extent).

    Returns ``(si, checker)``, ``checker`` a :class:`~ptr_ompl.adapters.CountingValidityChecker`
    (:func:`~studies.worlds.space_information`).
    """
    h, w = free.shape
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setHigh(0, float(w))
    bounds.setLow(1, 0.0)
    bounds.setHigh(1, float(h))
    space.setBounds(bounds)

    def pixel_free(state):
        x, y = int(state[0]), int(state[1])
        return 0 <= x < w and 0 <= y < h and bool(free[y, x])

    return space_information(space, pixel_free, 1.0 / space.getMaximumExtent() if resolution is None else resolution,
                             counted=True)


def _plan_maze(si, start, goal, time_limit):
    ss = og.SimpleSetup(si)
    a, b = si.allocState(), si.allocState()
    a[0], a[1] = start
    b[0], b[1] = goal
    ss.setStartAndGoalStates(a, b)
    ss.setPlanner(og.RRT(si))                     # default range, as a new user would
    ss.solve(time_limit)
    if not ss.haveExactSolutionPath():
        return None
    return path_to_array(ss.getSolutionPath())


def run_mazes(*, mazes=4, trials=10, seed=0, methods=METHODS, cells=9, corridor=25, time_limit=5.0, report=None):
    """Like :func:`run_study` on generated mazes (450 x 450 px by default), pixel checker at 1/extent.

    The 10x re-check uses resolution 0.1/extent; ``exact_fail`` counts results
    with a pixel-level collision on a 0.05-px walk.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for m in range(mazes):
        free = make_maze(cells, corridor, rng)
        name = f"maze{m}"
        si, counter = maze_space_information(free)
        fine, _ = maze_space_information(free, 0.1 / si.getMaximumExtent())
        c = 1.5 * corridor
        start, goal = (c, c), (free.shape[1] - c, free.shape[0] - c)
        seed_ompl(seed * 31 + m)
        inputs = [_plan_maze(si, start, goal, time_limit) for _ in range(trials)]
        inputs = [xy for xy in inputs if xy is not None]
        rows += _measure(name, methods, inputs, si, counter, fine, lambda xy: _pixel_path_free(free, xy),
                         seed * 7919 + 1000 * (m + 10), report)
    return rows


def _pixel_path_free(free, xy, spacing=0.05):
    h, w = free.shape
    for a, b in zip(xy[:-1], xy[1:]):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / spacing)))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        pts = a + t * (b - a)
        x, y = pts[:, 0].astype(int), pts[:, 1].astype(int)
        if ((x < 0) | (x >= w) | (y < 0) | (y >= h)).any() or not free[y, x].all():
            return False
    return True


def format_table(rows):
    """Markdown: per map and method, median calls, mean length / simplifyMax's and / best passing mean."""
    lines = ["| map | method | median isValid calls | mean length | / simplifyMax | / best passing | "
             "median ms | fail own | fail 10x | fail exact |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for name in dict.fromkeys(r["map"] for r in rows):
        group = [r for r in rows if r["map"] == name]
        means = {r["method"]: statistics.fmean(r["lengths"]) for r in group}
        passing = [means[r["method"]] for r in group if r["own_fail"] == 0]
        best = min(passing) if passing else float("nan")
        ref = means.get("simplifyMax", float("nan"))
        for r in group:
            m = means[r["method"]]
            lines.append(f"| {name} | {r['method']} | {statistics.median(r['calls']):,.0f} | {m:.1f} | {m / ref:.4f} "
                         f"| {m / best:.4f} | {1e3 * statistics.median(r['seconds']):.1f} | {r['own_fail']}/{r['paths']} "
                         f"| {r['fine_fail']}/{r['paths']} | {r['exact_fail']}/{r['paths']} |")
    return "\n".join(lines)


def format_phases(rows):
    """Markdown: per map and drop-in method, median validity calls per phase (input, jumps, cuts, gate)."""
    lines = ["| map | method | input | jumps | cuts | gate |", "| --- | --- | ---: | ---: | ---: | ---: |"]
    for r in rows:
        if r["phases"]:
            cells = [statistics.median(p.get(k, 0) for p in r["phases"]) for k in ("input", "jumps", "cuts", "gate")]
            lines.append(f"| {r['map']} | {r['method']} | " + " | ".join(f"{c:,.0f}" for c in cells) + " |")
    return "\n".join(lines) if len(lines) > 2 else ""


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m studies.dropin_study", description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--maps", nargs="+", default=None)
    parser.add_argument("--methods", nargs="+", default=list(METHODS))
    parser.add_argument("--resolution", type=float, default=DEFAULT_RESOLUTION)
    parser.add_argument("--mazes", type=int, default=0,
                        help="instead of the bundled maps: this many generated 450 x 450 px mazes, pixel checker")
    args = parser.parse_args(argv)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    if args.mazes:
        rows = run_mazes(mazes=args.mazes, trials=args.trials, seed=args.seed, methods=args.methods,
                         report=lambda r: print(f"# {r['map']} {r['method']} done", file=sys.stderr, flush=True))
        print(f"Drop-in case on {args.mazes} generated mazes (475 x 475 px: 9 x 9 cells, corridors 25 px): pixel checker behind "
              f"OMPL's DiscreteMotionValidator at 1/extent; RRT at its default range, {args.trials} trials per maze, "
              f"seed {args.seed}; 'fail exact' = a pixel-level collision on a 0.05 px walk\n")
        print(format_table(rows))
        print("\n" + format_phases(rows))
        return 0
    rows = run_study(trials=args.trials, seed=args.seed, maps=args.maps, methods=args.methods,
                     resolution=args.resolution,
                     report=lambda r: print(f"# {r['map']} {r['method']} done", file=sys.stderr, flush=True))
    print(f"Drop-in case: world.is_free behind OMPL's DiscreteMotionValidator at resolution {args.resolution:g}; "
          f"RRT (range = step) paths, {args.trials} trials per map, seed {args.seed}\n")
    print(format_table(rows))
    print("\n" + format_phases(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
