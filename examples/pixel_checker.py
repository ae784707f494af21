#!/usr/bin/env python3
"""A user's own OMPL script on an image, written as OMPL's ``Point2DPlanning.py`` demo, with ptr_ompl added.

The script knows nothing of ptr_ompl's maps: it loads a PPM with ``ou.PPM``,
checks a state by looking up its pixel (free when every channel is above 127),
leaves OMPL's ``DiscreteMotionValidator`` in place at one state per pixel
(resolution 1 / extent), and plans with stock ``og.RRT`` at its default range.
Then it shortens copies of the same RRT path with OMPL's ``simplifyMax`` and
with ptr_ompl's ``PostTriangularRewiring`` and ``TautDropIn``, and prints what
each cost in validity-checker calls (counted in the checker, as a user would
count them) and in milliseconds (the RRT row: its planning time), the length it reached and whether the result passes ``path.check()``
(simplifyMax's does not always). Adding ptr_ompl took two lines, marked
``# ptr_ompl``.

Run ``python examples/pixel_checker.py`` (the bundled maze image, written out as
a PPM first) or ``--image FILE.ppm --start X Y --goal X Y`` (pixel coordinates:
x the column, y the row, as in the demo).
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl  # ptr_ompl (1 of 2)

# The bundled maze (the default image; a user's script would name its own file).
MAZE = ptr_ompl.maps.loading.bundled_dir() / "images" / "maze.pgm"
# Corner cells of the bundled maze, in pixels (the maze's 6-px corridors start at pixel 2).
MAZE_START = (5.0, 5.0)
MAZE_GOAL = (93.0, 93.0)
DEFAULT_SEED = 0
DEFAULT_TIME_LIMIT = 20.0


class Plane2DEnvironment:
    """OMPL's Point2DPlanning.py environment: a PPM image, one pixel lookup per state."""

    def __init__(self, ppm_file):
        self.ppm = ou.PPM()
        self.ppm.loadFile(str(ppm_file))
        self.width, self.height = self.ppm.getWidth(), self.ppm.getHeight()
        self.calls = 0

    def is_state_valid(self, state):
        self.calls += 1
        w = min(int(state[0]), self.width - 1)
        h = min(int(state[1]), self.height - 1)
        c = self.ppm.getPixel(h, w)
        return c.red > 127 and c.green > 127 and c.blue > 127


def plan(env, start, goal, time_limit):
    """RRT on the image as the demo sets it up; the SimpleSetup (None when RRT finds no exact path)."""
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setLow(1, 0.0)
    bounds.setHigh(0, float(env.width))
    bounds.setHigh(1, float(env.height))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(env.is_state_valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(1.0 / space.getMaximumExtent())
    s, g = si.allocState(), si.allocState()
    s[0], s[1] = start
    g[0], g[1] = goal
    ss.setStartAndGoalStates(s, g)
    ss.setPlanner(og.RRT(si))
    ss.solve(time_limit)
    return ss if ss.haveExactSolutionPath() else None


def shorten(env, ss):
    """Each method on its own copy of the RRT path: ``(name, calls, ms, length, states, valid)`` rows."""
    si = ss.getSpaceInformation()
    raw = ss.getSolutionPath()
    rows = [("RRT", None, 1000.0 * ss.getLastPlanComputationTime(), raw.length(), raw.getStateCount(), raw.check())]
    methods = {
        "OMPL simplifyMax": lambda p: og.PathSimplifier(si).simplifyMax(p),
        "ptr_ompl PTR": lambda p: ptr_ompl.PostTriangularRewiring(si).shorten(p),
        "ptr_ompl TautDropIn": lambda p: ptr_ompl.TautDropIn(si).shorten(p),  # ptr_ompl (2 of 2)
    }
    for name, run in methods.items():
        path = og.PathGeometric(raw)
        before = env.calls
        start = time.perf_counter()
        run(path)
        ms = 1000.0 * (time.perf_counter() - start)
        calls = env.calls - before
        rows.append((name, calls, ms, path.length(), path.getStateCount(), path.check()))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--image", type=Path, default=None, help="a PPM image (default: the bundled maze)")
    parser.add_argument("--start", nargs=2, type=float, metavar=("X", "Y"), default=None)
    parser.add_argument("--goal", nargs=2, type=float, metavar=("X", "Y"), default=None)
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help="OMPL is seeded with seed + 1 (default 0)")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        help=f"RRT's time limit in seconds (default {DEFAULT_TIME_LIMIT:g})")
    args = parser.parse_args(argv)
    if args.image is None and (args.start or args.goal):
        parser.error("--start and --goal need --image (the bundled maze has its own)")
    if args.image is not None and not (args.start and args.goal):
        parser.error("--image needs --start X Y and --goal X Y")
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(args.seed + 1)
    with tempfile.TemporaryDirectory() as tmp:
        image = args.image
        if image is None:
            from PIL import Image  # a dependency of ptr_ompl: OMPL's PPM reader takes only colour PPM

            image = Path(tmp) / "maze.ppm"
            Image.open(MAZE).convert("RGB").save(image)
        if not image.is_file():
            print(f"{parser.prog}: error: {image}: no such image", file=sys.stderr)
            return 2
        env = Plane2DEnvironment(image)
        start, goal = (args.start, args.goal) if args.image is not None else (MAZE_START, MAZE_GOAL)
        for label, (x, y) in (("start", start), ("goal", goal)):
            if not (0 <= x < env.width and 0 <= y < env.height):
                print(f"{parser.prog}: error: {label} ({x:g}, {y:g}) lies outside the {env.width} x {env.height} "
                      "image", file=sys.stderr)
                return 2
            if not env.is_state_valid((x, y)):
                print(f"{parser.prog}: error: {label} ({x:g}, {y:g}) lies on an occupied pixel", file=sys.stderr)
                return 2
        ss = plan(env, start, goal, args.time_limit)
        if ss is None:
            print(f"RRT found no exact solution in {args.time_limit:g} s")
            return 1
        try:
            rows = shorten(env, ss)
        except ptr_ompl.PtrOmplError as exc:
            print(f"{parser.prog}: error: {exc}", file=sys.stderr)
            return 2
    extent = ss.getStateSpace().getMaximumExtent()
    print(f"{image.name}: {env.width} x {env.height} px, seed {args.seed}, one pixel lookup per state, "
          f"motion resolution 1/{extent:.1f} of the extent (one state per pixel)")
    print(f"{'method':22s}{'validity calls':>15s}{'ms':>9s}{'length':>10s}{'states':>8s}  valid")
    for name, calls, ms, length, states, valid in rows:
        print(f"{name:22s}{'-' if calls is None else calls:>15}{ms:9.1f}{length:10.2f}{states:8d}  {valid}")
    # OMPL's simplifyMax may return a path its own check refuses (it warns "may slightly touch on an
    # invalid region"); that is OMPL's result, shown as it is. A ptr_ompl result must be valid.
    return 0 if all(valid for name, *_, valid in rows if not name.startswith("OMPL")) else 1


if __name__ == "__main__":
    sys.exit(main())
