"""ptr_ompl.simplify_solution: the setup's own path shortened in place, the pick by setup, the counts, bad input."""


import numpy as np
import pytest
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl
from ptr_ompl import ParameterError, PathError, PolygonMap, path_to_array, simplify_solution

from worlds import path_valid, rrt_path

ou.setLogLevel(ou.LogLevel.LOG_WARN)

WALL = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], start=(10, 10), goal=(90, 10), name="wall")


class CountingChecker:
    """A user's validity callback over WALL (not a ptr_ompl checker), counting its calls."""

    def __init__(self):
        self.calls = 0

    def __call__(self, state):
        self.calls += 1
        return WALL.is_free((state[0], state[1]))


def users_setup(seed, exact_motions=False):
    """A user's own SimpleSetup on WALL: R^2, a Python callback, OMPL's discrete motion validator, RRT.

    With ``exact_motions``, an exact motion validator (ptr_ompl's, which never calls the callback)."""
    ptr_ompl.seed_ompl(seed)
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 100.0)
    ss = og.SimpleSetup(space)
    checker = CountingChecker()
    ss.setStateValidityChecker(checker)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.005)
    if exact_motions:
        si.setMotionValidator(ptr_ompl.PolygonMotionValidator(si, WALL))
    start, goal = si.allocState(), si.allocState()
    start[0], start[1] = WALL.start
    goal[0], goal[1] = WALL.goal
    ss.setStartAndGoalStates(start, goal)
    planner = og.RRT(si)
    planner.setRange(5.0)
    ss.setPlanner(planner)
    ss.solve(10.0)
    assert ss.haveExactSolutionPath()
    return ss, checker


def solution_rows(ss):
    return path_to_array(ss.getSolutionPath())


def test_on_a_polygon_map_setup_it_picks_vertex_pulling_and_changes_the_setups_path():
    ss = rrt_path(WALL, seed=3)
    before = solution_rows(ss)
    result = simplify_solution(ss)
    after = solution_rows(ss)
    assert result.method == "VertexPulling" == ptr_ompl.postprocessors.solution.default_method(ss.getSpaceInformation())
    assert result.length_before == pytest.approx(float(np.linalg.norm(np.diff(before, axis=0), axis=1).sum()))
    assert result.length_after == pytest.approx(ss.getSolutionPath().length())
    assert result.changed and result.length_after < result.length_before
    assert WALL.path_free(after) and after[0].tolist() == before[0].tolist() and after[-1].tolist() == before[-1].tolist()
    assert result.validity_calls == 0 and result.motion_checks > 0 and result.seconds >= 0.0


def test_on_a_users_own_checker_it_picks_taut_dropin_and_counts_the_checkers_calls():
    ss, checker = users_setup(seed=1)
    si = ss.getSpaceInformation()
    calls = checker.calls
    result = simplify_solution(ss)
    assert result.method == "TautDropIn"
    assert result.validity_calls == checker.calls - calls > 0      # what the user's own callback saw
    assert result.length_after < result.length_before
    assert path_valid(si, ss.getSolutionPath()) and WALL.path_free(solution_rows(ss))


def test_a_named_method_and_its_budgets_are_used():
    ss = rrt_path(WALL, seed=3)
    before = solution_rows(ss)
    result = simplify_solution(ss, method="PTR", max_checks=0)
    assert (result.method, result.stopped, result.changed) == ("PTR", "max_checks", False)
    assert solution_rows(ss).tolist() == before.tolist()
    ss2, _ = users_setup(seed=1)
    budgeted = simplify_solution(ss2, max_calls=5)
    assert budgeted.stopped == "max_calls" and budgeted.length_after <= budgeted.length_before
    ss3, _ = users_setup(seed=1)
    with pytest.warns(DeprecationWarning, match="TautDropIn counts validity calls"):
        old = simplify_solution(ss3, max_checks=5)       # the name TautDropIn's budget had before 0.2
    assert (old.stopped, old.validity_calls, old.length_after) == ("max_calls", budgeted.validity_calls,
                                                                   budgeted.length_after)


@pytest.mark.parametrize("kwargs, message", [
    ({"method": "Shortcut"}, "method 'Shortcut' is not a registered post-processor"),
    ({"method": 3}, "method 3 is not a registered post-processor"),
    ({"method": "HomotopicShortestPath", "max_time": 1.0}, "takes no budget"),
    ({"method": "PTR", "max_calls": 10}, "takes max_checks and max_time"),
    ({"max_checks": -1}, "max_checks -1 must be an integer >= 0"),
], ids=["unknown", "not-a-name", "no-budget", "bad-budget", "other-unit"])
def test_bad_options_raise_and_leave_the_path_as_it_was(kwargs, message):
    ss = rrt_path(WALL, seed=3)
    before = solution_rows(ss)
    with pytest.raises(ParameterError, match=message):
        simplify_solution(ss, **kwargs)
    assert solution_rows(ss).tolist() == before.tolist()


def test_a_setup_without_a_solution_raises_path_error():
    with pytest.raises(PathError, match="the setup has no solution path"):
        simplify_solution(WALL.simple_setup())


def test_only_a_simple_setup_is_accepted():
    with pytest.raises(ParameterError, match="ss must be an og.SimpleSetup, not SpaceInformation"):
        simplify_solution(WALL.simple_setup().getSpaceInformation())


def test_the_result_is_the_methods_stats_record():
    ss = rrt_path(WALL, seed=3)
    result = simplify_solution(ss, method="PTR")
    assert isinstance(result, ptr_ompl.Stats) and result.method == "PTR"
    assert result.motion_checks == result.checks + result.input_checks > 0
    assert result.length_after == pytest.approx(ss.getSolutionPath().length())
    assert result.length_after < result.length_before


@pytest.mark.parametrize("method", ["VertexPulling", "MidpointInterpolation", "BidirectionalInterpolation", "PTR"])
def test_validity_calls_are_every_call_ptr_ompl_made_itself(method):
    # A user's callback behind an exact motion validator that never calls it: every call the callback sees
    # is one ptr_ompl made through si.isValid (the input's states, and the new states the methods that make
    # them test before a motion from or to them), and Stats.validity_calls says it counts them all.
    ss, checker = users_setup(seed=1, exact_motions=True)
    calls = checker.calls
    result = simplify_solution(ss, method=method)
    assert result.validity_calls == checker.calls - calls > 0
    assert result.length_after <= result.length_before and WALL.path_free(solution_rows(ss))
