"""The drop-in algorithm's motion tests: OMPL's discrete validator's walk, state for state, with a cache and a budget.

:class:`DiscreteWalker` tests a motion ``a -> b`` as OMPL's
``DiscreteMotionValidator`` does (``b`` first, then the ``nd - 1`` interior
states ``interpolate(a, b, j / nd)`` in bisection order, stopping at the
first invalid one), on the very same states, caching every answer by the
state's ``key``; :class:`Budget` stops a search after ``max_checks``
validity calls or ``max_time`` seconds (:class:`BudgetExhausted`);
:class:`DropInStats` counts; :func:`standoff_backoff` (over :func:`line_distance`,
from the metric alone) sizes the back-off of a motion limited by a blocked one.
Used by :mod:`ptr_ompl.algorithms.taut_dropin`.
Nothing here knows about OMPL.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

__all__ = ["BudgetExhausted", "DropInStats", "Budget", "bisection_order", "DiscreteWalker", "Segment", "tally",
           "line_distance", "standoff_backoff"]


class BudgetExhausted(Exception):
    """Raised inside the search when max_checks or max_time is reached."""


@dataclass
class DropInStats:
    """What one call did: validity calls (``phase_calls``: per phase), motion tests (free / blocked), cache hits."""

    calls: int = 0
    phase_calls: dict = field(default_factory=dict)    # "input", "jumps", "cuts", "gate" -> validity calls
    motions: int = 0
    blocked: int = 0
    cache_hits: int = 0
    sweeps: int = 0
    cuts: int = 0
    fallback: bool = False
    stopped: str = ""
    validator_motions: int = 0     # motions also passed to check_motion (a motion validator of the user's)


class Budget:
    """``max_checks`` validity calls and ``max_time`` seconds; None means unlimited."""

    def __init__(self, max_checks=None, max_time=None):
        self.max_checks = max_checks
        self.deadline = None if max_time is None else time.perf_counter() + max_time
        self.enforced = True

    def check(self, stats):
        if not self.enforced or (self.max_checks is None and self.deadline is None):
            return
        if self.max_checks is not None and stats.calls >= self.max_checks:
            raise BudgetExhausted("max_checks")
        if self.deadline is not None and time.perf_counter() >= self.deadline:
            raise BudgetExhausted("max_time")


def bisection_order(nd):
    """The interior indices 1 .. nd-1 in OMPL's DiscreteMotionValidator order (queue of halves)."""
    return list(_bisection_indices(nd))


class _Order:
    """OMPL's order for one ``nd`` as its levels (the queue of halves runs level by level: all the middles
    of one depth, in order, before the next), each level a list, built when a walk first needs it (a
    blocked motion needs the first few) and kept: iterate :meth:`chunks` for the lists in order."""

    __slots__ = ("levels", "_lo", "_hi")

    def __init__(self, nd):
        self.levels = []
        self._lo, self._hi = ([1], [nd - 1]) if nd >= 2 else ([], [])

    @property
    def complete(self):
        return not self._lo

    def _grow(self):
        lo, hi = self._lo, self._hi
        mids = [(a + b) // 2 for a, b in zip(lo, hi)]
        nlo, nhi = [], []
        for a, m, b in zip(lo, mids, hi):          # children in queue order: left half, then right half
            if a < m:
                nlo.append(a)
                nhi.append(m - 1)
            if b > m:
                nlo.append(m + 1)
                nhi.append(b)
        self.levels.append(mids)
        self._lo, self._hi = nlo, nhi

    def chunks(self):
        """The levels' lists in order, building the missing ones as they are reached."""
        i = 0
        while True:
            if i < len(self.levels):
                yield self.levels[i]
                i += 1
            elif self._lo:
                self._grow()
            else:
                return


_ORDERS: dict[int, "_Order"] = {}   # nd -> _Order, shared by every walk: the segment counts of one space recur
_ORDERS_MAX = 1 << 16    # nd values kept at most (about 64 MB at the worst; a bounded space's counts are fewer)


def _order(nd):
    order = _ORDERS.get(nd)
    if order is None:
        if len(_ORDERS) >= _ORDERS_MAX:
            _ORDERS.clear()
        order = _ORDERS[nd] = _Order(nd)
    return order


def _bisection_indices(nd):
    """Yield the interior indices 1 .. nd-1 in OMPL's DiscreteMotionValidator order (a queue of halves)."""
    for level in _Order(nd).chunks():
        yield from level


class DiscreteWalker:
    """Motion tests on the discrete validator's own states, with cached state answers and a budget."""

    def __init__(self, is_valid, interpolate, segment_count, key=None, *, stats=None, budget=None, refine=1,
                 check_motion=None, probe=None):
        self._is_valid = is_valid
        self.interpolate = interpolate
        # probe(a, b, t): the state at t for one validity test only: it may be a reused scratch state
        self._probe = probe if probe is not None else interpolate
        self.segment_count = segment_count
        self.key = key
        self.cache = {}
        self.stats = stats if stats is not None else DropInStats()
        self.budget = budget if budget is not None else Budget()
        self.refine = int(refine)
        self.check_motion = check_motion

    def valid(self, x):
        k = self.key(x) if self.key is not None else None
        if k is not None:
            hit = self.cache.get(k)
            if hit is not None:
                self.stats.cache_hits += 1
                return hit
        self.budget.check(self.stats)
        self.stats.calls += 1
        answer = bool(self._is_valid(x))
        if k is not None:
            self.cache[k] = answer
        return answer

    def motion(self, a, b, *, refine=None):
        """``(free, t)``: whether ``a -> b`` passes (``a`` assumed valid); ``t`` the fraction of the blocked state.

        With ``refine`` k > 1 the motion is tested on ``k * nd`` pieces (and so
        also on the validator's own ``nd`` states when k is an integer).
        """
        stats = self.stats
        stats.motions += 1
        if not self.valid(b):
            stats.blocked += 1
            return False, 1.0
        k = self.refine if refine is None else int(refine)
        nd = int(self.segment_count(a, b)) * k
        order = _order(nd)
        levels = order.levels if order.complete else order.chunks()
        # valid() inlined: this loop is where the Python time per validity call goes
        probe, key, cache, is_valid, budget = self._probe, self.key, self.cache, self._is_valid, self.budget
        limited = budget.enforced and (budget.max_checks is not None or budget.deadline is not None)
        for level in levels:
            for j in level:
                x = probe(a, b, j / nd)
                if key is not None:
                    kx = key(x)
                    answer = cache.get(kx)
                    if answer is None:
                        if limited:
                            budget.check(stats)
                        stats.calls += 1
                        answer = cache[kx] = bool(is_valid(x))
                    else:
                        stats.cache_hits += 1
                else:
                    if limited:
                        budget.check(stats)
                    stats.calls += 1
                    answer = bool(is_valid(x))
                if not answer:
                    stats.blocked += 1
                    return False, j / nd
        if self.check_motion is not None:
            stats.validator_motions += 1
            if not self.check_motion(a, b):
                stats.blocked += 1
                return False, 0.5
        return True, None


def line_distance(g, a, b, distance):
    """The distance from ``g`` to the line through ``a`` and ``b``, from the metric alone (Heron's formula)."""
    ab, ag, bg = distance(a, b), distance(a, g), distance(b, g)
    if ab <= 0.0:
        return ag
    s = 0.5 * (ab + ag + bg)
    return 2.0 * math.sqrt(max(0.0, s * (s - ab) * (s - ag) * (s - bg))) / ab


def standoff_backoff(g, lines, need, margin):
    """The smallest back-off ``m >= margin`` whose line ``lines(m)`` is ``need`` farther from ``g`` than ``lines(0)``.

    ``lines(m)`` gives ``(distance of g to that line)`` or None past the
    last possible back-off; returns ``margin`` when no back-off gets there
    (the blocked state lies near a common end of the lines).
    """
    d0 = lines(0)
    m = max(1, int(margin))
    while True:
        d = lines(m)
        if d is None:
            return int(margin)
        if d - d0 >= need:
            return m
        m += 1


def tally(stats, phase):
    """Charge the validity calls made since the last tally to ``phase`` in ``stats.phase_calls``."""
    spent = stats.calls - sum(stats.phase_calls.values())
    stats.phase_calls[phase] = stats.phase_calls.get(phase, 0) + spent


class Segment:
    """A path segment lying on a tested motion ``x -> y`` (``n`` pieces): from grid index ``i0`` to ``i1``.

    ``x``, ``y`` are the tested motion's end states; the segment's own end
    states are its grid states ``interpolate(x, y, i / n)`` (the objects are
    passed in, never recomputed). A piece of a tested motion cut at its grid
    states is tested by OMPL's validator on (up to rounding) the same states
    the motion's test used: its ``validSegmentCount`` is ``i1 - i0``.
    """

    __slots__ = ("x", "y", "n", "i0", "i1", "origin")

    def __init__(self, x, y, n, i0, i1, origin="shortcut"):
        self.x, self.y, self.n, self.i0, self.i1, self.origin = x, y, n, i0, i1, origin

    @property
    def whole(self):
        return self.i0 == 0 and self.i1 == self.n
