"""The one checking core: what a post-processor checks a path against, read from ``si`` at each call.

Every post-processor goes through a :class:`CheckingCore`, built at each call
(``PathPostProcessor.shorten``), never cached across calls: a user may swap
the checkers of an ``si`` between two calls (a replanning loop with an updated
map), and the core reads what is in force *now*. It holds

* what the space offers (:class:`~ptr_ompl.adapters.spaces.SpaceTraits`:
  symmetric distance and interpolation, metric; how a state's values are read
  and written);
* the validity checker and motion validator in force, and whether they test
  exactly what a :class:`~ptr_ompl.maps.PolygonMap` says, so that the method
  may work on the map's coordinates with batched exact tests (the *exact
  route*, :func:`exact_polygon_route`);
* the input path, read and checked (:meth:`CheckingCore.read_input`), its
  validation (:meth:`CheckingCore.validate_input`, or lazily:
  :meth:`CheckingCore.validate_states` first and
  :meth:`CheckingCore.validate_kept` after the method's work);
* the final gate and the write back into the user's path
  (:meth:`CheckingCore.finish_points`, :meth:`CheckingCore.finish_states`);
* the call's :class:`~ptr_ompl.algorithms.stats.Stats` and
  :class:`~ptr_ompl.algorithms.budget.Budget` (what one check costs against it:
  the unit the post-processor declared).

The pure algorithms below it never see OMPL: they get the core's callables.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og

from ..algorithms.budget import Budget
from ..algorithms.stats import Stats
from ..errors import PathError, StateSpaceError
from ..maps import PolygonMap
from .paths import check_path_states, path_from_array, read_planar_path, write_states
from .spaces import SpaceTraits, space_traits
from .validators import polygon_validator_of

__all__ = ["CheckingCore", "PathInput", "exact_polygon_route", "check_set_up", "SETUP_RULE", "validity_test"]

SETUP_RULE = ("si was never set up (si.isSetup() is False and its space's validSegmentCount is 0): call ss.setup() "
              "(or si.setup()) first: without it si.checkMotion tests end states only, so no shortcut could be trusted")


def check_set_up(si: ob.SpaceInformation) -> None:
    """StateSpaceError unless ``si`` has a validity checker and its space was set up (:data:`SETUP_RULE`).

    What matters is the space: until ``si.setup()`` (``ss.setup()``,
    ``ss.solve()``) has set it up, ``validSegmentCount`` is 0 and OMPL's
    discrete motion validator tests a motion's end state only. Swapping a
    checker or the resolution later makes ``si.isSetup()`` False again but
    leaves the space as it was, so that is not refused (a replanning loop).
    """
    if si.getStateValidityChecker() is None:
        raise StateSpaceError("si has no validity checker: call ss.setStateValidityChecker(...) (or "
                              "si.setStateValidityChecker(...)), then ss.setup()")
    if not si.isSetup() and not si.getStateSpace().getLongestValidSegmentLength() > 0.0:
        raise StateSpaceError(SETUP_RULE)

# A result this much longer than its input (relative) is a method's bug: the gate keeps the input and warns.
# Below it, the difference is rounding in the sum of the lengths (the methods compare lengths as they go).
LONGER_TOLERANCE = 1e-9


def exact_polygon_route(si: ob.SpaceInformation) -> tuple[PolygonMap | None, float]:
    """``(world, clearance)`` when ``si``'s checkers in force test exactly what a polygon map says, else ``(None, 0)``.

    Then a path's (x, y) coordinates are its whole state and a method may
    test its segments on the map directly, in batches, with the same answers
    as ``si.checkMotion``.
    """
    validator = polygon_validator_of(si)
    if validator is None:
        return None, 0.0
    return validator.world, validator.min_clearance


def validity_test(si: ob.SpaceInformation):
    """``test(state) -> bool``: what ``si.isValid`` calls, the validity checker in force's ``isValid``, called directly.

    ``si.isValid(s)`` is ``checker.isValid(s)`` in C++; from Python, the
    bound call into OMPL and back into a Python checker costs ~1.2 us more
    than calling the checker's ``isValid`` (measured on the ompl 2.0.1
    wheel: 1.53 against 0.28 us with a trivial Python checker). Same
    checker, same answers; ``si.isValid`` itself where there is no checker
    or ``si`` is a subclass that overrides it.
    """
    checker = si.getStateValidityChecker()
    if checker is None or type(si).isValid is not ob.SpaceInformation.isValid:
        return si.isValid
    return checker.isValid


@dataclass
class PathInput:
    """The input path as the core read it: its state count, its states (views into the path: read them
    before the path changes), its (n, 2) coordinates on the exact route (else None), its length."""

    n: int
    states: list
    xy: NDArray[np.float64] | None
    length: float


class CheckingCore:
    """What one call of a post-processor checks against (see the module docstring).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        The post-processor's ``si``; its checkers are read now. It must have
        been set up (:func:`check_set_up`), else
        :class:`~ptr_ompl.errors.StateSpaceError` before the path is touched.
    traits : SpaceTraits or None
        What the space offers (None: read now; a post-processor reads it once,
        since an ``si``'s space never changes).
    clearance : float
        The clearance every new segment keeps (only the exact route can honour
        one: StateSpaceError elsewhere).
    stats, budget :
        The call's record and budget (default: new ones, unlimited).
    exact_route : bool
        Whether the method may take the exact polygon route when it applies.
    """

    def __init__(self, si: ob.SpaceInformation, *, traits: SpaceTraits | None = None, clearance: float = 0.0,
                 stats: Stats | None = None, budget: Budget | None = None, exact_route: bool = True) -> None:
        check_set_up(si)
        self.si = si
        self.space = si.getStateSpace()
        self.traits = traits if traits is not None else space_traits(si)
        self.stats = stats if stats is not None else Stats()
        self.budget = budget if budget is not None else Budget()
        world, validator_clearance = exact_polygon_route(si)
        if clearance > 0.0 and world is None:
            raise StateSpaceError(
                f"clearance {clearance:g} is honoured exactly only when si comes from a PolygonMap "
                "(PolygonMap.simple_setup); for another space, put the clearance in its validity checker"
            )
        self.world = world if exact_route else None
        self.validator_clearance = validator_clearance     # what the checkers test: the input is valid under it
        self.segment_clearance = max(clearance, validator_clearance)     # what every new segment keeps

    # -- the input ------------------------------------------------------------------------------------

    def read_input(self, path: og.PathGeometric) -> PathInput:
        """Check that ``path`` is an ``og.PathGeometric`` of at least 2 finite states of this space; read it."""
        if not isinstance(path, og.PathGeometric):
            raise PathError(f"the path is a {type(path).__name__}, not an og.PathGeometric "
                            "(getSolutionPath() returns None when the planner found no solution)")
        n = path.getStateCount()
        if n < 2:
            raise PathError(f"the path has {n} state(s); a path needs at least a start and a goal")
        if self.world is not None:
            xy = read_planar_path(self.si, path)
        else:
            check_path_states(self.si, path)
            xy = None
        return PathInput(n, path.getStates(), xy, path.length())

    def validate_input(self, data: PathInput) -> None:
        """PathError unless the input is valid: every state, and every motion in the path's direction."""
        stats, xy = self.stats, data.xy
        if xy is not None:
            world, eps = self.world, self.validator_clearance
            assert world is not None
            stats.input_checks += data.n - 1
            # Covered segments imply free end points, so one predicate on the whole polyline validates
            # the path; only a colliding path pays for the per-segment test that names the culprit.
            if world.finite_polyline_free(xy, eps):
                return
            segment_ok = world.finite_segments_free(np.stack([xy[:-1], xy[1:]], axis=1), eps)
            if segment_ok.all():
                return          # the segment tests are the rule; the polyline's is only the fast way to pass
            i = int(np.flatnonzero(~segment_ok)[0])
            for k in (i, i + 1):
                if not world.is_free(xy[k], eps):
                    raise PathError(f"state {k} of the input path, {tuple(xy[k].tolist())}, is in collision; "
                                    "post-processors only shorten valid paths")
            raise PathError(f"segment {i} of the input path, {tuple(xy[i].tolist())} -> {tuple(xy[i + 1].tolist())}, "
                            "collides; post-processors only shorten valid paths (it would hide the collision)")
        self.validate_states(data)
        states, check = data.states, self.si.checkMotion
        for i in range(data.n - 1):
            stats.input_checks += 1
            if not check(states[i], states[i + 1]):
                raise PathError(f"motion {i} -> {i + 1} of the input path is invalid; post-processors only "
                                "shorten valid paths (it would hide the collision)")

    def validate_states(self, data: PathInput) -> None:
        """PathError unless every state of the input passes ``si.isValid`` (one call each, counted)."""
        is_valid = self.si.isValid
        for i, state in enumerate(data.states):
            self.stats.validity_calls += 1
            if not is_valid(state):
                raise PathError(f"state {i} of the input path is invalid; post-processors only shorten valid paths")

    def validate_kept(self, data: PathInput, new_states: list) -> None:
        """Lazy validation: motion-check the input motions the result keeps; PathError if one collides.

        The other input motions were replaced by shortcuts that were themselves
        tested, so the result is valid whatever those motions held.
        """
        index = {id(s): i for i, s in enumerate(data.states)}
        check = self.si.checkMotion
        for a, b in zip(new_states[:-1], new_states[1:]):
            i, j = index.get(id(a)), index.get(id(b))
            if i is not None and j == i + 1:
                self.stats.input_checks += 1
                if not check(a, b):
                    raise PathError(f"motion {i} -> {j} of the input path is invalid and no shortcut replaces it; "
                                    "post-processors only shorten valid paths (it would hide the collision)")

    # -- the generic route's tests --------------------------------------------------------------------

    def motion_test(self):
        """``check_motion(a, b)`` for a method that makes new states: ``si.isValid`` of both ends, then ``si.checkMotion``.

        A motion validator need not test a motion's end states (OMPL's
        discrete one assumes ``a`` valid; its constrained one tests neither;
        a user's exact one may know nothing of the validity checker's rules),
        so a state a method makes is tested with ``si.isValid`` before any
        motion from or to it is taken: once per state (the answers are kept
        with the states, whose ids then stay theirs).
        """
        is_valid, check, stats = self.si.isValid, self.si.checkMotion, self.stats
        known: dict[int, tuple[object, bool]] = {}

        def valid(state) -> bool:
            hit = known.get(id(state))
            if hit is None:
                stats.validity_calls += 1        # a call ptr_ompl makes itself: Stats.validity_calls counts it
                hit = known[id(state)] = (state, bool(is_valid(state)))
            return hit[1]

        def check_motion(a, b) -> bool:
            return valid(a) and valid(b) and check(a, b)

        return check_motion

    # -- the exact route's tests ----------------------------------------------------------------------

    def connect_many(self, xy: NDArray[np.float64]):
        """``connect_many(pairs)`` for the batched algorithms: exact tests between rows of ``xy``."""
        world, eps = self.world, self.segment_clearance
        assert world is not None
        test = world.finite_segments_free      # xy was checked finite: skip the public checks per call

        def connect_many(pairs):
            # take() rather than xy[index]: numpy's fancy indexing costs ~4 us more a call on a few pairs
            return test(xy.take(np.array(pairs, dtype=np.intp), axis=0), eps).tolist()

        return connect_many

    # -- the final gate and the write back ------------------------------------------------------------

    def finish_points(self, path: og.PathGeometric, data: PathInput, new_xy) -> bool:
        """The exact route's gate and write back: True iff ``path`` now holds ``new_xy``."""
        xy = data.xy
        assert xy is not None
        new_xy = np.asarray(new_xy, dtype=float)
        # The comparisons and the length on Python floats: on a path of a few dozen rows numpy's cost per
        # call (~3-7 us for each array_equal, hypot, diff and sum) is most of the gate's time.
        rows, new_rows = xy.tolist(), new_xy.tolist()
        if new_xy.shape == xy.shape and new_rows == rows:
            return False
        if not (len(new_rows) >= 2 and new_xy.shape[1:] == xy.shape[1:] and new_rows[0] == rows[0]
                and new_rows[-1] == rows[-1]):
            return self._refuse(f"moved an end of the path ({tuple(xy[0])} -> {tuple(new_xy[0])}, "
                                f"{tuple(xy[-1])} -> {tuple(new_xy[-1])})")
        hypot = math.hypot
        length = sum(hypot(x1 - x0, y1 - y0) for (x0, y0), (x1, y1) in zip(new_rows[:-1], new_rows[1:]))
        if length > data.length * (1.0 + LONGER_TOLERANCE) + LONGER_TOLERANCE:
            return self._refuse(f"returned a longer path ({length:.12g} > {data.length:.12g})")
        path_from_array(self.si, new_xy, into=path)     # the path keeps its own si (docs/api.md)
        return True

    def finish_states(self, path: og.PathGeometric, data: PathInput, new_states: list) -> bool:
        """Any route's gate and write back: True iff ``path`` now holds ``new_states`` (cloned into it)."""
        states = data.states
        if len(new_states) == len(states) and all(a is b for a, b in zip(new_states, states)):
            return False
        if not (len(new_states) >= 2 and new_states[0] is states[0] and new_states[-1] is states[-1]):
            return self._refuse("moved an end of the path (its first and last states must be the input's)")
        distance = self.si.distance
        length = math.fsum(distance(a, b) for a, b in zip(new_states[:-1], new_states[1:]))
        if length > data.length * (1.0 + LONGER_TOLERANCE) + LONGER_TOLERANCE:
            return self._refuse(f"returned a longer path ({length:.12g} > {data.length:.12g})")
        new_path = og.PathGeometric(self.si, list(new_states))     # clones before the old states go
        del states, new_states
        data.states = []
        write_states(path, new_path)                 # the path keeps its own si (docs/api.md)
        return True

    def _refuse(self, what: str) -> bool:
        # A method's bug, never the user's: the promise holds (the input is kept) and the bug is loud.
        warnings.warn(f"{self.stats.method or 'a post-processor'} {what}; the input path is kept", RuntimeWarning,
                      stacklevel=3)
        return False
