"""OMPL checkers backed by a :class:`~ptr_ompl.maps.PolygonMap`: an exact state test and an exact motion test.

Validators do not store ``si`` (that makes a reference cycle nanobind reports
as a leak; see ``OMPL-NOTES.md``).
"""

from __future__ import annotations

from ompl import base as ob

from ..maps import PolygonMap, check_clearance
from .counting import CountingValidityChecker

__all__ = ["PolygonValidityChecker", "PolygonMotionValidator", "polygon_validator_of", "polygon_map_of"]


class PolygonValidityChecker(ob.StateValidityChecker):
    """OMPL ``StateValidityChecker`` backed by a :class:`PolygonMap` (exact point test).

    ``clearance()`` is the distance to the nearest obstacle, negative inside one.
    """

    def __init__(self, si: ob.SpaceInformation, world: PolygonMap, clearance: float = 0.0) -> None:
        super().__init__(si)
        self.world = world
        self.min_clearance = check_clearance(clearance)

    def isValid(self, state: ob.State) -> bool:
        # The space is R^2 (PolygonMap.simple_setup). An annotation, not typing.cast: no call per check.
        xy: ob.RealVectorStateType = state  # type: ignore[assignment]
        return self.world.is_free((xy[0], xy[1]), self.min_clearance)

    def clearance(self, state: ob.State) -> float:
        xy: ob.RealVectorStateType = state  # type: ignore[assignment]  # R^2, as in isValid
        return self.world.signed_distance((xy[0], xy[1]))


class PolygonMotionValidator(ob.MotionValidator):
    """OMPL ``MotionValidator`` that tests a whole segment exactly against a :class:`PolygonMap`.

    One GEOS predicate per motion, no sampling resolution: a motion that clips
    a corner or crosses a thin wall is always rejected. ``checks`` counts the
    calls (OMPL's own counters stay at zero for Python validators).
    """

    def __init__(self, si: ob.SpaceInformation, world: PolygonMap, clearance: float = 0.0) -> None:
        super().__init__(si)
        self.world = world
        self.min_clearance = check_clearance(clearance)
        self.checks = 0

    def checkMotion(self, s1: ob.State, s2: ob.State) -> bool:
        self.checks += 1
        a: ob.RealVectorStateType = s1  # type: ignore[assignment]  # R^2, as in isValid
        b: ob.RealVectorStateType = s2  # type: ignore[assignment]
        return self.world.motion_free(a[0], a[1], b[0], b[1], self.min_clearance)




def polygon_validator_of(si: ob.SpaceInformation) -> PolygonMotionValidator | None:
    """``si``'s :class:`PolygonMotionValidator` when ``si``'s checkers in force test exactly what its map says, else None.

    That is: a 2-D RealVector space (a path's first two coordinates are its
    whole state), a motion validator of exactly this class (a user's subclass
    may override ``checkMotion`` with a rule of its own: it is asked through
    ``si`` like any other validator), and a validity checker that is
    ptr_ompl's own :class:`PolygonValidityChecker` (exactly this class) over
    the same map and clearance, or the one counting checker
    (:class:`~ptr_ompl.adapters.counting.CountingValidityChecker`) around
    such a checker's ``isValid`` (it only counts: the bench's exact mode).
    Only then may the post-processors work on the map's coordinates directly.
    Read at each call: a user may swap the checkers of an ``si`` at any time.
    """
    validator = si.getMotionValidator()
    if not (type(validator) is PolygonMotionValidator and si.getStateDimension() == 2
            and isinstance(si.getStateSpace(), ob.RealVectorStateSpace)):
        return None
    checker: object = si.getStateValidityChecker()
    if type(checker) is CountingValidityChecker:
        test = checker.test
        if getattr(test, "__func__", None) is not PolygonValidityChecker.isValid:
            return None
        checker = getattr(test, "__self__", None)
    if (type(checker) is PolygonValidityChecker and checker.world is validator.world
            and checker.min_clearance == validator.min_clearance):
        return validator
    return None


def polygon_map_of(si: ob.SpaceInformation) -> PolygonMap | None:
    """The :class:`PolygonMap` behind ``si`` (see :func:`polygon_validator_of`), or None."""
    validator = polygon_validator_of(si)
    return validator.world if validator is not None else None
