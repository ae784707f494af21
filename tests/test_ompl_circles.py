"""OMPL's own 2-D circles world (tests/resources of OMPL 2.0.x, BSD-3): a world nobody on this project drew.

Ports OMPL's assertion from tests/geometric/2d/2dpath_simplifying.cpp (partialShortcutPath averaged
over 20 runs never makes either jagged path costlier) and holds PTR to at least the same standard on
the same two paths and on RRT paths for the 100 queries.
"""

from pathlib import Path

import numpy as np
import pytest
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl import PostTriangularRewiring

ou.setLogLevel(ou.LogLevel.LOG_WARN)
DATA = Path(__file__).parent / "data" / "ompl_circles"
RESOLUTION = 0.002          # OMPL's test sets this validity checking resolution


def read_circles():
    rows = [line.split() for line in (DATA / "circle_obstacles.txt").read_text().splitlines()[2:] if line.strip()]
    return np.array([[float(x), float(y), float(r)] for _, x, y, r in rows])


def read_paths():
    lines = (DATA / "circle_paths_to_simplify.txt").read_text().splitlines()[2:]
    paths, current = [], []
    for line in lines + [""]:
        if line.strip():
            current.append(tuple(map(float, line.split())))
        elif current:
            paths.append(current)
            current = []
    return paths


def read_queries():
    rows = [line.split() for line in (DATA / "circle_queries.txt").read_text().splitlines() if line.strip()]
    starts = {int(r[0]): (float(r[2]), float(r[3])) for r in rows if r[1] == "start:"}
    goals = {int(r[0]): (float(r[2]), float(r[3])) for r in rows if r[1] == "goal:"}
    return [(starts[k], goals[k]) for k in sorted(starts)]


def circles_si(circles):
    space = ob.RealVectorStateSpace(2)
    lo = float(min((circles[:, 0] - circles[:, 2]).min(), (circles[:, 1] - circles[:, 2]).min()))
    hi = float(max((circles[:, 0] + circles[:, 2]).max(), (circles[:, 1] + circles[:, 2]).max()))
    space.setBounds(lo, hi)
    si = ob.SpaceInformation(space)
    cx, cy, r2 = circles[:, 0], circles[:, 1], circles[:, 2] ** 2

    def is_valid(state):
        x, y = state[0], state[1]
        return bool(((cx - x) ** 2 + (cy - y) ** 2 > r2).all())

    si.setStateValidityChecker(is_valid)
    si.setStateValidityCheckingResolution(RESOLUTION)
    si.setup()
    return si


def make_path(si, points):
    path = og.PathGeometric(si)
    state = si.allocState()
    for x, y in points:
        state[0], state[1] = x, y
        path.append(state)
    return path


def test_data_is_as_documented():
    assert len(read_circles()) == 70 and len(read_paths()) == 2 and len(read_queries()) == 100
    assert all(p[0] == (30.0, 62.0) and p[-1] == (67.0, 35.0) for p in read_paths())


@pytest.mark.parametrize("which", [0, 1])
def test_ompl_assertion_and_ptr_on_the_jagged_paths(which):
    ou.RNG.setSeed(1)
    si = circles_si(read_circles())
    points = read_paths()[which]
    obj = ob.PathLengthOptimizationObjective(si)
    original = make_path(si, points)
    assert original.check()
    cost = original.cost(obj).value()

    # OMPL's own assertion, ported: partialShortcutPath never makes the path costlier (20 runs, averaged)
    simplifier = og.PathSimplifier(si)
    shortcut_costs = []
    for _ in range(20):
        path = og.PathGeometric(original)
        simplifier.partialShortcutPath(path, 100, 100, 0.33, 0.005)
        shortcut_costs.append(path.cost(obj).value())
    assert np.mean(shortcut_costs) <= cost

    # PTR to at least the same standard, on every single run (it is deterministic)
    path = og.PathGeometric(original)
    assert PostTriangularRewiring(si).shorten(path)
    assert path.check()
    assert path.cost(obj).value() < cost
    states = [(s[0], s[1]) for s in path.getStates()]
    assert states[0] == points[0] and states[-1] == points[-1]
    assert set(states) <= set(points)


def test_ptr_on_rrt_paths_for_the_100_queries():
    ou.RNG.setSeed(7)
    circles = read_circles()
    si = circles_si(circles)
    solved = improved = 0
    for start_xy, goal_xy in read_queries():
        ss = og.SimpleSetup(si)
        start, goal = si.allocState(), si.allocState()
        start[0], start[1] = start_xy
        goal[0], goal[1] = goal_xy
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRT(si))
        # RRT stops at its first solution; the limit only bounds a hard query. 1 s was machine-dependent:
        # on a loaded 2-core machine 90 of 100 queries were solved in time (95 asserted below).
        ss.solve(5.0)
        if not ss.haveExactSolutionPath():
            continue
        solved += 1
        path = ss.getSolutionPath()
        before = path.length()
        first, last = (path.getState(0)[0], path.getState(0)[1]), (path.getState(path.getStateCount() - 1)[0],
                                                                   path.getState(path.getStateCount() - 1)[1])
        changed = PostTriangularRewiring(si).shorten(path)
        assert path.check()
        assert path.length() <= before + 1e-12
        after_first = (path.getState(0)[0], path.getState(0)[1])
        after_last = (path.getState(path.getStateCount() - 1)[0], path.getState(path.getStateCount() - 1)[1])
        assert after_first == first and after_last == last
        improved += changed
    assert solved >= 95
    assert improved >= solved // 2
