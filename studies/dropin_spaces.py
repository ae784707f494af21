"""TautDropIn against OMPL's simplifyMax in the spaces of issue 16, on copies of the same raw paths.

``python -m studies.dropin_spaces --space dubins|reeds|se2|pixel|chain10 [--trials N] [--seed S]
[--planners RRT RRTConnect] [--repeats R]``

The worlds (each a Python validity checker behind OMPL's default ``DiscreteMotionValidator``):

* ``dubins``, ``reeds``: a car (turning radius 1) in OMPL's Dubins or Reeds-Shepp space, a disc robot
  (radius 0.3) in a 20 x 20 yard with three walls, resolution 0.005, start (1, 1, 0), goal (19, 19, 0);
* ``se2``: a 1.2 x 0.4 box in SE(2) through two doors (1.4 wide) in the walls x = 7 and x = 13 of a
  20 x 20 yard, resolution 0.005, checked exactly (separating axes);
* ``pixel``: the bundled maze image, one Python pixel lookup per state (as ``examples/pixel_checker.py``),
  one state per pixel;
* ``chain10``: a planar chain of 10 unit links (a compound of 10 ``SO2StateSpace``), based at (0, 0), two
  wall blocks; no link may cross a block or another link, resolution 0.01. Stock RRT found no path there
  in 5-15 s (seeds 0-3), RRTConnect does: run it with ``--planners RRTConnect``.

Per planner (stock RRT and RRTConnect, default settings), ``N`` raw paths; on a copy of each, simplifyMax
and TautDropIn. Reported per method: mean length, median validity calls (counted in the checker wrapper),
median CPU time (process time: on a machine shared with other processes wall time was measured at
2.5-3.5x it for a 20 ms call, the short ones less), median wall time inside the checker (each the least of
``--repeats`` runs, 3 by default), how many results collide at 10x the resolution (a fresh
``si`` at resolution / 10, every motion in the path's direction), TautDropIn's median cache hits and its
median calls per phase. Timing figures on a shared machine are noisy; calls are exact.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time

import shapely
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl.adapters import seed_ompl

from .worlds import space_information

__all__ = ["SPACES", "build", "main", "run"]

SPACES = ("dubins", "reeds", "se2", "pixel", "chain10")
PLAN_TIME = 10.0   # seconds a planner gets at most (RRT and RRTConnect stop at their first path)
RECHECK = 10
YARD = 20.0
WALLS = ((5.0, 0.0, 6.0, 14.0), (10.0, 6.0, 11.0, 20.0), (15.0, 0.0, 16.0, 14.0))   # x0, y0, x1, y1
DISC = 0.3
BOX = (1.2, 0.4)
DOOR_WALLS = ((7.0, 0.0, 7.5, 4.3), (7.0, 5.7, 7.5, 20.0), (13.0, 0.0, 13.5, 14.3), (13.0, 15.7, 13.5, 20.0))
LINKS = 10
CHAIN_BLOCKS = ((2.0, 3.0, 4.0, 12.0), (-6.0, -12.0, -3.0, -2.5))


def _disc_free(x, y):
    if not (DISC <= x <= YARD - DISC and DISC <= y <= YARD - DISC):
        return False
    for x0, y0, x1, y1 in WALLS:
        dx = max(x0 - x, 0.0, x - x1)
        dy = max(y0 - y, 0.0, y - y1)
        if dx * dx + dy * dy < DISC * DISC:
            return False
    return True


def _se2_space(space):
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(YARD)
    space.setBounds(bounds)
    return space


def _car(kind):
    space = _se2_space(ob.DubinsStateSpace(1.0) if kind == "dubins" else ob.ReedsSheppStateSpace(1.0))
    return space, (lambda s: _disc_free(s.getX(), s.getY())), 0.005, (1.0, 1.0, 0.0), (19.0, 19.0, 0.0)


def _box():
    hw, hh = BOX[0] / 2, BOX[1] / 2
    reach = math.hypot(hw, hh)

    def free(s):
        # separating axes of the box and each axis-aligned wall: x, y, and the box's own two axes
        x, y, c, n = s.getX(), s.getY(), math.cos(s.getYaw()), math.sin(s.getYaw())
        ex, ey = abs(c) * hw + abs(n) * hh, abs(n) * hw + abs(c) * hh      # the box's half-extents in x and y
        if x - ex < 0.0 or x + ex > YARD or y - ey < 0.0 or y + ey > YARD:
            return False
        for x0, y0, x1, y1 in DOOR_WALLS:
            if x + ex <= x0 or x - ex >= x1 or y + ey <= y0 or y - ey >= y1:
                continue
            if x0 - reach < x < x1 + reach and y0 - reach < y < y1 + reach:
                corners = ((x0 - x, y0 - y), (x1 - x, y0 - y), (x1 - x, y1 - y), (x0 - x, y1 - y))
                us = [c * u + n * v for u, v in corners]
                vs = [-n * u + c * v for u, v in corners]
                if max(us) <= -hw or min(us) >= hw or max(vs) <= -hh or min(vs) >= hh:
                    continue
                return False
        return True

    return _se2_space(ob.SE2StateSpace()), free, 0.005, (2.0, 2.0, 0.0), (18.0, 18.0, 0.0)


def _pixel():
    from PIL import Image

    from ptr_ompl.maps.loading import bundled_dir
    image = Image.open(bundled_dir() / "images" / "maze.pgm").convert("L")
    width, height = image.size
    grid = [[image.getpixel((x, y)) > 127 for x in range(width)] for y in range(height)]
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setLow(1, 0.0)
    bounds.setHigh(0, float(width))
    bounds.setHigh(1, float(height))
    space.setBounds(bounds)

    def free(s):
        return grid[min(int(s[1]), height - 1)][min(int(s[0]), width - 1)]

    return space, free, 1.0 / space.getMaximumExtent(), (5.0, 5.0), (93.0, 93.0)


def _chain():
    space = ob.CompoundStateSpace()
    for _ in range(LINKS):
        space.addSubspace(ob.SO2StateSpace(), 1.0)
    space.lock()
    wall = shapely.union_all([shapely.box(*b) for b in CHAIN_BLOCKS])
    shapely.prepare(wall)

    def free(s):
        pts, x, y, a = [(0.0, 0.0)], 0.0, 0.0, 0.0
        for i in range(LINKS):
            a += s[i].value
            x, y = x + math.cos(a), y + math.sin(a)
            pts.append((x, y))
        line = shapely.LineString(pts)
        return line.is_simple and not wall.intersects(line)     # links cross no wall and no other link

    start = (0.0,) * LINKS                      # stretched along +x, below the first block
    goal = (2.0,) + (0.0,) * (LINKS - 1)        # stretched up and left: turning the base sweeps through the block
    return space, free, 0.01, start, goal


def build(kind):
    """``(space, free(state) -> bool, resolution, start values, goal values)`` of world ``kind``."""
    if kind in ("dubins", "reeds"):
        return _car(kind)
    return {"se2": _box, "pixel": _pixel, "chain10": _chain}[kind]()


def _write(space, state, values):
    from ptr_ompl.adapters.spaces import state_writer
    state_writer(space)(state, values)


def _plan(space, checker, resolution, start, goal, planner, seconds):
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(checker)
    ss.getSpaceInformation().setStateValidityCheckingResolution(resolution)
    s, g = ss.getSpaceInformation().allocState(), ss.getSpaceInformation().allocState()
    _write(space, s, start)
    _write(space, g, goal)
    ss.setStartAndGoalStates(s, g)
    ss.setPlanner(getattr(og, planner)(ss.getSpaceInformation()))
    ss.solve(seconds)
    return ss if ss.haveExactSolutionPath() else None


def _collides(fine, path):
    states = path.getStates()
    return any(not fine.checkMotion(states[i], states[i + 1]) for i in range(len(states) - 1))


def _measure(method, space, free, resolution, raw, fine, seed, repeats):
    """One method on copies of ``raw``, ``repeats`` times (OMPL seeded alike): the figures of the first run,
    the least CPU time and checker time of all (the least is the one the other processes disturbed least)."""
    from ptr_ompl.postprocessors import TautDropIn
    best = None
    for _ in range(repeats):
        seed_ompl(seed)
        si, checker = space_information(space, free, resolution, counted=True)
        path = og.PathGeometric(si, list(raw.getStates()))
        stats = None
        t = time.process_time()
        if method == "simplifyMax":
            og.PathSimplifier(si).simplifyMax(path)
        else:
            processor = TautDropIn(si)
            processor.shorten(path)
            stats = processor.last_stats.extras
        elapsed = time.process_time() - t
        if best is None:
            best = {"length": path.length(), "calls": checker.calls, "time": elapsed, "checker": checker.seconds,
                    "collides": _collides(fine, path), "hits": stats.cache_hits if stats else 0,
                    "phases": dict(stats.phase_calls) if stats else {}}
        else:
            best["time"], best["checker"] = min(best["time"], elapsed), min(best["checker"], checker.seconds)
    return best


def run(kind, trials, seed, planners=("RRT", "RRTConnect"), repeats=3):
    """Rows ``(planner, method, record list)``; each record a dict of one result's figures."""
    space, free, resolution, start, goal = build(kind)
    out = []
    for planner in planners:
        records = {"simplifyMax": [], "TautDropIn": []}
        for trial in range(trials):
            seed_ompl(seed + trial)
            ss = _plan(space, free, resolution, start, goal, planner, PLAN_TIME)
            if ss is None:
                continue
            raw = og.PathGeometric(ss.getSolutionPath())
            fine, _ = space_information(space, free, resolution / RECHECK)
            for method, recs in records.items():
                recs.append(_measure(method, space, free, resolution, raw, fine, seed + trial, repeats))
        out.extend((planner, method, recs) for method, recs in records.items())
    return out


def format_rows(rows):
    lines = [(f"{'planner':11s}{'method':12s}{'n':>3s}{'length':>9s}{'calls':>8s}{'cpu ms':>8s}{'chk ms':>8s}"
             f"{'10x':>5s}{'hits':>7s}  phases")]
    for planner, method, recs in rows:
        if not recs:
            lines.append(f"{planner:11s}{method:12s}  0 (no path)")
            continue
        med = {k: statistics.median(r[k] for r in recs) for k in ("calls", "time", "checker", "hits")}
        phases = {p: statistics.median(r["phases"].get(p, 0) for r in recs) for p in recs[0]["phases"]}
        lines.append(f"{planner:11s}{method:12s}{len(recs):3d}{statistics.mean(r['length'] for r in recs):9.3f}"
                     f"{med['calls']:8.0f}{1e3 * med['time']:8.1f}{1e3 * med['checker']:8.1f}"
                     f"{sum(r['collides'] for r in recs):5d}{med['hits']:7.0f}  "
                     + " ".join(f"{p}={v:g}" for p, v in phases.items()))
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m studies.dropin_spaces", description=__doc__.splitlines()[0])
    parser.add_argument("--space", choices=SPACES, required=True)
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=3, help="runs per method and path; the least time counts")
    parser.add_argument("--planners", nargs="+", default=["RRT", "RRTConnect"], choices=["RRT", "RRTConnect"])
    args = parser.parse_args(argv)
    if args.trials < 1 or args.repeats < 1:
        print(f"{parser.prog}: error: --trials {args.trials} and --repeats {args.repeats} must be >= 1", file=sys.stderr)
        return 2
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    print(f"{args.space}: {args.trials} trials, seed {args.seed}")
    print(format_rows(run(args.space, args.trials, args.seed, args.planners, args.repeats)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
