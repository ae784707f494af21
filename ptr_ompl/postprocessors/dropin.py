""":class:`TautDropIn`: the drop-in post-processor of :mod:`ptr_ompl.algorithms.taut_dropin` for any ``si``.

It only calls the validity checker ``si.isValid`` calls (through a cache;
the checker's ``isValid`` directly, :func:`~ptr_ompl.adapters.core.validity_test`),
the space's ``interpolate``, ``validSegmentCount`` and ``si.distance`` (on a
plain ``RealVectorStateSpace`` the same arithmetic in Python, bit for bit:
:func:`~ptr_ompl.adapters.spaces.vector_arithmetic`): it reproduces OMPL's
``DiscreteMotionValidator`` tests state for state, so it is meant for the
user who has nothing but a ``StateValidityChecker`` behind OMPL's default
motion validator (the drop-in case). It always goes through ``si``, also on
a polygon map.
"""

from __future__ import annotations

import warnings

from ompl import base as ob

from ..adapters import CheckingCore, state_key
from ..adapters.core import validity_test
from ..adapters.spaces import vector_arithmetic
from ..algorithms import DropInCounts
from ..algorithms.options import check_int
from ..algorithms.taut_dropin import METRIC, NONMETRIC, taut_dropin
from ..errors import ParameterError, PathError, StateSpaceError
from .base import PathPostProcessor, register_post_processor

__all__ = ["TautDropIn"]

# Motion validators whose checkMotion(s1, s2) walks exactly the states DiscreteWalker walks: s2, then
# space.interpolate(s1, s2, mid / nd) in the same bisection queue (OMPL 2.0.1's DiscreteMotionValidator,
# bound as the bare MotionValidator, and the Dubins and Reeds-Shepp validators that si.setup() installs
# for those spaces: their interpolate with a cached path is the same computation). Any other validator
# gets si.checkMotion on every motion accepted: counted in DropInCounts.validator_motions; its validity
# calls happen inside OMPL and are not in phase_calls.
_REPRODUCED = (ob.MotionValidator, ob.DubinsMotionValidator, ob.ReedsSheppMotionValidator)

# The most pieces one motion may be cut into. validSegmentCount comes from a distance that can be wrong (an SO(2)
# value of 3*pi gives a negative one, and the unsigned count wraps to about 4.29e9): the walk and the grid states
# would allocate without bound. The input's states are checked within bounds first; this stands for the rest.
MAX_SEGMENTS = 1 << 24


def _capped(count):
    """``count(a, b)``, the segment count of a motion, refusing more than :data:`MAX_SEGMENTS` (ValueError)."""
    def segment_count(a, b):
        n = count(a, b)
        if n > MAX_SEGMENTS:
            raise ValueError(f"validSegmentCount gives {n} pieces for one motion, more than {MAX_SEGMENTS} "
                             "(a distance that came out wrong: a value outside its bounds?)")
        return n

    return segment_count


class TautDropIn(PathPostProcessor):
    """Greedy galloping shortcuts, corner cuts backed off from what blocked them, long shortcuts: all through ``si.isValid``.

    See :mod:`ptr_ompl.algorithms.taut_dropin`. Every motion it accepts is tested on the
    same states as ``si.checkMotion`` with OMPL's discrete validator (and the
    Dubins and Reeds-Shepp validators, which walk the same states); with any
    other motion validator (exact, user-written) ``si.checkMotion`` also has
    the last word on every motion. A jump or cut limited by a blocked one
    backs off at least one grid piece and, where the space is a metric space
    (``space_traits(si).metric``: not Dubins), until its line lies half a
    validator step farther from the blocked state (the checker's samples can
    miss an obstacle corner that a tight motion clips); where it is not, the
    corner cuts and the jumps' bisection are off too (the ``NONMETRIC``
    schedule). It never returns a longer path and keeps the start and goal
    states' values exactly. It always goes through ``si``, also on a polygon
    map (it ignores the polygon fast path).

    Input: every state is tested (a colliding state raises
    :class:`~ptr_ompl.errors.PathError`); input motions are tested only as
    far as the output keeps them (lazy validation). A colliding input motion
    that a tested jump passes over is dropped (the output is valid); one the
    output needs raises PathError. ``check_input`` is accepted for symmetry
    and ignored: this validation is always on.

    Keywords: ``recheck`` (an integer >= 1, default 1), the one trade of
    safety against speed: every motion accepted is also walked on ``recheck``
    times the validator's states (``recheck=10`` tests what OMPL's re-check at
    a tenth of the resolution tests, at up to ten times the calls of each
    accepted motion). ``max_calls`` (validity calls; ``max_checks`` is its
    deprecated name) and ``max_time`` (seconds): when a budget runs out the
    search stops, the pieces not yet tested are tested (all the input's
    motions when it stops before any shortcut: their validity calls are
    charged beyond the budget, as the input's states are), and the best valid
    path so far is returned. The rules'
    numbers are the schedule's (``ptr_ompl.algorithms.taut_dropin.METRIC``, or
    ``NONMETRIC`` where the space is no metric space). ``last_stats`` holds the
    validity calls and motion tests of the last call, its ``extras`` the
    cache hits, sweeps, cuts and the calls per phase.
    """

    name = "TautDropIn"
    budgets = ("max_calls", "max_time")
    exact_route = False          # every test goes through si.isValid, also on a polygon map
    checks_own_input = True      # the input's states and kept motions are tested as the work goes

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True,
                 max_calls: int | None = None, max_time: float | None = None, recheck: int = 1,
                 max_checks: int | None = None) -> None:
        super().__init__(si, clearance=clearance, check_input=check_input)
        if self.clearance > 0.0:
            # on a polygon map the base class would accept it, but every test here is si.isValid's
            raise StateSpaceError(f"clearance {self.clearance:g}: TautDropIn tests states with si.isValid only; "
                                  "put the clearance in the validity checker")
        if max_checks is not None:
            warnings.warn("TautDropIn(max_checks=...) is deprecated: TautDropIn counts validity calls, "
                          "give them as max_calls", DeprecationWarning, stacklevel=2)
            if max_calls is not None:
                raise ParameterError("give max_calls only (max_checks is its deprecated name)")
            max_calls = max_checks
        self.max_calls, self.max_time = self._set_budgets(max_calls, max_time)
        self.recheck = check_int(recheck, "recheck", 1)        # 1: the validator's own states only

    @property
    def dropin_stats(self) -> DropInCounts | None:
        """Deprecated (0.2): the last call's ``last_stats.extras``."""
        warnings.warn("TautDropIn.dropin_stats is deprecated: use last_stats (validity_calls, checks) and "
                      "last_stats.extras (the DropInCounts)", DeprecationWarning, stacklevel=2)
        return self.last_stats.extras

    def shorten_states(self, core: CheckingCore, states: list) -> list:
        """Steps 1-5 of :mod:`ptr_ompl.algorithms.taut_dropin` on the path's states, through ``si`` only."""
        si = self.si
        # OMPL's DiscreteMotionValidator (the default) is reproduced state for state; any other motion
        # validator (exact, user-written) also has the last word on every motion accepted. Read at each
        # call: the user may have swapped it since this post-processor was built.
        custom = type(si.getMotionValidator()) not in _REPRODUCED
        # the one rule that depends on the space (read once by the base class): the standoff's distances
        # to a line and the dearer steps need a metric
        schedule = METRIC if self.traits.metric else NONMETRIC
        is_valid = validity_test(si)
        ops = vector_arithmetic(si, states)
        try:
            if ops is not None:
                return self._shorten_values(core, states, ops, is_valid, custom, schedule)
            space = si.getStateSpace()

            def interpolate(a, b, t):              # a state the algorithm may keep (in the path): owned
                out = si.allocState()
                space.interpolate(a, b, float(t), out)
                return out

            scratch = si.allocState()

            def probe(a, b, t):                    # a state tested once and dropped: one scratch state, reused
                space.interpolate(a, b, t, scratch)
                return scratch

            return taut_dropin(states, is_valid, interpolate, si.distance, _capped(space.validSegmentCount),
                               schedule=schedule, recheck=self.recheck, key=state_key(si),
                               budget=core.budget, stats=core.stats,
                               check_motion=si.checkMotion if custom else None, probe=probe)
        except ValueError as error:
            raise PathError(f"{error}; post-processors only shorten valid paths") from None

    def _shorten_values(self, core, states, ops, is_valid, custom, schedule):
        """The same steps on a plain R^n space, with the states as tuples of their values.

        The space's arithmetic runs in Python (:class:`~ptr_ompl.adapters.spaces.VectorArithmetic`:
        the same values bit for bit, without a call into OMPL or a state allocated per interpolation),
        a tuple is its own cache key (``tuple(v)`` is ``v``), and a state is written only for the
        checker: the same states are tested, in the same order. The result's tuples become states
        again; the input's are the input's objects.
        """
        si, write = self.si, ops.write
        values = [ops.read(s) for s in states]
        scratch, other = si.allocState(), si.allocState()

        if ops.dimension == 2:
            def valid(v):
                scratch[0] = v[0]
                scratch[1] = v[1]
                return is_valid(scratch)
        else:
            def valid(v):
                write(scratch, v)
                return is_valid(scratch)

        check_motion = None
        if custom:
            def check_motion(a, b):
                write(scratch, a)
                write(other, b)
                return si.checkMotion(scratch, other)

        out = taut_dropin(values, valid, ops.interpolate, ops.distance, _capped(ops.segment_count), schedule=schedule,
                          recheck=self.recheck, key=tuple, budget=core.budget, stats=core.stats,
                          check_motion=check_motion, linear=True)
        own = {id(v): s for v, s in zip(values, states)}     # `values` stays alive: the ids are its tuples'
        result = []
        for v in out:
            state = own.get(id(v))
            if state is None:
                state = si.allocState()
                write(state, v)
            result.append(state)
        return result


register_post_processor("TautDropIn", TautDropIn)
