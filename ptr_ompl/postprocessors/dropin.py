""":class:`TautDropIn`: the drop-in post-processor of :mod:`ptr_ompl.algorithms.taut_dropin` for any ``si``.

It only calls ``si.isValid`` (through a cache), the space's ``interpolate``,
``validSegmentCount`` and ``si.distance``: it reproduces OMPL's
``DiscreteMotionValidator`` tests state for state, so it is meant for the
user who has nothing but a ``StateValidityChecker`` behind OMPL's default
motion validator (the drop-in case). It always goes through ``si``, also on
a polygon map.
"""

from __future__ import annotations

import warnings

from ompl import base as ob
from ompl import geometric as og

from ..adapters import state_key
from ..algorithms import DropInCounts
from ..algorithms.dropin_walker import DropInStats
from ..algorithms.options import check_int
from ..algorithms.taut_dropin import taut_dropin
from ..errors import ParameterError, PathError, StateSpaceError
from .base import PathPostProcessor, register_post_processor

__all__ = ["TautDropIn"]

# Motion validators whose checkMotion(s1, s2) walks exactly the states DiscreteWalker walks: s2, then
# space.interpolate(s1, s2, mid / nd) in the same bisection queue (OMPL 2.0.1's DiscreteMotionValidator,
# bound as the bare MotionValidator, and the Dubins and Reeds-Shepp validators that si.setup() installs
# for those spaces: their interpolate with a cached path is the same computation). Any other validator
# gets si.checkMotion on every motion accepted: counted in DropInStats.validator_motions; its validity
# calls happen inside OMPL and are not in phase_calls.
_REPRODUCED = (ob.MotionValidator, ob.DubinsMotionValidator, ob.ReedsSheppMotionValidator)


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
    corner cuts and the jumps' bisection are off too (``NONMETRIC_*``). It never returns a
    longer path and keeps the start and goal states' values exactly. It
    always goes through ``si``, also on a polygon map (it ignores the polygon
    fast path).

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
    accepted motion). ``max_calls`` (validity calls; ``max_checks`` is its deprecated name) and ``max_time``
    (seconds): when a budget runs out the search stops, the pieces not yet
    tested are tested, and the best valid path so far is returned. The rules'
    constants are ``ptr_ompl.algorithms.taut_dropin``'s (``MARGIN``,
    ``STANDOFF``, ...). ``dropin_stats`` holds the calls, motion tests, cache
    hits, sweeps and cuts of the last call.
    """

    name = "TautDropIn"
    exact_route = False          # every test goes through si.isValid, also on a polygon map
    budgets = ("max_calls", "max_time")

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
        self.dropin_stats = DropInStats()

    def _run(self, core, path):
        data = core.read_input(path)
        stats, n = core.stats, data.n
        stats.length_before = data.length
        si = self.si
        states = [si.cloneState(s) for s in data.states]    # owned copies: no views into the path
        space = si.getStateSpace()

        def interpolate(a, b, t):              # a state the algorithm may keep (in the path): owned
            out = si.allocState()
            space.interpolate(a, b, float(t), out)
            return out

        scratch = si.allocState()

        def probe(a, b, t):                    # a state tested once and dropped: one scratch state, reused
            space.interpolate(a, b, t, scratch)
            return scratch

        dstats = DropInStats()
        self.dropin_stats = dstats
        if n == 2:
            for i, s in enumerate(states):
                if not si.isValid(s):
                    raise PathError(f"state {i} of the input path is invalid")
            return False
        # OMPL's DiscreteMotionValidator (the default) is reproduced state for state; any other motion
        # validator (exact, user-written) also has the last word on every motion accepted.
        custom = type(si.getMotionValidator()) not in _REPRODUCED
        try:
            out = taut_dropin(states, si.isValid, interpolate, si.distance, space.validSegmentCount,
                              key=state_key(si), max_checks=self.max_calls, max_time=self.max_time,
                              # the one rule that depends on the space (read once by the base class): the
                              # standoff's distances to a line and the dearer steps need a metric
                              safety=self.recheck, metric=self.traits.metric, stats=dstats,
                              check_motion=si.checkMotion if custom else None, probe=probe)
        except ValueError as error:
            raise PathError(f"{error}; post-processors only shorten valid paths") from None
        stats.checks = dstats.motions
        stats.validity_calls = dstats.calls
        stats.passes = dstats.sweeps
        stats.stopped = dstats.stopped and ("max_calls" if dstats.stopped == "max_checks" else dstats.stopped)
        stats.extras = DropInCounts(phase_calls=dict(dstats.phase_calls), blocked=dstats.blocked,
                                    cache_hits=dstats.cache_hits, sweeps=dstats.sweeps, cuts=dstats.cuts,
                                    fallback=dstats.fallback, validator_motions=dstats.validator_motions)
        if len(out) == len(states) and all(a is b for a, b in zip(out, states)):
            return False
        new_path = og.PathGeometric(si, list(out))
        del out, states
        path.assign(new_path)
        return True


register_post_processor("TautDropIn", TautDropIn)
