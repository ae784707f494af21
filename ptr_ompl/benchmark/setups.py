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
* a robot (``--robot KIND [ARGS ...]``, a :class:`~ptr_ompl.robots.RobotScene`): the scene's space
  and its exact state test (``box W H``: a box in SE(2); ``car dubins|reeds RADIUS``: a car on Dubins
  or Reeds-Shepp curves; see :mod:`ptr_ompl.robots`), motions by OMPL's discrete validator at
  ``resolution``.

Every state-validity call is counted inside the checker, and the seconds spent inside the test
(``time.perf_counter`` around it): a :class:`~ptr_ompl.adapters.CountingValidityChecker`, which only
counts, around the state test (with ``exact``, around ptr_ompl's own
:class:`~ptr_ompl.adapters.PolygonValidityChecker`, so a post-processor can tell that the checker in
force tests exactly what the map says); motion checks are counted where a Python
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

from ..adapters.counting import CountingValidityChecker
from ..adapters.setup import map_bounds
from ..adapters.spaces import rows_valid, state_reader, state_writer, states_valid
from ..adapters.validators import PolygonMotionValidator, PolygonValidityChecker
from ..errors import ParameterError
from ..robots import RobotScene, make_robot, robot_args

__all__ = ["CHECKERS", "DEFAULT_CHECKER", "DEFAULT_RESOLUTION", "DEFAULT_PLANNER", "RECHECK_FACTOR", "FINE_FACTOR",
           "planner_names", "check_checker", "check_planner", "check_robot", "check_resolution", "make_setup",
           "make_scene", "lengths_in_map", "planner_range", "robot_config", "make_planner", "solve"]

CHECKERS = ("exact", "si", "discrete", "raster")
# checkers whose motions OMPL's DiscreteMotionValidator tests (at --resolution)
DISCRETE_CHECKERS = ("discrete", "raster")
DEFAULT_CHECKER = "exact"
DEFAULT_RESOLUTION = 0.01       # OMPL's default validity-checking resolution (share of the space's maximum extent)
DEFAULT_PLANNER = "RRT"
RECHECK_FACTOR = 10             # collides_10x: the discrete results re-checked at resolution / 10
FINE_FACTOR = 100               # a robot's "fine re-check": its state test at resolution / 100
# OMPL's planners' default range: a fifth of the space's maximum extent (magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION)
OMPL_RANGE_SHARE = 0.2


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
    """``--robot``'s words as a tuple of strings (``("car", "dubins", "20")``; ``(W, H)`` is ``box W H``), or None.

    The words are checked when the scene is built on each map (:func:`~ptr_ompl.robots.make_robot`).
    """
    words = robot_args(robot)
    return None if words is None else tuple(words)


def check_resolution(resolution):
    """A validity-checking resolution in (0, 1] (share of the space's maximum extent)."""
    if resolution is None:
        return DEFAULT_RESOLUTION
    ok = isinstance(resolution, (int, float)) and not isinstance(resolution, bool) and math.isfinite(resolution)
    if not ok or not 0 < resolution <= 1:
        raise ParameterError(f"resolution {resolution!r} must be a number in (0, 1] (share of the space's extent)")
    return float(resolution)


class ExactMotionValidator(ob.MotionValidator):
    """An exact segment test that is *not* a PolygonMotionValidator: no post-processor fast path."""

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world
        self.checks = 0

    def checkMotion(self, s1, s2):
        self.checks += 1
        return self.world.motion_free(s1[0], s1[1], s2[0], s2[1])


def _space(world, scene):
    if scene is not None:
        return scene.make_space()
    space = ob.RealVectorStateSpace(2)
    space.setBounds(map_bounds(world))
    return space


def _state_test(world, scene, mode=None):
    if mode == "raster":
        # one pixel per state, as OMPL's Point2DPlanning demo checks an image
        if world.raster is None:
            raise ParameterError(f"--checker raster needs an image map; {world.name or 'this map'} has no pixel grid")
        lookup = world.raster.is_free
        return lambda state: lookup(state[0], state[1])
    if scene is None:
        return lambda state: world.is_free((state[0], state[1]))
    return scene.make_state_test()


def _set_xy(state, row):
    state[0], state[1] = float(row[0]), float(row[1])


class BenchSetup:
    """One trial's SimpleSetup and what the report needs from it.

    ``checker.calls`` counts state-validity calls and ``checker.seconds`` the time inside the test;
    ``validator.checks`` counts motion checks (``validator`` is None when OMPL's discrete validator
    checks motions: its count is not reachable). ``scene`` is the robot (a
    :class:`~ptr_ompl.robots.RobotScene`), None for the point robot in R^2.
    """

    def __init__(self, world, checker, resolution, scene=None):
        self.world, self.mode, self.resolution, self.scene = world, checker, resolution, scene
        space = _space(world, scene)
        self.ss = og.SimpleSetup(space)
        si = self.ss.getSpaceInformation()
        self.validator = None
        if checker == "exact":
            # ptr_ompl's own checkers behind the counter, which only counts: the post-processors can tell
            # that the checkers in force test exactly what the map says, and take the polygon fast path
            self.checker = CountingValidityChecker(si, PolygonValidityChecker(si, world).isValid)
            self.validator = PolygonMotionValidator(si, world)
        else:
            self.checker = CountingValidityChecker(si, _state_test(world, scene, checker))
        self.ss.setStateValidityChecker(self.checker)
        if checker == "si":
            self.validator = ExactMotionValidator(si, world)
        if self.validator is not None:
            si.setMotionValidator(self.validator)
        else:
            si.setStateValidityCheckingResolution(resolution)
        if scene is None:
            self._write, self._read = _set_xy, None
            rows = world.start, world.goal
        else:
            self._write, self._read = state_writer(space), state_reader(space)
            rows = scene.start_goal()
        start, goal = si.allocState(), si.allocState()
        self._write(start, rows[0])
        self._write(goal, rows[1])
        self.ss.setStartAndGoalStates(start, goal)
        self._rechecks = {}
        self._batch = None

    def _batch_test(self):
        """The scene's vectorized state test (built once), None without a scene or without one."""
        if self._batch is None and self.scene is not None:
            self._batch = self.scene.make_batch_test() or False
        return self._batch or None

    @property
    def si(self):
        return self.ss.getSpaceInformation()

    def counts(self):
        """``(validity calls, motion checks or None)`` so far."""
        return self.checker.calls, (self.validator.checks if self.validator is not None else None)

    def to_array(self, path):
        """The path's states as an ``(n, 2)`` array; a robot's as ``(n, dim)``, in ``state_reader`` order."""
        states = path.getStates()
        if self._read is None:
            return np.array([(s[0], s[1]) for s in states], dtype=float).reshape(len(states), 2)
        rows = [self._read(s) for s in states]
        return np.array(rows, dtype=float).reshape(len(rows), len(rows[0]) if rows else 0)

    def xy(self, rows):
        """The ``(n, 2)`` points to draw for ``rows`` (the scene's ``tip_xy``; the point robot's own)."""
        if self.scene is None:
            return rows[:, :2]
        return np.asarray(self.scene.tip_xy(rows), dtype=float)

    def valid_own(self, path):
        """The path under the run's own checkers (``si.isValid``, ``si.checkMotion``); not counted as a cost."""
        si = self.si
        saved = (self.checker.calls, self.checker.seconds,
                 self.validator.checks if self.validator is not None else 0)
        try:
            ok = states_valid(si, path.getStates())
        finally:
            self.checker.calls, self.checker.seconds = saved[0], saved[1]
            if self.validator is not None:
                self.validator.checks = saved[2]
        return bool(ok)

    def valid_exact(self, rows):
        """The exact check: the polygon test of the segments; a robot's fine re-check (resolution / 100)."""
        if self.scene is None:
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
            si = ob.SpaceInformation(_space(self.world, self.scene))
            si.setStateValidityChecker(_state_test(self.world, self.scene, self.mode))
            si.setStateValidityCheckingResolution(self.resolution / factor)
            si.setup()
            self._rechecks[factor] = si
        batch = self._batch_test()
        if batch is not None:
            return bool(np.all(batch(_discrete_states(si, rows))))
        return rows_valid(si, rows, _set_xy if self.scene is None else None)


def _discrete_states(si, rows):
    """The values of every state OMPL's ``DiscreteMotionValidator`` tests along ``rows`` in ``si``, as an array.

    The first row (``si.isValid``), then for each segment ``a -> b`` its ``nd = validSegmentCount(a, b)``
    states: ``b`` and ``interpolate(a, b, j / nd)`` for ``j = 1 .. nd - 1`` (the validator tests them in
    another order and stops at the first invalid one; the verdict on the whole path is the same).
    """
    space = si.getStateSpace()
    write, read = state_writer(space), state_reader(space)
    a, b, out = si.allocState(), si.allocState(), si.allocState()
    write(a, rows[0])
    values = [read(a)]
    for row in rows[1:]:
        write(b, row)
        nd = space.validSegmentCount(a, b)
        for j in range(1, nd):
            space.interpolate(a, b, j / nd, out)
            values.append(read(out))
        values.append(read(b))
        a, b = b, a
    return np.array(values, dtype=float)


def make_scene(world, robot):
    """The :class:`~ptr_ompl.robots.RobotScene` of ``robot`` (``--robot``'s words) in ``world``; None for none."""
    return None if robot is None else make_robot(world, list(robot))


def make_setup(world, checker=DEFAULT_CHECKER, resolution=DEFAULT_RESOLUTION, robot=None):
    """The :class:`BenchSetup` of one trial (``robot``: ``--robot``'s words, or a RobotScene, or None)."""
    scene = robot if robot is None or isinstance(robot, RobotScene) else make_scene(world, check_robot(robot))
    return BenchSetup(world, checker, resolution, scene)


def lengths_in_map(world, scene):
    """Whether a path's length is a length in ``world`` (the point robot's, a box's or car's centre): only then do
    the map's optimum, its taut string and a rope delta of half a map step mean something."""
    return world is not None and (scene is None or scene.map_lengths)


def planner_range(scene, world):
    """The planner's range: the scene's (None: OMPL's default), the map's step for the point robot."""
    if scene is not None:
        return scene.planner_range
    return world.step


def robot_config(robot, planner, worlds, scenes, in_map, rope_delta, maps):
    """The run's ``config`` entries a robot adds: its kind, space and ranges, and what does not apply to it.

    ``worlds`` are the run's ``(name, world or None)``, ``scenes`` and ``in_map`` (lengths are map
    lengths) by name; ``rope_delta`` and ``maps`` as given to :func:`~ptr_ompl.benchmark.run_benchmark`.
    """
    if robot is None:
        return {}
    scene = next(iter(scenes.values()))
    ranges = {name: s.planner_range for name, s in scenes.items()}
    fixed = [r for r in ranges.values() if r is not None]
    range_text = ("OMPL's default (a fifth of the space's maximum extent)" if not fixed else
                  "the map's step" if all(r == w.step for (_, w), r in zip(worlds, ranges.values()) if w) else
                  "the scene's own")
    not_applicable = []
    if worlds[0][1] is None:
        not_applicable.append(f"--maps (robot {scene.kind} brings its own world"
                              + (f"; --maps {' '.join(map(str, maps))} was ignored)" if maps else ")"))
    bounds = ("the map's optimum and taut string are a point robot's: the robot's centre stays in the free region, "
              "so they bound the length of its path from below (the taut string within the raw path's homotopy "
              "class)") if all(in_map.values()) else None
    if not all(in_map.values()):
        not_applicable.append("the map's optimum and taut string (a path's length here is not a length in the map): "
                              "those columns are empty")
        if rope_delta is None:
            not_applicable.append("ropeShortcutPath's delta of half a map step: OMPL's default delta 1.0 "
                                  "(in the space's distance) instead")
    if not fixed:
        not_applicable.append("the planner range of one map step: OMPL's default range instead")
    return {
        "robot_kind": scene.kind,
        "state_space": scene.space_name,
        "robot_units": scene.units,
        "planner": (f"ompl.geometric.{planner}, range = {range_text} where it has one, until its "
                    "first exact solution or the time limit"),
        "planner_ranges": ranges,
        # the planner's range in the printed tables' heading, in a few words
        "planner_range_text": ("OMPL's default" if not fixed else "map step" if range_text == "the map's step"
                               else ", ".join(sorted({f"{r:g}" for r in fixed}))),
        "perturb_step": "perturbPath's stepSize = the planner's range (OMPL's simplify gives it none)",
        "not_applicable": not_applicable,
        "length_bounds": bounds,
    }


def make_planner(name, si, step):
    """``og.<name>(si)``, with range ``step`` where the planner has one (None: OMPL's default)."""
    planner = getattr(og, name)(si)
    if step is not None and hasattr(planner, "setRange"):
        planner.setRange(step)
    if hasattr(planner, "setStopOnSolnImprovement"):       # BITstar: otherwise it only publishes at the time limit
        planner.setStopOnSolnImprovement(True)
    return planner


def solve(ss, time_limit):
    """Plan until the first exact solution or ``time_limit`` s, whichever comes first (any planner)."""
    ptc = ob.plannerOrTerminationCondition(ob.timedPlannerTerminationCondition(time_limit),
                                           ob.exactSolnPlannerTerminationCondition(ss.getProblemDefinition()))
    return ss.solve(ptc)
