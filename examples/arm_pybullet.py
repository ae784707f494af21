#!/usr/bin/env python3
"""A 7-joint arm in pybullet: stock OMPL planning, then simplifyMax, PTR and TautDropIn on copies of one path.

The arm user's script: the Franka Panda of ``pybullet_data`` (or the arm of
``--urdf PATH``) with a fixed base before a table and a shelf
(``ptr_ompl.robots.panda``), pybullet's collision detection as the validity
checker, ``ob.RealVectorStateSpace(7)`` bounded by the URDF's joint limits,
OMPL's default discrete motion validator, and a start and goal from pybullet's
inverse kinematics (the hand in one shelf compartment, then in another). It
plans with stock ``og.RRTConnect`` (or ``--planner RRT``), then shortens copies
of the same path with OMPL's ``simplifyMax`` (what ``ss.simplifySolution()``
runs), ptr_ompl's ``PostTriangularRewiring`` and ``TautDropIn``, and prints for
each: the length in joint space (rad), the validity-checker calls it made
(counted in the checker), its time, and whether every motion of the result is
still valid at 10x the resolution (a fresh ``si`` with a tenth of the
resolution: a motion can pass the planner's checks and clip a board between
two checked states).

Run ``python examples/arm_pybullet.py`` (needs the ``arm`` extra:
``pip install 'ptr-ompl[arm]'``).
"""

import argparse
import sys
import time

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl

DEFAULT_SEED = 0
DEFAULT_TIME_LIMIT = 10.0
PLANNERS = {"RRT": og.RRT, "RRTConnect": og.RRTConnect}
FINE = 10           # the re-check's resolution is the planner's divided by this


class CountingTest:
    """The scene's validity test, counting its calls and their time (a user counts in their own checker, as here)."""

    def __init__(self, test):
        self.test = test
        self.calls = 0
        self.seconds = 0.0

    def __call__(self, state):
        self.calls += 1
        t0 = time.perf_counter()
        valid = self.test(state)
        self.seconds += time.perf_counter() - t0
        return valid


def make_si(scene, test, resolution):
    si = ob.SpaceInformation(scene.make_space())
    si.setStateValidityChecker(test)
    si.setStateValidityCheckingResolution(resolution)
    si.setup()
    return si


def valid_at(si, path):
    """True when every state and motion of ``path`` passes ``si`` (a path from another si of the same space)."""
    states = [si.cloneState(s) for s in path.getStates()]
    return all(si.isValid(s) for s in states) and all(si.checkMotion(a, b) for a, b in zip(states[:-1], states[1:]))


def plan(scene, counter, planner_name, time_limit):
    """Stock planning on the scene; the SimpleSetup, or None when the planner finds no exact path."""
    ss = og.SimpleSetup(scene.make_space())
    ss.setStateValidityChecker(counter)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(scene.resolution)
    start, goal = si.allocState(), si.allocState()
    for i, (a, b) in enumerate(zip(*scene.start_goal())):
        start[i], goal[i] = a, b
    ss.setStartAndGoalStates(start, goal)
    planner = PLANNERS[planner_name](si)
    if scene.planner_range is not None:
        planner.setRange(scene.planner_range)
    ss.setPlanner(planner)
    ss.solve(time_limit)
    return ss if ss.haveExactSolutionPath() else None


def shorten(scene, counter, ss, raw_calls, raw_seconds):
    """Each method on its own copy of the planner's path: ``(name, length, calls, seconds, valid at 10x)`` rows."""
    si = ss.getSpaceInformation()
    fine = make_si(scene, scene.make_state_test(), scene.resolution / FINE)
    raw = ss.getSolutionPath()
    rows = [("planner", raw.length(), raw_calls, raw_seconds, valid_at(fine, raw))]
    methods = {
        "OMPL simplifyMax": lambda p: og.PathSimplifier(si).simplifyMax(p),
        "ptr_ompl PTR": lambda p: ptr_ompl.PostTriangularRewiring(si).shorten(p),
        "ptr_ompl TautDropIn": lambda p: ptr_ompl.TautDropIn(si).shorten(p),
    }
    for name, run in methods.items():
        path = og.PathGeometric(raw)
        before = counter.calls
        t0 = time.perf_counter()
        run(path)
        seconds = time.perf_counter() - t0
        rows.append((name, path.length(), counter.calls - before, seconds, valid_at(fine, path)))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--urdf", default=None, metavar="PATH",
                        help="the arm's URDF (default: pybullet_data's franka_panda/panda.urdf)")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help="OMPL is seeded with seed + 1 (default 0)")
    parser.add_argument("--planner", choices=sorted(PLANNERS), default="RRTConnect",
                        help="the stock OMPL planner (default RRTConnect)")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        help=f"the planner's time limit in seconds (default {DEFAULT_TIME_LIMIT:g})")
    args = parser.parse_args(argv)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    try:
        ptr_ompl.seed_ompl(args.seed)
        from ptr_ompl.robots.panda import PandaScene

        with PandaScene(args.urdf) as scene:
            counter = CountingTest(scene.make_state_test())
            t0 = time.perf_counter()
            ss = plan(scene, counter, args.planner, args.time_limit)
            planning = time.perf_counter() - t0
            if ss is None:
                print(f"{args.planner} found no exact solution in {args.time_limit:g} s")
                return 1
            rows = shorten(scene, counter, ss, counter.calls, planning)
            seconds_per_check = counter.seconds / counter.calls
            urdf = scene.urdf.name
    except ptr_ompl.PtrOmplError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 2
    print(f"{urdf}: 7 joints, table and shelf, seed {args.seed}, {args.planner}, "
          f"{seconds_per_check * 1e6:.0f} us per check (mean of its {counter.calls} calls), "
          f"resolution {scene.resolution:g} (10x: {scene.resolution / FINE:g})")
    print(f"{'method':22s}{'length (rad)':>13s}{'validity calls':>16s}{'seconds':>9s}  valid at 10x")
    for name, length, calls, seconds, fine_ok in rows:
        print(f"{name:22s}{length:13.3f}{calls:16d}{seconds:9.3f}  {fine_ok}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
