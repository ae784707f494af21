"""What users do to an ``si`` and a path, and what every post-processor must do then (issue 21).

The promises: a path valid under the run's own checkers (every state ``si.isValid``, every motion
``si.checkMotion`` in the path's direction), never longer, start and goal kept bit for bit; otherwise a
refusal up front from ptr_ompl's error hierarchy naming the value and the rule, the user's path untouched.
``tests/test_si_properties.py`` and ``tests/test_spaces_properties.py`` ask them in generated worlds; this
module asks them in the situations a user really builds (docs/reliability.md, "What users do to an si"):

1. an ``si`` never set up;
2. a user's subclass of ``PolygonMotionValidator`` or ``PolygonValidityChecker`` on a
   ``PolygonMap.simple_setup()`` (and ptr_ompl's own classes and the bench's counting checker, which keep
   the exact polygon fast path);
3. checkers swapped on the same ``si`` after the post-processor was built (a replanning loop);
4. a colliding input, under a budget or not, and a 2-state path whose only motion collides;
5. non-finite values that ``si.distance(s, s)`` does not see (an SO(3) quaternion ``(inf, 0, 0, 0)``);
6. angles and values outside their bounds (an SO(2) angle of 3π);
7. a path of another space with as many values (a compound of another order);
8. a path made on another ``si`` over the same space object;
9. OMPL's constrained spaces (``ProjectedStateSpace``, ``AtlasStateSpace``, ``TangentBundleStateSpace``).

One test per situation, parametrized over every registered post-processor (``POST_PROCESSORS``) and
``simplify_solution`` where the situation applies. The cases that can crash the interpreter (7) or
allocate without bound (6) run in a child process (``python tests/test_user_situations.py --child CASE
NAME ...``) with an address-space limit and a timeout, so that a segfault or a runaway allocation fails
the test instead of killing pytest.

The last part holds the rows that held when the issue was filed and must keep holding ("What held"),
where no other test asks them: raising and non-bool checkers, NaN and inf in R^2, SO(2) and SE(2) for every
post-processor, weighted and nested compounds, SO(3), discrete, time, Trochoid and Owen spaces, duplicate
states, loops, long paths, approximate solutions, repeated calls and threads. (Tiny budgets never exceeding
``max_checks`` are ``tests/test_budgets.py``'s.)
"""

from __future__ import annotations

import json
import math
import os
import re
import resource
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl
from ptr_ompl import (POST_PROCESSORS, PathError, PolygonMap, PolygonMotionValidator, PolygonValidityChecker,
                      PtrOmplError, StateSpaceError, simplify_solution)
from ptr_ompl.adapters import CountingValidityChecker
from ptr_ompl.postprocessors.solution import default_method
from worlds import POLYGON_ONLY, check_refusal, path_of_rows, path_rows

ou.setLogLevel(ou.LogLevel.LOG_NONE)

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
NAMES = sorted(POST_PROCESSORS)
GENERIC = [n for n in NAMES if n not in POLYGON_ONLY]       # the ones that take any si
SIMPLIFY = "simplify_solution"
THROUGH_SI = {"TautDropIn"}         # "it always goes through si, also on a polygon map" (its docstring)
LENGTH_TOLERANCE = 1e-9

WALL = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], start=(10, 10), goal=(90, 10), name="wall")
# a valid path over the wall: every motion shorter than 40, at least 3 from the wall; the straight motion collides
AROUND = [(10, 10), (15, 40), (20, 70), (30, 88), (50, 90), (70, 88), (80, 70), (85, 40), (90, 10)]
# WALL and two more obstacles on the shortcuts over the wall (its top corners; the line y = 88 between AROUND's
# states 3 and 5): AROUND stays valid, the old map's answers do not
WALL_AND_LID = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)], [(35, 78), (65, 78), (65, 84), (35, 84)],
                                     [(45, 87.5), (55, 87.5), (55, 89), (45, 89)]],
                          start=(10, 10), goal=(90, 10), name="wall and lid")
NO_WALL = PolygonMap(100, 100, [], start=(10, 10), goal=(90, 10), name="empty")


# -- helpers ------------------------------------------------------------------------------------------------------

class WallChecker:
    """A user's validity callback over a map (not a ptr_ompl class): what OMPL's discrete validator samples."""

    def __init__(self, world=WALL, read=lambda state: (state[0], state[1])):
        self.world, self.read = world, read
        self.calls = 0

    def __call__(self, state):
        self.calls += 1
        return self.world.is_free(self.read(state))


def users_setup(world=WALL, *, setup=True, checker=None):
    """A user's own SimpleSetup over ``world``: R^2 [0, 100]^2, a Python callback, OMPL's discrete validator."""
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 100.0)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(checker or WallChecker(world))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.005)        # 0.7 units a step: the wall is 20 thick
    if setup:
        si.setup()
    return ss


def polygon_setup(world=WALL):
    """``world.simple_setup()``, set up (the exact checkers need no setup; set up, no rule about it applies)."""
    ss = world.simple_setup()
    ss.setup()
    return ss


def shorten(name, ss, path, **options):
    """Shorten ``path`` in place with post-processor ``name`` built on ``ss``'s si, or with ``simplify_solution(ss)``
    when ``name`` is SIMPLIFY (``path`` is then ``ss``'s solution path, see :func:`as_solution`). True iff it changed."""
    if name == SIMPLIFY:
        assert ss.getSolutionPath() is path
        return simplify_solution(ss, **options).changed
    return POST_PROCESSORS[name](ss.getSpaceInformation(), **options).shorten(path)


def as_solution(ss, path):
    """Make ``path`` ``ss``'s solution path, as a user does with a path loaded from disk (the same object)."""
    ss.getProblemDefinition().addSolutionPath(path)
    return path


def method_class(name, si):
    return POST_PROCESSORS[default_method(si) if name == SIMPLIFY else name]


def budget(name, si, kind):
    """The options of a tiny budget: ``"none"``, ``"max_time"`` (1e-6 s) or ``"count"`` (1 of the method's unit)."""
    cls = method_class(name, si)
    if kind == "none":
        return {}
    if kind == "max_time":
        assert "max_time" in cls.budgets
        return {"max_time": 1e-6}
    unit = next(u for u in cls.budgets if u != "max_time")          # max_checks, or TautDropIn's max_calls
    return {unit: 1}


def rows_of(si, path):
    """The path's states as an (n, d) array (copied out: no view outlives a call)."""
    return path_rows(si, path)


def bad_motions(si, path):
    """Indices i of the motions i -> i + 1 of ``path`` that ``si.checkMotion`` refuses, and of states ``si.isValid`` refuses."""
    states = path.getStates()
    states_bad = [i for i, s in enumerate(states) if not si.isValid(s)]
    motions_bad = [i for i in range(len(states) - 1) if not si.checkMotion(states[i], states[i + 1])]
    del states
    return states_bad, motions_bad


def assert_untouched(si, path, before, label):
    after = rows_of(si, path)
    assert after.shape == before.shape and np.array_equal(after, before), f"{label}: the refused path was changed"


def assert_promises(si, path, before, length, label):
    """The promises of a returned path: valid under si, never longer, start and goal bit for bit."""
    after = rows_of(si, path)
    states_bad, motions_bad = bad_motions(si, path)
    assert not states_bad, f"{label}: state(s) {states_bad} of the result invalid: {after[states_bad].tolist()}"
    assert not motions_bad, (f"{label}: motion(s) {motions_bad} of the result invalid under si.checkMotion: "
                             + "; ".join(f"{after[i].tolist()} -> {after[i + 1].tolist()}" for i in motions_bad))
    assert path.length() <= length * (1 + LENGTH_TOLERANCE), f"{label}: lengthened {length!r} to {path.length()!r}"
    assert after[0].tolist() == before[0].tolist() and after[-1].tolist() == before[-1].tolist(), (
        f"{label}: start or goal moved")
    return after


def message_of(info):
    return str(info.value)


def names_and(*extra):
    return GENERIC + list(extra)


# -- 1. an si never set up ------------------------------------------------------------------------------------------

SETUP_HINT = re.compile(r"\bs[si]\.setup\(\)")


@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_an_si_never_set_up_is_refused(name):
    """A path loaded into a fresh SimpleSetup with the user's checker, shortened without ``ss.setup()`` or
    ``ss.solve()``: ``validSegmentCount`` is 0 there and ``si.checkMotion`` tests end states only. Rule: refuse,
    saying to call ``ss.setup()`` (setting it up ourselves would change the user's si); the path untouched."""
    ss = users_setup(setup=False)
    si = ss.getSpaceInformation()
    assert not si.isSetup()
    path = path_of_rows(si, AROUND)
    if name == SIMPLIFY:
        as_solution(ss, path)
    before = rows_of(si, path)
    with pytest.raises((StateSpaceError, PathError)) as info:
        shorten(name, ss, path)
    assert SETUP_HINT.search(message_of(info)), f"{name}: the message does not say to call ss.setup(): {info.value}"
    assert_untouched(si, path, before, name)
    assert not si.isSetup(), f"{name} set the user's si up"


@pytest.mark.parametrize("name", GENERIC)
def test_a_processor_built_before_setup_works_once_si_is_set_up(name):
    """The refusal is about the si at ``shorten()`` time: a processor built before ``si.setup()`` (as a user builds
    it before ``ss.solve()``) shortens validly once si is set up."""
    ss = users_setup(setup=False)
    si = ss.getSpaceInformation()
    processor = POST_PROCESSORS[name](si)
    si.setup()
    path = path_of_rows(si, AROUND)
    before, length = rows_of(si, path), path.length()
    processor.shorten(path)
    after = assert_promises(si, path, before, length, name)
    assert len(after) > 2, f"{name} went straight through the wall"


# -- 2. a user's subclass of ptr_ompl's checkers; ptr_ompl's own and the bench's counter keep the fast path --------

class NoLongMotions(PolygonMotionValidator):
    """A user's rule on top of the map: no motion longer than ``limit`` (the exact test of the map besides)."""

    def __init__(self, si, world, limit=40.0):
        super().__init__(si, world)
        self.limit = limit
        self.asked = 0

    def checkMotion(self, s1, s2):
        self.asked += 1
        return math.hypot(s2[0] - s1[0], s2[1] - s1[1]) <= self.limit and super().checkMotion(s1, s2)


class KeepsItsDistance(PolygonValidityChecker):
    """A user's rule on top of the map: a state keeps 3 units from every obstacle (the motions are the map's)."""

    def isValid(self, state):
        return self.world.is_free((state[0], state[1]), 3.0)


def _subclass_setup(kind):
    ss = polygon_setup()
    si = ss.getSpaceInformation()
    if kind == "motion validator":
        si.setMotionValidator(NoLongMotions(si, WALL))
    else:
        ss.setStateValidityChecker(KeepsItsDistance(si, WALL))
    return ss


@pytest.mark.parametrize("kind", ["motion validator", "validity checker"])
@pytest.mark.parametrize("name", NAMES + [SIMPLIFY])
def test_a_users_subclass_of_the_polygon_checkers_is_obeyed(name, kind):
    """A user subclasses ``PolygonMotionValidator`` (no motion longer than 40) or ``PolygonValidityChecker``
    (keep 3 from the obstacles) and sets it on a ``PolygonMap.simple_setup()``. Rule: the exact polygon fast
    path only when the checkers in force test exactly what the map says; a user's subclass goes through si like
    any other checker, so every result state passes the user's ``isValid`` and every motion the user's
    ``checkMotion``. A method that works only on the map (HomotopicShortestPath) may refuse with
    StateSpaceError instead."""
    ss = _subclass_setup(kind)
    si = ss.getSpaceInformation()
    path = path_of_rows(si, AROUND)
    before, length = rows_of(si, path), path.length()
    assert bad_motions(si, path) == ([], []), "AROUND must be valid under the user's rule"
    if name == SIMPLIFY:
        as_solution(ss, path)
    try:
        shorten(name, ss, path)
    except StateSpaceError as error:
        assert name in POLYGON_ONLY, f"{name} refused the user's checker: {error}"
        assert_untouched(si, path, before, name)
        return
    assert_promises(si, path, before, length, f"{name} under the user's {kind}")


def _counted_polygon_setup(counting):
    ss = WALL.simple_setup()
    si = ss.getSpaceInformation()
    validator = PolygonMotionValidator(si, WALL)
    si.setMotionValidator(validator)
    checker = None
    if counting:
        # the bench's counting checker: it only counts, the test is ptr_ompl's own
        checker = CountingValidityChecker(si, PolygonValidityChecker(si, WALL).isValid)
        ss.setStateValidityChecker(checker)
    ss.setup()
    return ss, validator, checker


@pytest.mark.parametrize("name", NAMES + [SIMPLIFY])
def test_ptr_omplS_own_checkers_and_the_bench_counter_keep_the_fast_path(name):
    """The paper tables keep their fast path: on ptr_ompl's own checkers, and with the bench's counting checker
    (``CountingValidityChecker(si, PolygonValidityChecker(si, world).isValid)``, which only counts), a method
    with a polygon route computes on the map: ``si.checkMotion`` and ``si.isValid`` are asked at most once per
    result motion and state (room for a final test), and both setups give the same path and counts."""
    seen = {}
    for counting in (False, True):
        ss, validator, checker = _counted_polygon_setup(counting)
        si = ss.getSpaceInformation()
        path = path_of_rows(si, AROUND)
        if name == SIMPLIFY:
            as_solution(ss, path)
        shorten(name, ss, path)
        seen[counting] = (rows_of(si, path), validator.checks, None if checker is None else checker.calls)
    (own, own_checks, _), (counted, counted_checks, calls) = seen[False], seen[True]
    assert own.tolist() == counted.tolist(), f"{name}: the counting checker changed the result"
    assert own_checks == counted_checks, (f"{name}: {counted_checks} motion checks with the counting checker, "
                                          f"{own_checks} without: it left the fast path")
    method = default_method(ss.getSpaceInformation()) if name == SIMPLIFY else name
    if method not in THROUGH_SI:
        assert own_checks <= len(own) - 1, f"{name}: {own_checks} si.checkMotion calls: not the polygon fast path"
        assert calls <= len(own), f"{name}: {calls} si.isValid calls with the counting checker: not the fast path"


# -- 3. checkers swapped after the post-processor was built --------------------------------------------------------

class ExactValidator(ob.MotionValidator):
    """A user's own exact motion validator over a map (not a PolygonMotionValidator)."""

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world

    def checkMotion(self, s1, s2):
        return self.world.motion_free(s1[0], s1[1], s2[0], s2[1])


def _swap_to(ss, kind, world):
    si = ss.getSpaceInformation()
    if kind == "polygon map":
        ss.setStateValidityChecker(PolygonValidityChecker(si, world))
        si.setMotionValidator(PolygonMotionValidator(si, world))
    elif kind == "users exact validator":
        ss.setStateValidityChecker(WallChecker(world))
        si.setMotionValidator(ExactValidator(si, world))
    else:
        ss.setStateValidityChecker(WallChecker(world))


SWAPS = [("polygon map", n) for n in NAMES + [SIMPLIFY]] + [("users exact validator", n) for n in NAMES]
SWAPS += [("users callback", n) for n in GENERIC]


@pytest.mark.parametrize("kind, name", SWAPS)
def test_checkers_swapped_after_construction_are_the_ones_obeyed(kind, name):
    """A replanning loop gives the same si the checkers of an updated map (one more obstacle, on the old
    solution's shortcut over the wall) and reuses its post-processors. Rule: what the checkers are is read at
    each ``shorten()`` call, not at construction: the result is valid under the new checkers. (simplify_solution
    builds its post-processor at each call; the user's-callback rows go through si already.)"""
    ss = users_setup() if kind == "users callback" else polygon_setup()
    si = ss.getSpaceInformation()
    processor = None if name == SIMPLIFY else POST_PROCESSORS[name](si)
    old = path_of_rows(si, AROUND)
    if processor is not None:
        processor.shorten(old)                    # the first round of the loop, on the old map
        _, crossing = bad_motions(si, old)
        assert not crossing
    _swap_to(ss, kind, WALL_AND_LID)
    path = path_of_rows(si, AROUND)
    before, length = rows_of(si, path), path.length()
    assert bad_motions(si, path) == ([], []), "AROUND must be valid on the new map"
    if processor is not None:
        # the situation bites: the old map's answer crosses the new obstacle
        assert not WALL_AND_LID.path_free(rows_of(si, old)), f"{name}'s result on the old map misses the new obstacle"
    try:
        if processor is None:
            as_solution(ss, path)
            simplify_solution(ss)
        else:
            processor.shorten(path)
    except StateSpaceError as error:
        assert name in POLYGON_ONLY and kind == "users exact validator", f"{name} refused the new checkers: {error}"
        assert_untouched(si, path, before, name)
        return
    assert_promises(si, path, before, length, f"{name} after the swap to the {kind}")


# -- 4. a colliding input, under a budget or not --------------------------------------------------------------------

# every state valid; motion 1 -> 2 crosses the wall and no shortcut avoids it (both jumps over it cross it too)
CROSSING = [(10, 10), (20, 50), (70, 50), (90, 10)]
STRAIGHT = [(10, 10), (90, 10)]             # a 2-state path whose only motion crosses the wall


def _budget_cases(names, si):
    cases = []
    for name in names:
        cls = method_class(name, si)
        kinds = ["none"] + (["max_time"] if "max_time" in cls.budgets else [])
        kinds += ["count"] if any(u != "max_time" for u in cls.budgets) else []
        cases += [(name, k) for k in kinds]
    return cases


_GENERIC_SI = users_setup().getSpaceInformation()
_POLYGON_SI = polygon_setup().getSpaceInformation()
GENERIC_BUDGETS = _budget_cases(names_and(SIMPLIFY), _GENERIC_SI)
POLYGON_BUDGETS = _budget_cases(NAMES + [SIMPLIFY], _POLYGON_SI)
del _GENERIC_SI, _POLYGON_SI


def _refuses_colliding(name, ss, points, kind):
    si = ss.getSpaceInformation()
    path = path_of_rows(si, points)
    if name == SIMPLIFY:
        as_solution(ss, path)
    before = rows_of(si, path)
    options = budget(name, si, kind)
    try:
        changed = shorten(name, ss, path, **options)
    except PathError:
        assert_untouched(si, path, before, name)
        return
    after = rows_of(si, path)
    states_bad, motions_bad = bad_motions(si, path)
    assert states_bad or motions_bad, f"{name} repaired {before.tolist()} into {after.tolist()}: no repair exists"
    pytest.fail(f"{name} ({options or 'no budget'}) returned {changed} and the path "
                f"{after.tolist()} with invalid motion(s) {motions_bad} (state(s) {states_bad}) instead of PathError")


@pytest.mark.parametrize("name, kind", GENERIC_BUDGETS)
def test_a_colliding_input_is_refused_with_or_without_a_budget(name, kind):
    """A colliding motion that no shortcut repairs, on a user's si (lazy validation there): rule 4, refused with
    PathError with or without a budget (``max_time=1e-6``, ``max_checks=1`` / TautDropIn's ``max_calls=1``);
    never returned as if it were fine."""
    _refuses_colliding(name, users_setup(), CROSSING, kind)


@pytest.mark.parametrize("name, kind", GENERIC_BUDGETS)
def test_a_two_state_colliding_path_is_refused_on_a_users_si(name, kind):
    """A 2-state path whose only motion collides: there is nothing to shorten, and nothing to hide either:
    refused with PathError, whatever the path's length, with or without a budget."""
    _refuses_colliding(name, users_setup(), STRAIGHT, kind)


@pytest.mark.parametrize("name, kind", POLYGON_BUDGETS)
def test_a_colliding_input_is_refused_on_a_polygon_map(name, kind):
    """The same on a PolygonMap setup: the methods with a polygon route test the whole input there first (held,
    must keep holding); TautDropIn goes through si there too."""
    _refuses_colliding(name, polygon_setup(), CROSSING, kind)
    _refuses_colliding(name, polygon_setup(), STRAIGHT, kind)


LID_ON_AROUND = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)], [(39, 88.5), (41, 88.5), (41, 89.5), (39, 89.5)]],
                           start=(10, 10), goal=(90, 10), name="an obstacle on AROUND's motion 3 -> 4")


@pytest.mark.parametrize("setup_kind", ["users callback", "polygon map"])
@pytest.mark.parametrize("kind", ["none", "max_time", "count"])
def test_simplify_solution_after_an_obstacle_appears_on_the_solution_path(setup_kind, kind):
    """A setup's solution path, then an obstacle appears on one of its motions (none of its states):
    ``simplify_solution(ss, max_time=...)`` refuses with PathError, never returns the colliding path unchanged."""
    ss = users_setup() if setup_kind == "users callback" else polygon_setup()
    si = ss.getSpaceInformation()
    path = as_solution(ss, path_of_rows(si, AROUND))
    assert bad_motions(si, path) == ([], [])
    _swap_to(ss, "polygon map" if setup_kind == "polygon map" else "users callback", LID_ON_AROUND)
    states_bad, motions_bad = bad_motions(si, path)
    assert not states_bad and motions_bad == [3], "the new obstacle must lie on motion 3 -> 4 only"
    before = rows_of(si, path)
    options = budget(SIMPLIFY, si, kind)
    try:
        result = simplify_solution(ss, **options)
    except PathError:
        assert_untouched(si, path, before, SIMPLIFY)
        return
    # lazy validation may repair: a tested shortcut over the colliding motion leaves a valid path
    states_bad, motions_bad = bad_motions(si, ss.getSolutionPath())
    assert not states_bad and not motions_bad, (
        f"simplify_solution({options}) returned {result} and a path with invalid motion(s) {motions_bad} "
        f"(state(s) {states_bad}) instead of PathError")


class RecordingValidator(ob.MotionValidator):
    """An exact motion validator over WALL that records every motion it is asked about (as value pairs)."""

    def __init__(self, si, world=WALL):
        super().__init__(si)
        self.world = world
        self.asked = set()

    def checkMotion(self, s1, s2):
        a, b = (s1[0], s1[1]), (s2[0], s2[1])
        self.asked.add((a, b))
        return self.world.motion_free(a[0], a[1], b[0], b[1])


DENSE_AROUND = np.concatenate([np.linspace(AROUND[i], AROUND[i + 1], 4, endpoint=False) for i in range(len(AROUND) - 1)]
                              + [np.array([AROUND[-1]])])


class RecordingChecker(WallChecker):
    """A user's validity callback over WALL that records every state it is asked about (as value pairs)."""

    def __init__(self):
        super().__init__()
        self.asked = set()

    def __call__(self, state):
        self.asked.add((state[0], state[1]))
        return super().__call__(state)


def untested_motions(si, path, recorder):
    """The motions of ``path`` (as value pairs) that ``recorder`` never saw tested: for a RecordingValidator the
    motion itself; for a RecordingChecker behind OMPL's discrete validator, any of the states that validator
    walks (the end state and ``space.interpolate(a, b, j / nd)`` for j < nd, nd = ``validSegmentCount``)."""
    space = si.getStateSpace()
    states = path.getStates()
    scratch = si.allocState()
    untested = []
    for a, b in zip(states[:-1], states[1:]):
        motion = ((a[0], a[1]), (b[0], b[1]))
        if isinstance(recorder, RecordingValidator):
            tested = motion in recorder.asked
        else:
            walked = [motion[1]]
            nd = space.validSegmentCount(a, b)
            for j in range(1, nd):
                space.interpolate(a, b, j / nd, scratch)
                walked.append((scratch[0], scratch[1]))
            tested = all(p in recorder.asked for p in walked)
        if not tested:
            untested.append(motion)
    del states
    return untested




@pytest.mark.parametrize("recording", ["a recording motion validator", "a recording checker, OMPL's discrete validator"])
@pytest.mark.parametrize("name, kind", GENERIC_BUDGETS)
def test_every_motion_of_a_returned_path_was_tested(name, kind, recording):
    """Lazy validation may stay (a motion a shortcut jumps over needs no test), but every motion of a returned
    path has been tested, with and without a tiny budget: seen by a validator that records the motions it is
    asked about, and by a validity callback that records the states OMPL's discrete validator walks."""
    if recording.startswith("a recording motion"):
        ss = users_setup()
        si = ss.getSpaceInformation()
        recorder = RecordingValidator(si)
        si.setMotionValidator(recorder)
    else:
        recorder = RecordingChecker()
        ss = users_setup(checker=recorder)
        si = ss.getSpaceInformation()
    path = path_of_rows(si, DENSE_AROUND)
    if name == SIMPLIFY:
        as_solution(ss, path)
    before, length = rows_of(si, path), path.length()
    shorten(name, ss, path, **budget(name, si, kind))
    untested = untested_motions(si, path, recorder)          # before the re-check below asks anything
    assert_promises(si, path, before, length, name)
    assert not untested, f"{name} ({kind}) returned motions it never tested: {untested}"


# -- 5. non-finite values the distance check misses --------------------------------------------------------------

def _so3():
    return ob.SO3StateSpace()


def _se3():
    space = ob.SE3StateSpace()
    bounds = ob.RealVectorBounds(3)
    bounds.setLow(0.0)
    bounds.setHigh(10.0)
    space.setBounds(bounds)
    return space


def _compound(*parts):
    space = ob.CompoundStateSpace()
    for part, weight in parts:
        space.addSubspace(part, weight)
    space.lock()
    return space


def _r2(high=10.0):
    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, high)
    return space


IDENTITY = (0.0, 0.0, 0.0, 1.0)
# turns about x: OMPL's SO(3) distance from (inf, 0, 0, 0) to them is 0 (|x inf| > 1 reads as "the same rotation"),
# so the path's length is finite and a check by si.distance sees nothing
X_04 = (math.sin(0.2), 0.0, 0.0, math.cos(0.2))
X_10 = (math.sin(0.5), 0.0, 0.0, math.cos(0.5))
INF_Q = (math.inf, 0.0, 0.0, 0.0)
NON_FINITE = {
    # (space, rows: state 1 carries the bad value)
    "SO(3) (inf, 0, 0, 0)": (_so3, [X_04, INF_Q, X_10]),
    "SE(3) rotation (inf, 0, 0, 0)": (_se3, [(1, 1, 1, *X_04), (5, 5, 5, *INF_Q), (9, 9, 9, *X_10)]),
    "(R^2, SO(3)) inf in the second": (lambda: _compound((_r2(), 1.0), (_so3(), 1.0)),
                                      [(1, 1, *X_04), (5, 5, *INF_Q), (9, 9, *X_10)]),
    "(R^2, SO(2)) NaN in the second": (lambda: _compound((_r2(), 1.0), (ob.SO2StateSpace(), 1.0)),
                                      [(1, 1, 0.0), (5, 5, math.nan), (9, 9, 0.5)]),
}


def _free_setup(space, checker=None, resolution=None):
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(checker or (lambda state: True))
    if resolution is not None:
        ss.getSpaceInformation().setStateValidityCheckingResolution(resolution)
    ss.getSpaceInformation().setup()
    return ss


@pytest.mark.parametrize("case", sorted(NON_FINITE))
@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_non_finite_values_the_distance_misses_are_refused(name, case):
    """OMPL's SO(3) distance from (inf, 0, 0, 0) to itself is 0, not NaN: a finiteness check by
    ``si.distance(s, s)`` misses it. Rule: every value of every subspace (quaternions included) finite, else
    PathError naming the state and the rule; the path untouched."""
    build, points = NON_FINITE[case]
    ss = _free_setup(build())
    assert_refused_naming(name, ss, path_of_rows(ss.getSpaceInformation(), points), 1, re.compile("finite"))


def assert_refused_naming(name, ss, path, state, rule):
    """``name`` on ``path`` raises PathError naming ``state`` (its index) and matching ``rule``; the path untouched."""
    si = ss.getSpaceInformation()
    if name == SIMPLIFY:
        as_solution(ss, path)
    before = rows_of(si, path)
    with pytest.raises(PathError) as info:
        changed = shorten(name, ss, path)
        pytest.fail(f"{name} accepted the path (returned {changed}, now {rows_of(si, path).tolist()})")
    message = message_of(info)
    assert re.search(rf"\bstate {state}\b", message) and rule.search(message), f"{name}: {message}"
    np.testing.assert_array_equal(rows_of(si, path), before)


# -- 6. values outside their bounds -----------------------------------------------------------------------------------

BOUNDS_RULE = re.compile(r"satisfiesBounds|\[-π, π\)|\[-pi, pi\)|bounds")


@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_real_values_outside_the_bounds_keep_every_promise(name):
    """An R^n value outside the space's bounds is represented exactly and measured right: it is not refused (OMPL's
    own planners leave such states: RRTConnect on a Dubins space, tests/test_dropin.py's car case). The result
    keeps every promise under the user's checker, which here only knows the wall."""
    ss = users_setup(checker=lambda state: not (40 <= state[0] <= 60 and state[1] <= 80))
    si = ss.getSpaceInformation()
    path = path_of_rows(si, [(10, 10), (10, 120), (90, 120), (90, 10)])       # y = 120 > 100
    if name == SIMPLIFY:
        as_solution(ss, path)
    before, length = rows_of(si, path), path.length()
    shorten(name, ss, path)
    assert_promises(si, path, before, length, name)


@pytest.mark.parametrize("case", ["SO(2) chain, start angle 3π", "SE(2), start yaw 3π"])
@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_angles_outside_their_bounds_are_refused_without_runaway_allocation(name, case):
    """An SO(2) value of 3π: OMPL's SO(2) distance comes out negative and ``validSegmentCount`` wraps to about
    4.29e9. Rule: each state within what its space represents (``si.satisfiesBounds``, SO(2) in [-π, π)), else
    PathError naming the state and the rule; nothing allocates without a bound the input sets. Run in a child
    process with an address-space limit and a timeout."""
    report = child_reports(case, names_and(SIMPLIFY))[name]
    assert report["outcome"] == "raised", f"{name} on {case}: {describe(report)}"
    assert report["path_error"], f"{name} on {case} raised {report['type']}: {report['message']}"
    assert re.search(r"\bstate 0\b", report["message"]) and BOUNDS_RULE.search(report["message"]), (
        f"{name} on {case}: {report['message']}")
    assert report["untouched"], f"{name} on {case} changed the path it refused"


def test_a_negative_distance_is_refused_in_any_space(monkeypatch):
    """Behind the angle rule, for spaces whose angles ptr_ompl cannot find: a motion that ``si.distance`` measures
    negative (a 3π angle in a chain of SO(2)s) is refused by the input check itself (the angle rule is switched
    off here, ``angle_slots`` reporting none)."""
    from ptr_ompl.adapters import paths
    monkeypatch.setattr(paths, "angle_slots", lambda space: [])
    ss = _free_setup(_compound(*[(ob.SO2StateSpace(), 1.0) for _ in range(3)]))
    path = path_of_rows(ss.getSpaceInformation(), _chain_rows())
    with pytest.raises(PathError, match=r"the motion from state 0 to state 1 of the path measures -[\d.]+ .*never negative"):
        paths.check_path_states(ss.getSpaceInformation(), path)


def test_a_motion_cut_into_too_many_pieces_is_refused_not_allocated(monkeypatch):
    """The bound behind the bounds check: TautDropIn refuses a motion whose ``validSegmentCount`` exceeds
    ``MAX_SEGMENTS`` (a distance that came out wrong) instead of building its grid states (lowered here to 4)."""
    from ptr_ompl.postprocessors import dropin
    monkeypatch.setattr(dropin, "MAX_SEGMENTS", 4)
    ss = users_setup(checker=lambda state: True)
    path = path_of_rows(ss.getSpaceInformation(), [(10, 10), (50, 50), (90, 10)])
    before = rows_of(ss.getSpaceInformation(), path)
    with pytest.raises(PathError, match=r"validSegmentCount gives \d+ pieces for one motion, more than 4"):
        POST_PROCESSORS["TautDropIn"](ss.getSpaceInformation()).shorten(path)
    np.testing.assert_array_equal(rows_of(ss.getSpaceInformation(), path), before)


# -- 7. a path of another space with as many values ------------------------------------------------------------------

@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_a_path_of_a_compound_of_another_order_is_refused_without_a_crash(name):
    """A path in a hand-built compound (SO(2), R^2) given to a post-processor built on (R^2, SO(2)): as many
    values, another layout; ``si.distance`` on such a state crashed the interpreter. Rule: compare the spaces,
    not only the value counts, before calling into OMPL with the states: PathError. In a child process."""
    report = child_reports("compound of another order", names_and(SIMPLIFY))[name]
    assert report["outcome"] == "raised", f"{name}: {describe(report)}"
    assert report["path_error"], f"{name} raised {report['type']}: {report['message']}"
    assert report["untouched"], f"{name} changed the foreign path"


# -- 8. a path made on another si --------------------------------------------------------------------------------------

def _two_si(kind):
    """Two SpaceInformation objects over one space object: ``(si_a, si_b, keep)``, si_a with WALL, si_b without."""
    if kind == "polygon map":
        ss = polygon_setup(WALL)
        si_a = ss.getSpaceInformation()
        si_b = ob.SpaceInformation(si_a.getStateSpace())
        si_b.setStateValidityChecker(PolygonValidityChecker(si_b, NO_WALL))
        si_b.setMotionValidator(PolygonMotionValidator(si_b, NO_WALL))
        si_b.setup()
        return si_a, si_b, ss
    ss = users_setup()
    si_a = ss.getSpaceInformation()
    si_b = ob.SpaceInformation(si_a.getStateSpace())
    si_b.setStateValidityChecker(lambda state: True)
    si_b.setup()
    return si_a, si_b, ss


def _belongs_to_a_walled_si(path):
    """Whether ``path``'s own si has WALL: a copy keeps the path's si, and ``check()`` tests through it."""
    probe = og.PathGeometric(path)
    probe.clear()
    state = ob.SpaceInformation(ob.RealVectorStateSpace(2)).allocState()
    for x, y in STRAIGHT:
        state[0], state[1] = x, y
        probe.append(state)          # cloned by the path's own si
    return not probe.check()


@pytest.mark.parametrize("kind, name", [("polygon map", n) for n in NAMES] + [("users callback", n) for n in GENERIC])
def test_a_path_of_another_si_is_checked_under_the_processors_and_stays_on_its_own(kind, name):
    """A path planned on one si (with a wall) given to a post-processor built on another si over the same space
    object (no wall). Rule (docs/api.md, "What a post-processor reads from si"): the processor's si is the one
    that counts (a path does not say which si it was made on: OMPL's bindings do not expose it), so the result
    keeps every promise under the processor's si; and the path stays on its own si (its states rewritten
    through it), never moved silently onto the processor's."""
    si_a, si_b, keep = _two_si(kind)
    path = path_of_rows(si_a, AROUND)
    assert _belongs_to_a_walled_si(path)
    before, length = rows_of(si_a, path), path.length()
    POST_PROCESSORS[name](si_b).shorten(path)
    assert_promises(si_b, path, before, length, name)
    assert _belongs_to_a_walled_si(path), f"{name} moved the path onto the processor's si"


# -- 9. OMPL's constrained spaces ----------------------------------------------------------------------------------------

class SphereConstraint(ob.Constraint):
    """The unit sphere in R^3, as in OMPL's demos/constraint/ConstrainedPlanningSphere.py."""

    def __init__(self):
        super().__init__(3, 1)

    def function(self, x, out):
        out[0] = np.linalg.norm(x) - 1

    def jacobian(self, x, out):
        norm = np.linalg.norm(x)
        out[0, :] = x / norm if np.isfinite(norm) and norm > 0 else [1, 0, 0]


def sphere_obstacles(x):
    """The demo's three walls, each with one narrow gap (True: valid)."""
    if -0.8 < x[2] < -0.6:
        return x[0] > 0 if -0.05 < x[1] < 0.05 else False
    if -0.1 < x[2] < 0.1:
        return x[1] < 0 if -0.05 < x[0] < 0.05 else False
    if 0.6 < x[2] < 0.8:
        return x[0] < 0 if -0.05 < x[1] < 0.05 else False
    return True


# Two solutions of the demo's problem (south pole to north pole), planned once with og.RRTConnect on the
# ProjectedStateSpace (ptr_ompl.seed_ompl(5) and (6), 3 s): inputs, replayed in each constrained space.
SPHERE_PATHS = {
    "seed 5": [
        (0.0, 0.0, -1.0), (0.23627264478292856, 0.04448075206545517, -0.9706681719429002),
        (0.7264682593852918, 0.024839922960367737, -0.6867509347158005),
        (0.9193622488714304, -0.042180932890491706, -0.3911442499264866),
        (0.7482591564371424, -0.6263514120508002, -0.218614142794888),
        (0.09567387399619952, -0.8597077196929097, -0.5017460976778763),
        (-0.025838185344667863, -0.9892786958575449, 0.1437360431502469),
        (0.06400006315390362, -0.9449116824995978, 0.32100763883757555),
        (0.1825069958259679, -0.8375262369447956, 0.5150155326819479),
        (-0.30598206980294795, -0.928818585844219, 0.2089760932486033),
        (-0.39036757149916873, -0.7831516251133588, 0.48403170475098634),
        (-0.8633532408674973, -0.48251509304769813, 0.14764947160339156),
        (-0.9567212518027788, 0.03644896025282422, 0.2887142525844746), (0.0, 0.0, 1.0)],
    "seed 6": [
        (0.0, 0.0, -1.0), (0.036569238027304746, -0.4296187611140825, -0.9022695888308014),
        (0.5371218785006369, 0.021097279155457633, -0.843240767781174),
        (0.9031575859322614, -0.0799857902299134, -0.42179218619399106),
        (0.8441815000567752, 0.35928648580740624, -0.39783264833099885),
        (0.9263326554579034, -0.25879388306056994, -0.27373990853133023),
        (0.6269808886007551, -0.7672200928909676, -0.13516025448993255),
        (0.7362446159821279, -0.6275300508455555, -0.25327830685454455),
        (-0.09489679173974111, -0.946130858600587, -0.30956582066051763),
        (-0.08645370004265358, -0.9228981014039701, -0.3752130756968392),
        (0.037259925946199625, -0.9823079504144159, 0.18352871293373493),
        (-0.42926166112172204, -0.7783982359059468, 0.4580727154388593),
        (-0.566997862583312, -0.7760255432961058, 0.27622052779968936),
        (-0.8596573355154346, -0.42502769930227463, 0.2834443866445768),
        (-0.8330423182268916, -0.050349667617574506, 0.5509132481743079),
        (-0.054909060109151885, -0.022683388072337, 0.9982336695501152), (0.0, 0.0, 1.0)],
}
CONSTRAINED = ["ProjectedStateSpace", "AtlasStateSpace", "TangentBundleStateSpace"]


def constrained_setup(kind, rows):
    """``(ss, constraint, path)``: the demo's sphere in ``kind`` (built as the demo's ConstrainedProblem does),
    its obstacles, and a path through ``rows`` (atlas spaces: a chart anchored at each state)."""
    ambient = ob.RealVectorStateSpace(3)
    ambient.setBounds(-2.0, 2.0)
    constraint = SphereConstraint()
    space = getattr(ob, kind)(ambient, constraint)
    si = (ob.TangentBundleSpaceInformation if kind == "TangentBundleStateSpace" else ob.ConstrainedSpaceInformation)(space)
    space.setup()
    ss = og.SimpleSetup(si)
    ss.setStateValidityChecker(sphere_obstacles)
    si.setup()
    path = og.PathGeometric(si)
    state = space.allocState()
    for row in rows:
        state.copy(list(row))
        if kind != "ProjectedStateSpace":
            space.anchorChart(state)
        path.append(state)
    return ss, constraint, path


def constrained_rows(path):
    states = path.getStates()
    rows = np.array([[s[k] for k in range(3)] for s in states], dtype=float)
    del states
    return rows


@pytest.mark.parametrize("rows", sorted(SPHERE_PATHS))
@pytest.mark.parametrize("kind", CONSTRAINED)
@pytest.mark.parametrize("name", NAMES + [SIMPLIFY])
def test_constrained_spaces_work_or_are_refused(name, kind, rows):
    """OMPL's constrained spaces over the sphere of the ConstrainedPlanningSphere demo. Rule: work, with every
    state valid (``si.isValid``: OMPL's constrained motion validator never tests a motion's end state), every
    motion ``si.checkMotion``, every state on the manifold within the constraint's tolerance, never longer, start
    and goal kept; or refuse with StateSpaceError naming what is missing. Never a TypeError from OMPL
    (``getName()`` on these wrapper spaces raises one)."""
    ss, constraint, path = constrained_setup(kind, SPHERE_PATHS[rows])
    si = ss.getSpaceInformation()
    assert bad_motions(si, path) == ([], []), "the demo's solution must be valid in every constrained space"
    if name == SIMPLIFY:
        as_solution(ss, path)
    before, length = constrained_rows(path), path.length()
    try:
        shorten(name, ss, path)
    except StateSpaceError as error:
        if kind not in str(error) and "PolygonMap" not in str(error):     # else it names a property the space lacks
            check_refusal(type("Case", (), {"si": si, "kind": kind})(), name, error)
        np.testing.assert_array_equal(constrained_rows(path), before)
        return
    after = constrained_rows(path)
    states_bad, motions_bad = bad_motions(si, path)
    assert not states_bad, f"{name} on {kind}: state(s) {states_bad} of the result invalid: {after[states_bad].tolist()}"
    assert not motions_bad, f"{name} on {kind}: motion(s) {motions_bad} of the result fail si.checkMotion"
    states = path.getStates()
    off = [i for i, s in enumerate(states) if not abs(constraint.distance(s)) <= constraint.getTolerance()]
    del states
    assert not off, f"{name} on {kind}: state(s) {off} off the sphere: {after[off].tolist()}"
    assert path.length() <= length * (1 + LENGTH_TOLERANCE), f"{name} on {kind} lengthened {length} to {path.length()}"
    assert after[0].tolist() == before[0].tolist() and after[-1].tolist() == before[-1].tolist(), (
        f"{name} on {kind}: start or goal moved")


# -- the child process of situations 6 and 7 ---------------------------------------------------------------------------

CHILD_SECONDS = 60
CHILD_MEMORY = 1 << 30      # bytes of address space; the interpreter with OMPL, numpy and shapely takes ~170 MB
_CHILD_REPORTS: dict[str, dict[str, dict]] = {}


def describe(report):
    if report["outcome"] == "raised":
        return f"raised {report['type']}: {report['message']}"
    if report["outcome"] == "returned":
        return f"returned {report['changed']}: {report['rows']}"
    return report["how"]


def child_reports(case, names):
    """What each of ``names`` did on ``case``, run in child processes (one runs every name in turn; a name that
    kills its child, or outlives CHILD_SECONDS, is reported as such and the rest go on in a new child)."""
    if case not in _CHILD_REPORTS:
        reports: dict[str, dict] = {}
        todo = list(names)
        while todo:
            def limit():
                resource.setrlimit(resource.RLIMIT_AS, (CHILD_MEMORY, CHILD_MEMORY))
            how = None
            try:
                run = subprocess.run([sys.executable, str(Path(__file__)), "--child", case, *todo], capture_output=True,
                                     text=True, timeout=CHILD_SECONDS, preexec_fn=limit, cwd=ROOT, env=dict(os.environ))
                out, err, code = run.stdout, run.stderr, run.returncode
            except subprocess.TimeoutExpired as expired:
                out = expired.stdout.decode() if isinstance(expired.stdout, bytes) else (expired.stdout or "")
                err = expired.stderr.decode() if isinstance(expired.stderr, bytes) else (expired.stderr or "")
                code, how = None, f"no answer in {CHILD_SECONDS} s"
            started = None
            for line in out.splitlines():
                if not line.startswith("{"):
                    continue
                record = json.loads(line)
                if "start" in record:
                    started = record["start"]
                else:
                    reports[record["name"]] = record
                    started = None
            if started is None:
                if code not in (0, None) or how:
                    lost = [n for n in todo if n not in reports]
                    for n in lost:
                        reports[n] = {"outcome": "died", "how": f"the child exited {code} before {n}: {err[-500:]}"}
                break
            if how is None:
                how = (f"the interpreter died of {signal.Signals(-code).name}" if code is not None and code < 0
                       else f"the child exited {code}")
            reports[started] = {"outcome": "died", "how": f"{how} (stderr: {err[-300:].strip()!r})"}
            todo = [n for n in todo if n not in reports]
        _CHILD_REPORTS[case] = reports
    return _CHILD_REPORTS[case]


def _chain_rows():
    """Around the obstacle of :func:`_chain_free`; the first angle is 3π (π, unnormalised)."""
    return [(3 * math.pi, 0.0, 0.0), (2.0, 0.6, 0.0), (1.0, 0.0, 0.0)]


def _chain_free(state):
    """A disc of radius 0.25 around (2, 0) in the first two angles, taken round the circle as a user's forward
    kinematics would: it lies on the shortcut from the first state to the last, not on the path's motions."""
    a0, a1 = (math.remainder(state[i].value, 2 * math.pi) for i in (0, 1))
    return (a0 - 2.0) ** 2 + a1 ** 2 >= 0.25 ** 2


def _child_case(case):
    """``(ss, path, read)`` of a child case: a setup, the path handed to the post-processor, a reader of its states."""
    if case == "SO(2) chain, start angle 3π":
        space = _compound(*[(ob.SO2StateSpace(), 1.0) for _ in range(3)])
        ss = _free_setup(space, _chain_free)
        path = path_of_rows(ss.getSpaceInformation(), _chain_rows())
        return ss, path, lambda s: [s[i].value for i in range(3)]
    if case == "SE(2), start yaw 3π":
        space = ob.SE2StateSpace()
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0.0)
        bounds.setHigh(100.0)
        space.setBounds(bounds)
        ss = _free_setup(space, WallChecker(read=lambda s: (s.getX(), s.getY())))
        yaws = [3 * math.pi] + [0.0] * (len(AROUND) - 1)
        path = path_of_rows(ss.getSpaceInformation(), [(x, y, yaw) for (x, y), yaw in zip(AROUND, yaws)])
        return ss, path, lambda s: [s.getX(), s.getY(), s.getYaw()]
    if case == "compound of another order":
        theirs = _free_setup(_compound((ob.SO2StateSpace(), 1.0), (_r2(), 1.0)))
        ours = _free_setup(_compound((_r2(), 1.0), (ob.SO2StateSpace(), 1.0)))
        path = path_of_rows(theirs.getSpaceInformation(), [(0.5, 1.0, 2.0), (1.0, 5.0, 5.0), (1.5, 9.0, 8.0)])
        ours.keep = theirs          # the path's own setup lives as long as ours
        return ours, path, lambda s: [s[0].value, s[1][0], s[1][1]]
    raise ValueError(case)


def child_main(case, names):
    for name in names:
        print(json.dumps({"start": name}), flush=True)
        ss, path, read = _child_case(case)
        if name == SIMPLIFY:
            as_solution(ss, path)
        states = path.getStates()
        before = [read(s) for s in states]
        del states
        report = {"name": name}
        try:
            changed = shorten(name, ss, path)
            states = path.getStates()
            report.update(outcome="returned", changed=changed, rows=[read(s) for s in states])
            del states
        except BaseException as error:  # noqa: BLE001 (a MemoryError is a report too)
            states = path.getStates()
            after = [read(s) for s in states]
            del states
            report.update(outcome="raised", type=type(error).__name__, message=str(error)[:2000],
                          path_error=isinstance(error, PathError), ptr_ompl=isinstance(error, PtrOmplError),
                          untouched=json.dumps(after) == json.dumps(before))
        print(json.dumps(report), flush=True)


# -- what held, and must keep holding ---------------------------------------------------------------------------------

class Raised(RuntimeError):
    """What the raising checkers raise."""


class RaisingChecker(WallChecker):
    def __init__(self, at, error=Raised):
        super().__init__()
        self.at, self.error = at, error

    def __call__(self, state):
        if self.calls + 1 >= self.at:
            self.calls += 1
            raise self.error(f"the checker's call {self.calls}")
        return super().__call__(state)


class RaisingValidator(ExactValidator):
    def __init__(self, si, at=3):
        super().__init__(si, WALL)
        self.calls, self.at = 0, at

    def checkMotion(self, s1, s2):
        self.calls += 1
        if self.calls >= self.at:
            raise Raised(f"the validator's call {self.calls}")
        return super().checkMotion(s1, s2)


RAISES = ["checker call 5", "checker call 50", "checker call 500", "validator subclass", "KeyboardInterrupt"]


@pytest.mark.parametrize("when", RAISES)
@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_a_raising_checker_propagates_with_the_path_untouched(name, when):
    """A checker that raises (at its 5th, 50th, 500th call; a validator subclass at its 3rd; KeyboardInterrupt):
    the exception propagates as it was raised, and the path is as it was. A run that finished before the call
    that would raise must not have reached it."""
    at = int(when.rsplit(" ", 1)[1]) if when.startswith("checker") else 20
    error = KeyboardInterrupt if when == "KeyboardInterrupt" else Raised
    checker = RaisingChecker(at, error)
    ss = users_setup(checker=checker)
    si = ss.getSpaceInformation()
    validator = None
    if when == "validator subclass":
        checker.at = math.inf
        validator = RaisingValidator(si)
        si.setMotionValidator(validator)
    path = path_of_rows(si, DENSE_AROUND)
    if name == SIMPLIFY:
        as_solution(ss, path)
    before = rows_of(si, path)
    try:
        shorten(name, ss, path)
    except error:
        assert_untouched(si, path, before, name)
        return
    reached = validator.calls >= validator.at if validator is not None else checker.calls >= at
    assert not reached, f"{name} swallowed the checker's {error.__name__}"
    assert at >= 50, f"{name} finished within {checker.calls} checker calls: the raise at call {at} was never reached"


@pytest.mark.parametrize("value", [None, 1, "yes"])
@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_a_checker_returning_a_non_bool_propagates_ompls_error(name, value):
    """A validity callback returning something else than a bool: OMPL's binding raises (RuntimeError
    std::bad_cast); the error propagates as OMPL raised it, the path untouched."""
    ss = users_setup(checker=lambda state: value)
    si = ss.getSpaceInformation()
    path = path_of_rows(si, AROUND)
    if name == SIMPLIFY:
        as_solution(ss, path)
    before = rows_of(si, path)
    with pytest.raises(Exception) as info:  # noqa: PT011 (whatever OMPL raises, as it raised it)
        shorten(name, ss, path)
    assert not isinstance(info.value, PtrOmplError), f"{name} turned OMPL's error into {info.value!r}"
    assert_untouched(si, path, before, name)


def _so2_line():
    return ob.SO2StateSpace()


def _se2(high=100.0):
    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(high)
    space.setBounds(bounds)
    return space


PRECISE = {
    "R^2": (lambda: _r2(100.0), lambda v: [(10, 10), (v, 50), (90, 10)]),
    "SO(2)": (_so2_line, lambda v: [(0.1,), (v,), (0.5,)]),
    "SE(2)": (_se2, lambda v: [(10, 10, 0.0), (50, 50, v), (90, 10, 0.0)]),
}


@pytest.mark.parametrize("value", [math.nan, math.inf], ids=["nan", "inf"])
@pytest.mark.parametrize("space", sorted(PRECISE))
@pytest.mark.parametrize("name", names_and(SIMPLIFY))
def test_nan_and_inf_are_refused_precisely(name, space, value):
    """NaN and inf in R^2, SO(2) and SE(2), for every post-processor: PathError naming the state and the rule."""
    build, points = PRECISE[space]
    ss = _free_setup(build())
    si = ss.getSpaceInformation()
    path = path_of_rows(si, points(value))
    if name == SIMPLIFY:
        as_solution(ss, path)
    before = rows_of(si, path)
    with pytest.raises(PathError) as info:
        shorten(name, ss, path)
    message = message_of(info)
    assert re.search(r"\bstate 1\b", message) and "finite" in message, f"{name}: {message}"
    np.testing.assert_array_equal(rows_of(si, path), before)


# Spaces beyond the property tests' families: each with a wall across its (x, y) part (or its first angle), a
# valid path around it, and readers of its states' values (Discrete and Time parts included).

def _values(space, state):
    """A state's values, every part: R^n, SO(2), SO(3), SE(2) (Trochoid), Owen, Discrete, Time, compounds."""
    if isinstance(space, ob.SE2StateSpace):
        return [state.getX(), state.getY(), state.getYaw()]
    if isinstance(space, ob.OwenStateSpace):
        return [state[0], state[1], state[2], state.getYaw()]
    if isinstance(space, ob.RealVectorStateSpace):
        return [state[k] for k in range(space.getDimension())]
    if isinstance(space, ob.SO2StateSpace):
        return [state.value]
    if isinstance(space, ob.SO3StateSpace):
        return [state.x, state.y, state.z, state.w]
    if isinstance(space, ob.DiscreteStateSpace):
        return [float(state.value)]
    if isinstance(space, ob.TimeStateSpace):
        return [state.position]
    return [v for i in range(space.getSubspaceCount()) for v in _values(space.getSubspace(i), state[i])]


def _write(space, state, values):
    """The inverse of :func:`_values`; returns the values not used."""
    values = list(values)
    if isinstance(space, ob.SE2StateSpace):
        state.setXY(values[0], values[1])
        state.setYaw(values[2])
        return values[3:]
    if isinstance(space, ob.OwenStateSpace):
        state[0], state[1], state[2] = values[:3]
        state.setYaw(values[3])
        return values[4:]
    if isinstance(space, ob.RealVectorStateSpace):
        for k in range(space.getDimension()):
            state[k] = values[k]
        return values[space.getDimension():]
    if isinstance(space, ob.SO2StateSpace):
        state.value = values[0]
        return values[1:]
    if isinstance(space, ob.SO3StateSpace):
        state.x, state.y, state.z, state.w = values[:4]
        return values[4:]
    if isinstance(space, ob.DiscreteStateSpace):
        state.value = int(values[0])
        return values[1:]
    if isinstance(space, ob.TimeStateSpace):
        state.position = values[0]
        return values[1:]
    for i in range(space.getSubspaceCount()):
        values = _write(space.getSubspace(i), state[i], values)
    return values


def _path_of(si, rows):
    space = si.getStateSpace()
    path = og.PathGeometric(si)
    state = si.allocState()
    for row in rows:
        assert _write(space, state, row) == []
        path.append(state)
    return path


def _rows_of(si, path):
    space = si.getStateSpace()
    states = path.getStates()
    rows = np.array([_values(space, s) for s in states], dtype=float)
    del states
    return rows


def _discrete(low, high):
    return ob.DiscreteStateSpace(low, high)


def _time(high):
    space = ob.TimeStateSpace()
    space.setBounds(0.0, high)
    return space


def _owen():
    space = ob.OwenStateSpace(2.0)
    bounds = ob.RealVectorBounds(3)
    bounds.setLow(0.0)
    bounds.setHigh(100.0)
    space.setBounds(bounds)
    return space


def _xy_wall(read):
    return lambda state: WALL.is_free(read(state))


def _turn(axis, angle):
    half = angle / 2
    return (*(c * math.sin(half) for c in axis), math.cos(half))


def _times(a, b):
    """The quaternion product a b (a's turn, then b's)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def _so3_band(state):
    """Rotations with a large z part and a small x part are forbidden: the way from the identity to a turn about
    z leads over a turn about x."""
    return not (abs(state.z) > 0.3 and abs(state.x) < 0.2)


def _so3_rows():
    """The identity, a turn about x up to 1.4 rad, a turn about z on top of it up to 2 rad, the x turn back to 0.8."""
    rows = [IDENTITY] + [_turn((1, 0, 0), a) for a in np.linspace(0.0, 1.4, 5)[1:]]
    rows += [_times(rows[-1], _turn((0, 0, 1), a)) for a in np.linspace(0.0, 2.0, 5)[1:]]
    rows += [_times(_turn((1, 0, 0), a), _turn((0, 0, 1), 2.0)) for a in (1.2, 1.0, 0.8)]
    return rows


def _heading_rows(z=None, points=AROUND):
    """``points`` with each state heading along its next motion (a car's path: its curves stay near the chords)."""
    yaws = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in zip(points[:-1], points[1:])]
    yaws.append(yaws[-1])
    return [(x, y, yaw) if z is None else (x, y, z, yaw) for (x, y), yaw in zip(points, yaws)]


OTHER_SPACES = {
    "weighted compound (R^2 x1, SO(2) x0.1)": (
        lambda: _compound((_r2(100.0), 1.0), (ob.SO2StateSpace(), 0.1)),
        lambda s: WALL.is_free((s[0][0], s[0][1])), [(x, y, 0.3 * i - 1.2) for i, (x, y) in enumerate(AROUND)]),
    "nested compound ((R^2, SO(2)), SO(2))": (
        lambda: _compound((_compound((_r2(100.0), 1.0), (ob.SO2StateSpace(), 0.5)), 1.0), (ob.SO2StateSpace(), 0.5)),
        lambda s: WALL.is_free((s[0][0][0], s[0][0][1])), [(x, y, 0.1 * i, -0.1 * i) for i, (x, y) in enumerate(AROUND)]),
    "SO(3)": (_so3, _so3_band, _so3_rows()),
    "(R^2, Discrete [0, 3])": (
        lambda: _compound((_r2(100.0), 1.0), (_discrete(0, 3), 1.0)),
        lambda s: WALL.is_free((s[0][0], s[0][1])), [(x, y, i % 4) for i, (x, y) in enumerate(AROUND)]),
    "(R^2, Time [0, 100])": (
        lambda: _compound((_r2(100.0), 1.0), (_time(100.0), 0.1)),
        lambda s: WALL.is_free((s[0][0], s[0][1])), [(x, y, 10.0 * i) for i, (x, y) in enumerate(AROUND)]),
    "Trochoid (radius 2, wind 0.2)": (
        lambda: _set_bounds(ob.TrochoidStateSpace(2.0, 0.2, 0.5)),
        # five states, and a budget below: one Trochoid distance costs ~12 ms (measured here)
        lambda s: WALL.is_free((s.getX(), s.getY())), _heading_rows(points=AROUND[::2])),
    "Owen (radius 2)": (_owen, lambda s: WALL.is_free((s[0], s[1])) and 0.0 <= s[2] <= 100.0, _heading_rows(10.0)),
}


def _set_bounds(space):
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(100.0)
    space.setBounds(bounds)
    return space


@pytest.mark.parametrize("space", sorted(OTHER_SPACES))
@pytest.mark.parametrize("name", GENERIC)
def test_other_spaces_keep_every_promise(name, space):
    """Weighted and nested compounds, SO(3), discrete and time parts, Trochoid and Owen spaces: valid, never
    longer, ends kept; or a refusal (StateSpaceError) naming a property the space lacks by its own answer."""
    build, checker, rows = OTHER_SPACES[space]
    ss = _free_setup(build(), checker)
    si = ss.getSpaceInformation()
    path = _path_of(si, rows)
    before, length = _rows_of(si, path), path.length()
    assert bad_motions(si, path) == ([], []), f"the input on {space} must be valid"
    # a Trochoid distance or interpolation costs ~12 ms: there, the methods that count motion checks get 40
    options = {"max_checks": 40} if "Trochoid" in space and "max_checks" in POST_PROCESSORS[name].budgets else {}
    try:
        processor = POST_PROCESSORS[name](si, **options)
        processor.shorten(path)
    except StateSpaceError as error:
        check_refusal(type("Case", (), {"si": si, "kind": space})(), name, error)
        np.testing.assert_array_equal(_rows_of(si, path), before)
        return
    after = _rows_of(si, path)
    states_bad, motions_bad = bad_motions(si, path)
    assert not states_bad and not motions_bad, f"{name} on {space}: invalid states {states_bad}, motions {motions_bad}"
    assert path.length() <= length * (1 + LENGTH_TOLERANCE), f"{name} on {space} lengthened {length} to {path.length()}"
    assert after[0].tolist() == before[0].tolist() and after[-1].tolist() == before[-1].tolist(), (
        f"{name} on {space}: start or goal moved")


def _loop():
    """AROUND with a loop in the middle: it circles back to (30, 88) before going on."""
    return AROUND[:4] + [(25, 95), (35, 95), (30, 88)] + AROUND[4:]


def _duplicates():
    return [AROUND[0]] * 3 + [p for p in AROUND[1:-1] for _ in (0, 1)] + [AROUND[-1]] * 2


PLAIN_PATHS = {"duplicate states": _duplicates, "a loop": _loop,
               "10,000 states": lambda: DENSE_10000}
DENSE_10000 = np.concatenate([np.linspace(AROUND[i], AROUND[i + 1], 1250, endpoint=False) for i in range(len(AROUND) - 1)]
                             + [np.array([AROUND[-1]])])
assert len(DENSE_10000) == 10_001


@pytest.mark.parametrize("path_kind", sorted(PLAIN_PATHS))
@pytest.mark.parametrize("setup_kind, name", [("polygon map", n) for n in NAMES] + [("users callback", n) for n in GENERIC])
def test_duplicates_loops_and_long_paths_are_fine(setup_kind, name, path_kind):
    """Duplicate states, a loop and a 10,000-state path (on the polygon route; through a user's si for the
    duplicates and the loop, and for the long path where the method goes through si anyway): valid, never longer,
    ends kept, and a second call on the result keeps every promise too."""
    if path_kind == "10,000 states" and setup_kind == "users callback" and name not in THROUGH_SI:
        points = DENSE_10000[::40]                 # 251 states: through si, a motion check costs ~1 ms
    else:
        points = PLAIN_PATHS[path_kind]()
    ss = polygon_setup() if setup_kind == "polygon map" else users_setup()
    si = ss.getSpaceInformation()
    path = path_of_rows(si, points)
    processor = POST_PROCESSORS[name](si)
    for round_ in ("first call", "second call"):
        before, length = rows_of(si, path), path.length()
        processor.shorten(path)
        assert_promises(si, path, before, length, f"{name} on {path_kind}, {round_}")


WALLED_IN = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)], [(80, 0), (100, 0), (100, 3), (80, 3)],
                                  [(80, 17), (100, 17), (100, 20), (80, 20)], [(80, 0), (83, 0), (83, 20), (80, 20)],
                                  [(97, 0), (100, 0), (100, 20), (97, 20)]], start=(10, 10), goal=(90, 10), name="walled in")
_APPROXIMATE: dict[str, tuple] = {}


def _approximate_setup(kind):
    """A setup on WALLED_IN (the goal boxed in) whose solution is the approximate one og.RRT found (seeded, 0.3 s,
    planned once per kind and replayed into a fresh setup as an approximate solution)."""
    def build():
        if kind == "polygon map":
            return WALLED_IN.simple_setup()
        ss = users_setup(WALLED_IN)
        si = ss.getSpaceInformation()
        start, goal = si.allocState(), si.allocState()
        start[0], start[1] = WALLED_IN.start
        goal[0], goal[1] = WALLED_IN.goal
        ss.setStartAndGoalStates(start, goal)       # ss.setup() without a goal kills the interpreter (exit 139)
        return ss

    if kind not in _APPROXIMATE:
        ptr_ompl.seed_ompl(2)
        ss = build()
        si = ss.getSpaceInformation()
        planner = og.RRT(si)
        planner.setRange(10.0)
        ss.setPlanner(planner)
        ss.solve(0.3)
        assert ss.haveSolutionPath() and not ss.haveExactSolutionPath()
        pdef = ss.getProblemDefinition()
        _APPROXIMATE[kind] = (rows_of(si, ss.getSolutionPath()), pdef.getSolutionDifference())
    rows, difference = _APPROXIMATE[kind]
    ss = build()
    ss.setup()
    path = path_of_rows(ss.getSpaceInformation(), rows)
    ss.getProblemDefinition().addSolutionPath(path, True, difference)
    assert ss.haveSolutionPath() and not ss.haveExactSolutionPath()
    return ss


@pytest.mark.parametrize("setup_kind, name", [("polygon map", n) for n in NAMES + [SIMPLIFY]]
                         + [("users callback", n) for n in names_and(SIMPLIFY)])
def test_approximate_solutions_are_fine(setup_kind, name):
    """An approximate solution (the goal walled in): shortened like any valid path, its last state kept."""
    ss = _approximate_setup(setup_kind)
    si = ss.getSpaceInformation()
    path = ss.getSolutionPath() if name == SIMPLIFY else og.PathGeometric(ss.getSolutionPath())
    before, length = rows_of(si, path), path.length()
    assert bad_motions(si, path) == ([], [])
    shorten(name, ss, path)
    assert_promises(si, path, before, length, f"{name} on an approximate solution")


@pytest.mark.parametrize("setup_kind, name", [("polygon map", n) for n in NAMES] + [("users callback", n) for n in GENERIC])
def test_threads_with_a_processor_each_are_fine(setup_kind, name):
    """Two threads, each with its own setup (its own PolygonMap: GEOS' prepared geometries are not safe to share
    between threads) and post-processor, each shortening a path three times: every result is the one a single
    thread gets, bit for bit."""
    def setup():
        world = PolygonMap.from_dict(WALL.to_dict())
        return polygon_setup(world) if setup_kind == "polygon map" else users_setup(world)

    ss = setup()
    si = ss.getSpaceInformation()
    alone = path_of_rows(si, DENSE_AROUND)
    POST_PROCESSORS[name](si).shorten(alone)
    expected = rows_of(si, alone)
    results, errors = [], []

    def work():
        try:
            own = setup()
            own_si = own.getSpaceInformation()
            processor = POST_PROCESSORS[name](own_si)
            for _ in range(3):
                path = path_of_rows(own_si, DENSE_AROUND)
                processor.shorten(path)
                results.append(rows_of(own_si, path))
        except BaseException as error:  # noqa: BLE001 (reported by the test)
            errors.append(error)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(120)
    assert not errors, f"{name}: a thread raised {errors[0]!r}"
    assert len(results) == 6 and all(r.tolist() == expected.tolist() for r in results), f"{name}: threads differ"


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child"]:
        child_main(sys.argv[2], sys.argv[3:])
