"""ptr_ompl.benchmark.peers: pyroboplan's and pybullet_planning's shortcutters through the run's counted checker.

On map1 as a user's plane: R^2, a counted state test, OMPL's discrete motion validator; each result is
re-checked exactly (the map's own segment test) and on the discrete validator. The peers run seeded, so
the outcomes below are fixed for a given OMPL path.
"""

import random
import sys

import numpy as np
import pytest

from ompl import base as ob
from ompl import geometric as og

from ptr_ompl import ParameterError, PathError, StateSpaceError, load_map, seed_ompl
from ptr_ompl.adapters import CountingValidityChecker, path_from_array, path_to_array, rows_valid
from ptr_ompl.benchmark.peers import PEERS, PEERS_EXTRA, PybulletPlanningSmooth, PyroboplanShortcut, make_peer

SEEDS = range(8)


@pytest.fixture(scope="module")
def plane():
    """``(si, counter, exact_si, raw rows)``: map1 behind a counted point test and OMPL's discrete validator."""
    world = load_map("map1")
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, float(world.width))
    si = ob.SpaceInformation(space)
    counter = CountingValidityChecker(si, lambda s: world.is_free((s[0], s[1])))
    si.setStateValidityChecker(counter)
    si.setup()
    exact = world.simple_setup()
    exact.setup()
    seed_ompl(3)
    ss = og.SimpleSetup(si)
    start, goal = si.allocState(), si.allocState()
    start[0], start[1], goal[0], goal[1] = *world.start, *world.goal
    ss.setStartAndGoalStates(start, goal)
    planner = og.RRT(si)
    planner.setRange(world.step)
    ss.setPlanner(planner)
    assert ss.solve(10.0) and ss.haveExactSolutionPath()
    rows = path_to_array(ss.getSolutionPath(), 2)
    yield si, counter, exact, rows
    del ss, planner


def run(name, si, rows, seed):
    path = path_from_array(si, rows)
    peer = make_peer(name, si, seed=seed)
    changed = peer.shorten(path)
    return peer, changed, path_to_array(path, 2)


@pytest.mark.parametrize("name", sorted(PEERS))
def test_a_peer_runs_through_the_counted_checker_and_keeps_the_ends(plane, name):
    si, counter, exact, rows = plane
    before = counter.calls
    peer, changed, result = run(name, si, rows, seed=0)
    stats = peer.last_stats
    assert stats.validity_calls > 0 and counter.calls - before == stats.validity_calls   # every call went to si
    assert changed and stats.changed and len(result) < len(rows)
    assert result[0].tolist() == rows[0].tolist() and result[-1].tolist() == rows[-1].tolist()
    assert stats.length_after < stats.length_before and stats.seconds > 0
    assert stats.method == name and peer.function.endswith(("shortcut_path", "smooth_path"))
    assert peer.settings()        # what ran is said


def test_pyroboplans_unchecked_edge_shows_as_invalid_and_pybullet_plannings_results_hold(plane):
    si, _, exact, rows = plane
    verdicts = {name: [rows_valid(exact.getSpaceInformation(), run(name, si, rows, seed)[2]) for seed in SEEDS]
                for name in PEERS}
    assert not all(verdicts["pyroboplan"]), verdicts               # at least one result crosses an obstacle
    assert all(verdicts["pybullet_planning"]), verdicts
    # the run's own checker (the discrete validator at the run's resolution) sees it too
    assert not all(rows_valid(si, run("pyroboplan", si, rows, seed)[2]) for seed in SEEDS)


def test_pyroboplans_collision_test_is_routed_in_its_own_order_and_stops_at_the_first_collision(plane, monkeypatch):
    import pyroboplan.planning.path_shortcutting as module

    si, counter, _, rows = plane
    discretized, tested = [], []
    original = module.discretize_joint_space_path

    def recording(q_path, step):
        out = original(q_path, step)
        discretized.append([tuple(q) for q in out])
        return out

    monkeypatch.setattr(module, "discretize_joint_space_path", recording)
    test = counter.test
    monkeypatch.setattr(counter, "test", lambda s: tested.append((s[0], s[1])) or test(s))
    peer = PyroboplanShortcut(si, seed=1)
    peer.shorten(path_from_array(si, rows))
    state, expected = si.allocState(), []
    for states in discretized:          # each list pyroboplan made, in its order, up to its first invalid state
        for q in states:
            expected.append(q)
            state[0], state[1] = q
            if not test(state):
                break
    assert tested == expected and peer.last_stats.checks == len(discretized)
    assert module.check_collisions_along_path.__module__ == "pyroboplan.core.utils"     # put back after the call


def test_the_edge_resolution_is_the_runs(plane):
    si, _, _, _ = plane
    longest = si.getStateValidityCheckingResolution() * si.getMaximumExtent()
    for name in PEERS:
        peer = make_peer(name, si)
        assert peer.resolution == longest
    assert PyroboplanShortcut(si).settings()["max_step_size"] == longest
    steps = list(PybulletPlanningSmooth(si)._extend_fn()((0.0, 0.0), (3.5 * longest, 0.0)))
    assert steps[0] == (0.0, 0.0) and steps[-1] == (3.5 * longest, 0.0)
    assert max(np.diff(np.array(steps)[:, 0])) <= longest and len(steps) == 6     # ceil(3.5) + 1 intervals


def test_the_global_generators_are_seeded_for_the_call_and_put_back(plane):
    si, _, _, rows = plane
    np.random.seed(123)
    random.seed(123)
    expected_np, expected_py = np.random.random(), random.random()
    np.random.seed(123)
    random.seed(123)
    first = run("pybullet_planning", si, rows, seed=5)[2]
    assert (np.random.random(), random.random()) == (expected_np, expected_py)
    assert run("pybullet_planning", si, rows, seed=5)[2].tolist() == first.tolist()


def test_a_missing_extra_is_one_line_naming_it(plane, monkeypatch):
    si = plane[0]
    monkeypatch.setitem(sys.modules, "pyroboplan.planning.path_shortcutting", None)    # import raises ImportError
    with pytest.raises(ParameterError) as caught:
        make_peer("pyroboplan", si)
    assert PEERS_EXTRA in str(caught.value) and "\n" not in str(caught.value)
    with pytest.raises(ParameterError, match="unknown peer 'ompl'; choose from pyroboplan, pybullet_planning"):
        make_peer("ompl", si)


def test_other_spaces_and_bad_paths_are_refused(plane):
    se2 = ob.SpaceInformation(ob.SE2StateSpace())
    with pytest.raises(StateSpaceError, match="RealVectorStateSpace, not SE2StateSpace"):
        make_peer("pyroboplan", se2)
    with pytest.raises(PathError, match="not an og.PathGeometric"):
        make_peer("pybullet_planning", plane[0]).shorten(None)
