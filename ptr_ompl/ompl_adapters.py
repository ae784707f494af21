"""OMPL glue: exact checkers for a :class:`~ptr_ompl.polygon_map.PolygonMap`, and path conversion.

Pitfalls handled here (see ``OMPL-NOTES.md``): state views returned by a path
are never kept across a mutation (coordinates are copied out first), states
that Python allocated are never freed by hand, and validators do not store
``si`` (that makes a reference cycle nanobind reports as a leak).
"""

from __future__ import annotations

import math

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from .errors import ParameterError, PathError, StateSpaceError
from .polygon_map import PolygonMap, check_clearance

__all__ = [
    "PolygonValidityChecker",
    "PolygonMotionValidator",
    "make_simple_setup",
    "polygon_map_of",
    "polygon_validator_of",
    "path_to_array",
    "path_from_array",
    "check_path_states",
    "read_planar_path",
    "seed_ompl",
]


class PolygonValidityChecker(ob.StateValidityChecker):
    """OMPL ``StateValidityChecker`` backed by a :class:`PolygonMap` (exact point test).

    ``clearance()`` is the distance to the nearest obstacle, negative inside one.
    """

    def __init__(self, si, world, clearance=0.0):
        super().__init__(si)
        self.world = world
        self.min_clearance = check_clearance(clearance)

    def isValid(self, state):
        return self.world.is_free((state[0], state[1]), self.min_clearance)

    def clearance(self, state):
        return self.world.signed_distance((state[0], state[1]))


class PolygonMotionValidator(ob.MotionValidator):
    """OMPL ``MotionValidator`` that tests a whole segment exactly against a :class:`PolygonMap`.

    One GEOS predicate per motion, no sampling resolution: a motion that clips
    a corner or crosses a thin wall is always rejected. ``checks`` counts the
    calls (OMPL's own counters stay at zero for Python validators).
    """

    def __init__(self, si, world, clearance=0.0):
        super().__init__(si)
        self.world = world
        self.min_clearance = check_clearance(clearance)
        self.checks = 0

    def checkMotion(self, s1, s2):
        self.checks += 1
        return self.world.motion_free(s1[0], s1[1], s2[0], s2[1], self.min_clearance)


# OMPL's generator (a Mersenne twister) keeps only 32 bits of its seed, which is seed + 1.
MAX_SEED = 2**32 - 2


def seed_ompl(seed):
    """Seed OMPL's global random generator from a ptr_ompl ``seed`` (an int >= 0).

    OMPL refuses the seed 0 (it warns and uses 1), so ptr_ompl's seed ``s``
    sets OMPL's seed ``s + 1``: seeds 0 and 1 stay distinct. The seed reaches
    every planner, sampler and simplifier created afterwards (OMPL-NOTES), so
    reseeding before each trial makes a trial's path independent of what ran
    before it in the process; OMPL's error message about a late reseed is
    hidden, and the caller's log level restored.
    """
    from ompl import util as ou

    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise ParameterError(f"seed {seed!r} must be an integer in [0, {MAX_SEED}]")
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(seed + 1)
    finally:
        ou.setLogLevel(level)


def make_simple_setup(world, clearance=0.0):
    """An ``og.SimpleSetup`` for ``world``: R^2 over its bounds, exact checkers, its start and goal.

    The planner is left unset (SimpleSetup picks a default); set one with
    ``ss.setPlanner(...)``. The goal threshold is OMPL's default (machine
    epsilon), so an exact solution ends exactly at the goal.
    """
    if not isinstance(world, PolygonMap):
        raise StateSpaceError(f"make_simple_setup needs a PolygonMap, not {type(world).__name__}")
    eps = check_clearance(clearance)
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    xmin, ymin, xmax, ymax = world.bounds
    bounds.setLow(0, xmin)
    bounds.setHigh(0, xmax)
    bounds.setLow(1, ymin)
    bounds.setHigh(1, ymax)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(PolygonValidityChecker(si, world, eps))
    si.setMotionValidator(PolygonMotionValidator(si, world, eps))
    start, goal = si.allocState(), si.allocState()
    start[0], start[1] = world.start
    goal[0], goal[1] = world.goal
    ss.setStartAndGoalStates(start, goal)
    return ss


def polygon_validator_of(si):
    """``si``'s :class:`PolygonMotionValidator` when ``si`` is a 2-D RealVector space behind one, else None.

    Only then are a path's first two coordinates its whole state, so the
    post-processors may work on the map's coordinates directly.
    """
    validator = si.getMotionValidator()
    if (isinstance(validator, PolygonMotionValidator) and si.getStateDimension() == 2
            and isinstance(si.getStateSpace(), ob.RealVectorStateSpace)):
        return validator
    return None


def polygon_map_of(si):
    """The :class:`PolygonMap` behind ``si`` (see :func:`polygon_validator_of`), or None."""
    validator = polygon_validator_of(si)
    return validator.world if validator is not None else None


def _printed_dimension(path):
    """How many values the path's own space prints for a state (0 when that space was never set up).

    A RealVector state does not know its length (reading past it reads foreign
    memory), but a path prints its states with its own space. Only a one-state
    copy is printed, so this costs the same for 10 or 100,000 states.
    """
    first = og.PathGeometric(path)
    first.keepBefore(first.getState(0))
    return len(repr(first).split("\n", 1)[0].split())


def _check_dimension(si, path):
    space = si.getStateSpace()
    values = _printed_dimension(path)
    if values and values != space.getDimension():
        raise PathError(
            f"the path's states have {values} coordinate(s), but this post-processor's space "
            f"{space.getName()} has dimension {space.getDimension()}: the path must come from the "
            "same SpaceInformation"
        )
    return values


def _check_type(si, state, i):
    reference = type(si.allocState())
    if type(state) is not reference:
        raise PathError(
            f"state {i} of the path is a {type(state).__name__}, but this post-processor's space "
            f"{si.getStateSpace().getName()} makes {reference.__name__}: the path must come from "
            "the same SpaceInformation"
        )


def _length_mismatch(si, measured, path):
    return PathError(
        f"the path measures {path.length():g} in its own space but {measured:g} in this post-processor's "
        f"space {si.getStateSpace().getName()}: the path must come from the same SpaceInformation"
    )


def check_path_states(si, path):
    """Raise :class:`PathError` unless every state of ``path`` belongs to ``si``'s space and is finite.

    A state from another kind of space (an SE(2) path given to an R^2
    post-processor, say) is detected by its type, a RealVector path of another
    dimension by what its own space prints (or, where that space was never set
    up, by its length measured both ways); NaN and infinite values by
    ``si.distance(s, s)``, which is NaN for them in every OMPL space.
    """
    if path.getStateCount() and isinstance(si.getStateSpace(), ob.RealVectorStateSpace):
        _check_dimension(si, path)
    states = path.getStates()
    length = 0.0
    for i, state in enumerate(states):
        _check_type(si, state, i)
        if not math.isfinite(si.distance(state, state)):
            raise PathError(f"state {i} of the path has a NaN or infinite value; a path must be finite")
        if i:
            length += si.distance(states[i - 1], state)
    if not math.isclose(length, path.length(), rel_tol=1e-9, abs_tol=1e-12):
        raise _length_mismatch(si, length, path)


def read_planar_path(si, path):
    """The checks of :func:`check_path_states` for a 2-D RealVector ``si``, returning the (n, 2) coordinates.

    The fast form the post-processors use on polygon maps: the states' type is
    the same for a whole path, so one is checked; finiteness and the length
    cross-check run on the copied coordinates with numpy.
    """
    states = path.getStates()
    if not states:
        return np.zeros((0, 2))
    dimension = _check_dimension(si, path)
    _check_type(si, states[0], 0)
    xy = np.array([[s[0], s[1]] for s in states], dtype=float)
    del states
    bad = np.flatnonzero(~np.isfinite(xy).all(axis=1))
    if bad.size:
        raise PathError(f"state {int(bad[0])} of the path has a NaN or infinite value; a path must be finite")
    if not dimension:
        length = float(np.hypot(*np.diff(xy, axis=0).T).sum())
        if not math.isclose(length, path.length(), rel_tol=1e-9, abs_tol=1e-12):
            raise _length_mismatch(si, length, path)
    return xy


def path_to_array(path, dim=None):
    """Copy a RealVector ``og.PathGeometric``'s coordinates into an ``(n, dim)`` float array.

    The copy is taken before anything can free the states, so it is safe to
    keep after the path changes.
    """
    states = path.getStates()
    if dim is None:
        dim = 2
    return np.array([[s[k] for k in range(dim)] for s in states], dtype=float).reshape(len(states), dim)


def path_from_array(si, points):
    """A new ``og.PathGeometric`` on ``si`` through the given RealVector coordinates."""
    path = og.PathGeometric(si)
    state = si.allocState()
    for row in np.asarray(points, dtype=float):
        for k, value in enumerate(row):
            state[k] = float(value)
        path.append(state)            # append clones the state
    return path
