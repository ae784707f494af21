#!/usr/bin/env python3
"""Post Triangular Rewiring dropped into an ordinary OMPL script.

Two scenarios, each planned with RRT through ``og.SimpleSetup`` and then
shortened by PTR. Adding PTR to the script took two lines, marked ``# PTR``:

* ``polygon``: a ptr_ompl polygon map (a bundled map by name, or a map file),
  whose SimpleSetup has exact polygon checkers;
* ``circles``: OMPL's own 2-D circles world (``examples/data/circle_obstacles.txt``,
  from OMPL's test resources), which ptr_ompl did not make: a plain Python
  validity callback and OMPL's default discrete motion validator. PTR sees it
  only through ``si.checkMotion``.

Run ``python examples/drop_in.py`` (both scenarios) or ``--world circles``.
Both scenarios draw from the one generator seeded by ``--seed``, so a
scenario run alone plans another RRT path than the same one run after the other.
"""

import argparse
import sys
from pathlib import Path

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl  # PTR (1 of 2)

DATA_DIR = Path(__file__).resolve().parent / "data"
CIRCLES_FILE = DATA_DIR / "circle_obstacles.txt"
# OMPL's own 2dpath_simplifying test uses this validity checking resolution
# for the circles world (a fraction of the space's extent, about 0.18 m here).
CIRCLES_RESOLUTION = 0.002
# Query 8 of OMPL's circle_queries.txt: it crosses the whole world.
CIRCLES_START = (60.0969, -4.22661)
CIRCLES_GOAL = (5.91287, 29.384)
# RRT's range, about the paper's ratio of step to map size (30 px on 600 px);
# OMPL's default (a fifth of the extent) gives paths of a handful of states.
CIRCLES_RANGE = 3.0
DEFAULT_MAP = "map1"
DEFAULT_SEED = 0
MAX_SEED = 2**32 - 2  # OMPL keeps 32 bits of its seed, which is seed + 1
DEFAULT_TIME_LIMIT = 10.0
WORLDS = ("polygon", "circles", "both")


def plan_and_shorten(title, ss, time_limit, planner_range):
    """Plan with RRT, apply PTR to the solution, print both; True when the result is a valid path."""
    planner = og.RRT(ss.getSpaceInformation())
    planner.setRange(planner_range)
    ss.setPlanner(planner)
    ss.solve(time_limit)
    print(title)
    if not ss.haveExactSolutionPath():
        print(f"  RRT found no exact solution in {time_limit:g} s")
        return False
    path = ss.getSolutionPath()
    si = ss.getSpaceInformation()
    before_length, before_states = path.length(), path.getStateCount()

    ptr_ompl.PostTriangularRewiring(si).shorten(path)  # PTR (2 of 2)

    valid = path.check()
    print(f"  before PTR: length {before_length:.4f}, {before_states} states")
    print(f"  after PTR:  length {path.length():.4f}, {path.getStateCount()} states "
          f"({100.0 * path.length() / before_length:.1f}% of RRT; path valid: {valid})")
    return valid


def plan_on_polygon_map(map_name, time_limit):
    """A ptr_ompl polygon map: its SimpleSetup has exact polygon checkers."""
    world = ptr_ompl.load_map(map_name)
    title = (f"polygon map {world.name!r} ({len(world.obstacles)} obstacles, exact polygon checkers, "
             f"RRT range {world.step:g})")
    return plan_and_shorten(title, world.simple_setup(), time_limit, world.step)


def read_circles(filename):
    """The circles ``(x, y, r)`` of OMPL's circle_obstacles.txt (two header lines, then ``index x y r``)."""
    lines = Path(filename).read_text(encoding="utf-8").splitlines()[2:]
    return [tuple(float(v) for v in line.split()[1:4]) for line in lines if line.strip()]


def plan_on_ompl_circles(time_limit):
    """OMPL's circles world: a Python validity callback and OMPL's discrete motion validator."""
    circles = read_circles(CIRCLES_FILE)
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    # The world is the bounding box of the circles, as in OMPL's test.
    for axis in (0, 1):
        bounds.setLow(axis, min(c[axis] - c[2] for c in circles))
        bounds.setHigh(axis, max(c[axis] + c[2] for c in circles))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(
        lambda s: all((s[0] - x) ** 2 + (s[1] - y) ** 2 >= r * r for x, y, r in circles))
    si = ss.getSpaceInformation()
    # No motion validator is set: OMPL's DiscreteMotionValidator checks states
    # along each motion, spaced by this fraction of the space's extent.
    si.setStateValidityCheckingResolution(CIRCLES_RESOLUTION)
    start, goal = si.allocState(), si.allocState()
    start[0], start[1] = CIRCLES_START
    goal[0], goal[1] = CIRCLES_GOAL
    ss.setStartAndGoalStates(start, goal)
    title = (f"OMPL circles world ({len(circles)} circles, Python validity callback, discrete motion "
             f"validator at resolution {CIRCLES_RESOLUTION:g}, RRT range {CIRCLES_RANGE:g})")
    return plan_and_shorten(title, ss, time_limit, CIRCLES_RANGE)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", choices=WORLDS, default="both", help="scenario to run (default both)")
    parser.add_argument("--map", default=DEFAULT_MAP,
                        help=f"bundled map name or map file for the polygon scenario (default {DEFAULT_MAP})")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED,
                        help="random seed; OMPL is seeded with seed + 1 (default 0)")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        help=f"RRT time limit per scenario, in seconds (default {DEFAULT_TIME_LIMIT:g})")
    args = parser.parse_args(argv)
    if not 0 <= args.seed <= MAX_SEED:
        parser.error(f"--seed {args.seed} must lie in [0, {MAX_SEED}]")

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(args.seed + 1)  # OMPL has no seed 0; seed s is OMPL's s + 1, as in ptr_ompl
    print(f"seed {args.seed}")
    ok = True
    try:
        if args.world in ("polygon", "both"):
            ok &= plan_on_polygon_map(args.map, args.time_limit)
        if args.world in ("circles", "both"):
            ok &= plan_on_ompl_circles(args.time_limit)
    except ptr_ompl.PtrOmplError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
