#!/usr/bin/env python3
"""Post Triangular Rewiring on state spaces other than the plane.

PTR needs two things from a space, and OMPL's ``SpaceInformation`` has both:

* a motion validator, ``si.checkMotion(a, b)``, to decide whether a waypoint
  can be skipped (the only question PTR asks about the world);
* a metric obeying the triangle inequality, ``si.distance``, which is what
  makes every deletion keep the path no longer (PTR never computes a distance
  itself: it is the reason the result is shorter, in the space's own metric).

It needs no coordinates and no obstacle geometry: states are opaque objects
handed back to ``checkMotion``. Two scenarios show it:

* ``se2``: a small oriented box in SE(2) among rectangles, with a Python
  validity callback and OMPL's default discrete motion validator;
* ``r3``: a point in R^3 among boxes, with an exact Python ``MotionValidator``
  (a segment-box test) that counts its calls, so the count can be compared
  with the checks PTR reports.

Run ``python examples/other_spaces.py`` (both) or ``--space se2``.
"""

import argparse
import math
import sys

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl

DEFAULT_SEED = 0
MAX_SEED = 2**32 - 2  # OMPL keeps 32 bits of its seed, which is seed + 1
DEFAULT_TIME_LIMIT = 10.0
SPACES = ("se2", "r3", "both")

# SE(2): a 10 x 10 room split by two walls, each with a door 0.9 wide;
# the box is 1.2 long and 0.4 wide, so it fits through a door only roughly end-on.
SE2_SIZE = 10.0
SE2_OBSTACLES = (            # (xmin, ymin, xmax, ymax)
    (3.0, 0.0, 3.6, 4.55),
    (3.0, 5.45, 3.6, 10.0),
    (6.4, 0.0, 7.0, 1.55),
    (6.4, 2.45, 7.0, 10.0),
)
SE2_BOX_HALF_LENGTH = 0.6
SE2_BOX_HALF_WIDTH = 0.2
SE2_START = (1.0, 8.0, 0.0)   # x, y, yaw
SE2_GOAL = (9.0, 8.0, math.pi / 2)
# Discrete motion checking step, as a fraction of the space's extent (about
# 0.08 here): far below the walls' 0.6 thickness, so no motion jumps a wall;
# between two samples a corner can still clip a wall slightly, the usual
# approximation of a discrete validator.
SE2_RESOLUTION = 0.005
SE2_RANGE = 0.5

# R^3: a 10 x 10 x 10 room with three boxes in the way.
R3_SIZE = 10.0
R3_OBSTACLES = (             # (low corner, high corner)
    ((2.0, 0.0, 0.0), (3.0, 8.0, 10.0)),
    ((4.5, 2.0, 0.0), (5.5, 10.0, 10.0)),
    ((7.0, 0.0, 2.0), (8.0, 10.0, 10.0)),
)
R3_START = (1.0, 1.0, 5.0)
R3_GOAL = (9.0, 9.0, 1.0)
R3_RANGE = 0.5


def box_corners(x, y, yaw):
    """The four corners of the robot box at pose ``(x, y, yaw)``."""
    c, s = math.cos(yaw), math.sin(yaw)
    return [(x + c * u - s * v, y + s * u + c * v)
            for u, v in ((SE2_BOX_HALF_LENGTH, SE2_BOX_HALF_WIDTH), (-SE2_BOX_HALF_LENGTH, SE2_BOX_HALF_WIDTH),
                         (-SE2_BOX_HALF_LENGTH, -SE2_BOX_HALF_WIDTH), (SE2_BOX_HALF_LENGTH, -SE2_BOX_HALF_WIDTH))]


def box_hits_rectangle(corners, yaw, rect):
    """True when the oriented box overlaps the interior of an axis-aligned rectangle.

    Separating axis test: two convex shapes are disjoint iff their projections
    are disjoint on one of their edge normals (here x, y and the box's two axes).
    """
    xmin, ymin, xmax, ymax = rect
    if max(p[0] for p in corners) <= xmin or min(p[0] for p in corners) >= xmax:
        return False
    if max(p[1] for p in corners) <= ymin or min(p[1] for p in corners) >= ymax:
        return False
    rect_corners = ((xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax))
    for ax, ay in ((math.cos(yaw), math.sin(yaw)), (-math.sin(yaw), math.cos(yaw))):
        box = [ax * p[0] + ay * p[1] for p in corners]
        other = [ax * p[0] + ay * p[1] for p in rect_corners]
        if max(box) <= min(other) or min(box) >= max(other):
            return False
    return True


def se2_is_valid(state):
    """Validity of a pose: the whole box inside the room and clear of every wall."""
    x, y, yaw = state.getX(), state.getY(), state.getYaw()
    corners = box_corners(x, y, yaw)
    if any(not (0.0 <= px <= SE2_SIZE and 0.0 <= py <= SE2_SIZE) for px, py in corners):
        return False
    return not any(box_hits_rectangle(corners, yaw, rect) for rect in SE2_OBSTACLES)


def square_bounds(dim, size):
    """Bounds ``[0, size]`` on each of ``dim`` axes."""
    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(0.0)
    bounds.setHigh(size)
    return bounds


def plan_in_se2(time_limit):
    """An oriented box in SE(2): a Python validity callback, OMPL's discrete motion validator."""
    space = ob.SE2StateSpace()
    space.setBounds(square_bounds(2, SE2_SIZE))
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(se2_is_valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(SE2_RESOLUTION)
    start, goal = si.allocState(), si.allocState()
    for state, (x, y, yaw) in ((start, SE2_START), (goal, SE2_GOAL)):
        state.setXY(x, y)
        state.setYaw(yaw)
    ss.setStartAndGoalStates(start, goal)
    weights = ", ".join(f"{w:g}" for w in space.getSubspaceWeights())
    title = (f"SE(2), a {2 * SE2_BOX_HALF_LENGTH:g} x {2 * SE2_BOX_HALF_WIDTH:g} box through two doors "
             f"({len(SE2_OBSTACLES)} rectangles; metric: weighted sum of R^2 and SO(2) distances, weights "
             f"{weights}; OMPL's discrete motion validator at resolution {SE2_RESOLUTION:g})")
    return plan_and_shorten(title, ss, time_limit, SE2_RANGE, show_refused_clearance=True)


def segment_hits_box(p, q, low, high):
    """True when the segment ``p``-``q`` enters the open box ``low < x < high`` (slab method, exact)."""
    enter, leave = 0.0, 1.0
    for a, b, lo, hi in zip(p, q, low, high):
        d = b - a
        if d == 0.0:
            if not lo < a < hi:
                return False
            continue
        t1, t2 = (lo - a) / d, (hi - a) / d
        enter, leave = max(enter, min(t1, t2)), min(leave, max(t1, t2))
        if enter >= leave:
            return False
    return True


class BoxesMotionValidator(ob.MotionValidator):
    """Exact motion validator for a point among boxes in R^3; counts its calls.

    It keeps no reference to ``si`` (that would make a reference cycle that
    nanobind reports as a leak at exit), only the boxes.
    """

    def __init__(self, si, boxes):
        super().__init__(si)
        self.boxes = boxes
        self.calls = 0

    def checkMotion(self, s1, s2):
        self.calls += 1
        p, q = (s1[0], s1[1], s1[2]), (s2[0], s2[1], s2[2])
        return not any(segment_hits_box(p, q, low, high) for low, high in self.boxes)


def r3_is_valid(state):
    return not any(all(lo < state[k] < hi for k, (lo, hi) in enumerate(zip(low, high)))
                   for low, high in R3_OBSTACLES)


def plan_in_r3(time_limit):
    """A point in R^3 among boxes, with an exact Python motion validator that counts its calls."""
    space = ob.RealVectorStateSpace(3)
    space.setBounds(square_bounds(3, R3_SIZE))
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(r3_is_valid)
    si = ss.getSpaceInformation()
    validator = BoxesMotionValidator(si, R3_OBSTACLES)
    si.setMotionValidator(validator)
    start, goal = si.allocState(), si.allocState()
    for k in range(3):
        start[k], goal[k] = R3_START[k], R3_GOAL[k]
    ss.setStartAndGoalStates(start, goal)
    title = f"R^3, a point among {len(R3_OBSTACLES)} boxes (Euclidean metric; an exact Python MotionValidator)"
    return plan_and_shorten(title, ss, time_limit, R3_RANGE, validator=validator)


def plan_and_shorten(title, ss, time_limit, planner_range, *, validator=None, show_refused_clearance=False):
    """Plan with RRT, apply PTR, print what it did; True when the result is a valid path.

    With a counting ``validator``, also print how many ``checkMotion`` calls it
    saw during PTR, to compare with the checks PTR reports.
    """
    si = ss.getSpaceInformation()
    planner = og.RRT(si)
    planner.setRange(planner_range)
    ss.setPlanner(planner)
    ss.solve(time_limit)
    print(title)
    if not ss.haveExactSolutionPath():
        print(f"  RRT found no exact solution in {time_limit:g} s")
        return False
    path = ss.getSolutionPath()
    before_length, before_states = path.length(), path.getStateCount()
    calls_before = validator.calls if validator is not None else 0
    ptr = ptr_ompl.PostTriangularRewiring(si)
    ptr.shorten(path)
    calls_during = validator.calls - calls_before if validator is not None else 0
    stats = ptr.last_stats
    valid = path.check()
    print(f"  before PTR: length {before_length:.4f}, {before_states} states")
    print(f"  after PTR:  length {path.length():.4f}, {path.getStateCount()} states "
          f"({100.0 * path.length() / before_length:.1f}% of RRT; path valid: {valid})")
    print(f"  PTR: {stats.passes} passes, {stats.checks} motion checks to rewire "
          f"+ {stats.input_checks} to validate the input, {stats.removed} states removed")
    if validator is not None:
        print(f"  the motion validator saw {calls_during} checkMotion calls during PTR "
              f"(= {stats.checks} + {stats.input_checks}): every segment PTR tried went through si.checkMotion")
    if show_refused_clearance:
        try:
            ptr_ompl.PostTriangularRewiring(si, clearance=0.1)
        except ptr_ompl.StateSpaceError as exc:
            print(f"  a clearance is refused here: {exc}")
    return valid


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--space", choices=SPACES, default="both", help="scenario to run (default both)")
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
    if args.space in ("se2", "both"):
        ok &= plan_in_se2(args.time_limit)
    if args.space in ("r3", "both"):
        ok &= plan_in_r3(args.time_limit)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
