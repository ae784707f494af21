"""The checkers a benchmark trial plans and post-processes with (``--checker``, ``--robot``, ``--planner``).

* ``exact`` (the default): :meth:`PolygonMap.simple_setup`'s exact checkers, whose
  ``PolygonMotionValidator`` lets ptr_ompl's post-processors take their polygon fast path.
* ``si``: the same exact tests, behind a plain Python ``MotionValidator`` (not a
  ``PolygonMotionValidator``): every post-processor goes through ``si.checkMotion``.
* ``discrete``: the map's state test behind OMPL's own ``DiscreteMotionValidator`` (no motion
  validator set) at ``resolution``, as a typical user's script has it.
* ``raster`` (image maps): the map's pixel grid, one lookup per state
  (:class:`~ptr_ompl.maps.raster.RasterGrid`), behind the same validator: what an OMPL user's
  script on an image runs today. The exact check then says how often a result clips a pixel.
* a robot (``--robot W H``): SE(2) over the map, a ``W x H`` box centred at the state and rotated by
  its yaw, checked exactly against the map's free region; motions by OMPL's discrete validator.

Every state-validity call is counted inside the checker; motion checks are counted where a Python
validator makes them (``exact``, ``si``). OMPL's ``DiscreteMotionValidator`` keeps its counters out of
Python's reach (OMPL-NOTES), so in ``discrete`` and robot runs the motion checks of the planner and of
OMPL's simplifiers are ``None`` (ptr_ompl's post-processors count their own ``si.checkMotion`` calls).
Validity checks done *for the report* (``valid_own``, the re-checks) never count as a method's cost.
"""

from __future__ import annotations

import math

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from ..adapters.setup import map_bounds
from ..errors import ParameterError

__all__ = ["CHECKERS", "DEFAULT_CHECKER", "DEFAULT_RESOLUTION", "DEFAULT_PLANNER", "RECHECK_FACTOR", "FINE_FACTOR",
           "planner_names", "check_checker", "check_planner", "check_robot", "check_resolution", "make_setup",
           "make_planner", "solve"]

CHECKERS = ("exact", "si", "discrete", "raster")
# checkers whose motions OMPL's DiscreteMotionValidator tests (at --resolution)
DISCRETE_CHECKERS = ("discrete", "raster")
DEFAULT_CHECKER = "exact"
DEFAULT_RESOLUTION = 0.01       # OMPL's default validity-checking resolution (share of the space's maximum extent)
DEFAULT_PLANNER = "RRT"
RECHECK_FACTOR = 10             # collides_10x: the discrete results re-checked at resolution / 10
FINE_FACTOR = 100               # a robot's "fine re-check": its footprint at resolution / 100


def planner_names():
    """Every geometric planner class the ``ompl`` wheel binds (``og.RRT``, ``og.PRM``, ...)."""
    return sorted(name for name in dir(og) if isinstance(getattr(og, name), type)
                  and issubclass(getattr(og, name), ob.Planner))


def check_planner(name):
    """``name`` if ``og.<name>`` is a geometric planner, else ParameterError listing a few."""
    if name is None:
        return DEFAULT_PLANNER
    known = planner_names()
    if name not in known:
        raise ParameterError(f"unknown planner {name!r}; choose an ompl.geometric planner such as "
                             f"{', '.join(n for n in ('RRT', 'RRTConnect', 'PRM', 'KPIECE1', 'BITstar') if n in known)} "
                             f"(all: {', '.join(known)})")
    return name


def check_checker(checker, robot):
    """The checker to run: ``exact`` unless given; a robot checks its motions with OMPL's discrete validator."""
    if robot is not None:
        if checker not in (None, "discrete"):
            raise ParameterError(f"--robot checks motions with OMPL's discrete validator; --checker {checker} "
                                 "would need an exact swept-area test (use --checker discrete or leave it out)")
        return "discrete"
    if checker is None:
        return DEFAULT_CHECKER
    if checker not in CHECKERS:
        raise ParameterError(f"unknown checker {checker!r}; choose from {', '.join(CHECKERS)}")
    return checker


def check_robot(robot):
    """``(W, H)`` as floats > 0, or None."""
    if robot is None:
        return None
    try:
        width, height = (float(v) for v in robot)
    except (TypeError, ValueError):
        raise ParameterError(f"robot {robot!r} must be two numbers W H") from None
    if not (math.isfinite(width) and math.isfinite(height) and width > 0 and height > 0):
        raise ParameterError(f"robot {robot!r}: W and H must be finite lengths > 0 (map units)")
    return (width, height)


def check_resolution(resolution):
    """A validity-checking resolution in (0, 1] (share of the space's maximum extent)."""
    if resolution is None:
        return DEFAULT_RESOLUTION
    ok = isinstance(resolution, (int, float)) and not isinstance(resolution, bool) and math.isfinite(resolution)
    if not ok or not 0 < resolution <= 1:
        raise ParameterError(f"resolution {resolution!r} must be a number in (0, 1] (share of the space's extent)")
    return float(resolution)


class CountingValidityChecker(ob.StateValidityChecker):
    """A state test that counts its calls (OMPL's counters are not reachable from Python)."""

    def __init__(self, si, test):
        super().__init__(si)
        self.test = test
        self.calls = 0

    def isValid(self, state):
        self.calls += 1
        return self.test(state)


class ExactMotionValidator(ob.MotionValidator):
    """An exact segment test that is *not* a PolygonMotionValidator: no post-processor fast path."""

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world
        self.checks = 0

    def checkMotion(self, s1, s2):
        self.checks += 1
        return self.world.motion_free(s1[0], s1[1], s2[0], s2[1])


def _footprint_test(world, robot):
    """``test(x, y, yaw)``: the ``W x H`` box centred at (x, y), rotated by yaw, lies in the free region."""
    import shapely

    width, height = robot
    corners = np.array([(-width / 2, -height / 2), (width / 2, -height / 2), (width / 2, height / 2),
                        (-width / 2, height / 2)])
    free = world.free_region
    shapely.prepare(free)

    def test(x, y, yaw):
        c, s = math.cos(yaw), math.sin(yaw)
        ring = corners @ np.array([[c, s], [-s, c]]) + (x, y)
        return bool(free.covers(shapely.polygons(ring)))

    return test


def _space(world, robot):
    space = ob.SE2StateSpace() if robot is not None else ob.RealVectorStateSpace(2)
    space.setBounds(map_bounds(world))
    return space


def _state_test(world, robot, mode=None):
    if mode == "raster":
        # one pixel per state, as OMPL's Point2DPlanning demo checks an image
        if world.raster is None:
            raise ParameterError(f"--checker raster needs an image map; {world.name or 'this map'} has no pixel grid")
        lookup = world.raster.is_free
        return lambda state: lookup(state[0], state[1])
    if robot is None:
        return lambda state: world.is_free((state[0], state[1]))
    footprint = _footprint_test(world, robot)
    return lambda state: footprint(state.getX(), state.getY(), state.getYaw())


def _set_state(state, row, robot):
    if robot is None:
        state[0], state[1] = float(row[0]), float(row[1])
    else:
        state.setXY(float(row[0]), float(row[1]))
        state.setYaw(float(row[2]))


class BenchSetup:
    """One trial's SimpleSetup and what the report needs from it.

    ``checker.calls`` counts state-validity calls; ``validator.checks`` motion checks (``validator``
    is None when OMPL's discrete validator checks motions: its count is not reachable).
    """

    def __init__(self, world, checker, resolution, robot):
        self.world, self.mode, self.resolution, self.robot = world, checker, resolution, robot
        self.ss = og.SimpleSetup(_space(world, robot))
        si = self.ss.getSpaceInformation()
        test = _state_test(world, robot, checker)
        self.checker = CountingValidityChecker(si, test)
        self.ss.setStateValidityChecker(self.checker)
        self.validator = None
        if checker == "exact":
            from ..adapters import PolygonMotionValidator

            self.validator = PolygonMotionValidator(si, world)
        elif checker == "si":
            self.validator = ExactMotionValidator(si, world)
        if self.validator is not None:
            si.setMotionValidator(self.validator)
        else:
            si.setStateValidityCheckingResolution(resolution)
        start, goal = si.allocState(), si.allocState()
        _set_state(start, (*world.start, 0.0), robot)
        _set_state(goal, (*world.goal, 0.0), robot)
        self.ss.setStartAndGoalStates(start, goal)
        self._rechecks = {}

    @property
    def si(self):
        return self.ss.getSpaceInformation()

    def counts(self):
        """``(validity calls, motion checks or None)`` so far."""
        return self.checker.calls, (self.validator.checks if self.validator is not None else None)

    def to_array(self, path):
        """The path's states as an ``(n, 2)`` array (``(n, 3)``: x, y, yaw for a robot)."""
        states = path.getStates()
        if self.robot is None:
            rows = [(s[0], s[1]) for s in states]
        else:
            rows = [(s.getX(), s.getY(), s.getYaw()) for s in states]
        return np.array(rows, dtype=float).reshape(len(rows), 2 if self.robot is None else 3)

    def valid_own(self, path):
        """The path under the run's own checkers (``si.isValid``, ``si.checkMotion``); not counted as a cost."""
        si = self.si
        saved = self.checker.calls, (self.validator.checks if self.validator is not None else 0)
        try:
            states = path.getStates()
            ok = all(si.isValid(s) for s in states) and all(
                si.checkMotion(a, b) for a, b in zip(states[:-1], states[1:]))
        finally:
            self.checker.calls = saved[0]
            if self.validator is not None:
                self.validator.checks = saved[1]
        return bool(ok)

    def valid_exact(self, rows):
        """The exact check: the polygon test of the segments; a robot's fine re-check (resolution / 100)."""
        if self.robot is None:
            return bool(self.world.path_free(rows[:, :2]))
        return self.recheck(rows, FINE_FACTOR)

    def collides_10x(self, rows):
        """True when the result collides at resolution / 10 (``discrete`` runs only; else None)."""
        if self.mode not in DISCRETE_CHECKERS:
            return None
        return not self.recheck(rows, RECHECK_FACTOR)

    def recheck(self, rows, factor):
        """``rows`` valid under OMPL's discrete validator at ``resolution / factor`` (a space of its own)."""
        si = self._rechecks.get(factor)
        if si is None:
            # the resolution lives in the space: a re-check needs its own space, not this setup's
            si = ob.SpaceInformation(_space(self.world, self.robot))
            si.setStateValidityChecker(_state_test(self.world, self.robot, self.mode))
            si.setStateValidityCheckingResolution(self.resolution / factor)
            si.setup()
            self._rechecks[factor] = si
        a, b = si.allocState(), si.allocState()
        _set_state(a, rows[0], self.robot)
        if not si.isValid(a):
            return False
        for row in rows[1:]:
            _set_state(b, row, self.robot)
            if not si.checkMotion(a, b):
                return False
            a, b = b, a
        return True


def make_setup(world, checker=DEFAULT_CHECKER, resolution=DEFAULT_RESOLUTION, robot=None):
    """The :class:`BenchSetup` of one trial."""
    return BenchSetup(world, checker, resolution, robot)


def make_planner(name, si, step):
    """``og.<name>(si)``, with range ``step`` where the planner has one; stopping at its first exact solution."""
    planner = getattr(og, name)(si)
    if hasattr(planner, "setRange"):
        planner.setRange(step)
    if hasattr(planner, "setStopOnSolnImprovement"):       # BITstar: otherwise it only publishes at the time limit
        planner.setStopOnSolnImprovement(True)
    return planner


def solve(ss, time_limit):
    """Plan until the first exact solution or ``time_limit`` s, whichever comes first (any planner)."""
    ptc = ob.plannerOrTerminationCondition(ob.timedPlannerTerminationCondition(time_limit),
                                           ob.exactSolnPlannerTerminationCondition(ss.getProblemDefinition()))
    return ss.solve(ptc)
