"""Setting OMPL up: seeding its global generator, and a ready ``og.SimpleSetup`` over a polygon map."""

from __future__ import annotations

from typing import cast

from ompl import base as ob
from ompl import geometric as og

from ..errors import ParameterError, StateSpaceError
from ..maps import PolygonMap, check_clearance
from .validators import PolygonMotionValidator, PolygonValidityChecker

__all__ = ["MAX_SEED", "seed_ompl", "map_bounds", "make_simple_setup"]

MAX_SEED = 2**32 - 2


def seed_ompl(seed: int) -> None:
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



def map_bounds(world: PolygonMap) -> ob.RealVectorBounds:
    """``ob.RealVectorBounds(2)`` of ``world``'s rectangle (``world.bounds``): an R^2 or SE(2) space's bounds."""
    bounds = ob.RealVectorBounds(2)
    xmin, ymin, xmax, ymax = world.bounds
    bounds.setLow(0, xmin)
    bounds.setHigh(0, xmax)
    bounds.setLow(1, ymin)
    bounds.setHigh(1, ymax)
    return bounds


def make_simple_setup(world: PolygonMap, clearance: float = 0.0) -> og.SimpleSetup:
    """An ``og.SimpleSetup`` for ``world``: R^2 over its bounds, exact checkers, its start and goal.

    Its ``si`` is set up (``si.isSetup()``). The planner is left unset
    (SimpleSetup picks a default); set one with ``ss.setPlanner(...)``. The goal threshold is OMPL's default (machine
    epsilon), so an exact solution ends exactly at the goal.
    """
    if not isinstance(world, PolygonMap):
        raise StateSpaceError(f"make_simple_setup needs a PolygonMap, not {type(world).__name__}")
    eps = check_clearance(clearance)
    space = ob.RealVectorStateSpace(2)
    space.setBounds(map_bounds(world))
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(PolygonValidityChecker(si, world, eps))
    si.setMotionValidator(PolygonMotionValidator(si, world, eps))
    # si.allocState() is typed ob.State; on this R^2 space it is a RealVectorStateType
    start, goal = cast(ob.RealVectorStateType, si.allocState()), cast(ob.RealVectorStateType, si.allocState())
    start[0], start[1] = world.start
    goal[0], goal[1] = world.goal
    ss.setStartAndGoalStates(start, goal)
    # ptr_ompl's own si, set up here: the post-processors refuse an si that is not (CheckingCore), and a
    # later ss.setup() or ss.solve() does not set it up twice
    si.setup()
    return ss

