"""The walk: OMPL's ``DiscreteMotionValidator``'s states, in its bisection order, cached.

:class:`DiscreteWalker` tests a motion ``a -> b`` as OMPL's
``DiscreteMotionValidator`` does (``b`` first, then the ``nd - 1`` interior
states ``interpolate(a, b, j / nd)`` in bisection order, stopping at the
first invalid one), on the very same states, so a motion it accepts is one
``si.checkMotion`` accepts. Every answer is cached by the state's ``key``. A
blocked motion usually costs a few calls; a free one costs ``nd``.

It spends a :class:`~ptr_ompl.algorithms.budget.Budget` of validity calls
(unit ``max_calls``): under the budget a call is granted first
(:class:`~ptr_ompl.algorithms.budget.Exhausted` unwinds the search when it is
refused); the calls that run whatever the budget (the input's states, the
final gate) are charged. It counts into a
:class:`~ptr_ompl.algorithms.stats.Stats`: ``checks`` (motion tests),
``validity_calls``, and in its :class:`~ptr_ompl.algorithms.stats.DropInCounts`
``blocked``, ``cache_hits`` and ``validator_motions``. Nothing here knows about OMPL.
"""

from __future__ import annotations

from ..budget import Budget
from ..stats import DropInCounts, Stats

__all__ = ["DiscreteWalker", "bisection_order"]


def bisection_order(nd):
    """The interior indices 1 .. nd-1 in OMPL's DiscreteMotionValidator order (a queue of halves).

    >>> bisection_order(8)
    [4, 2, 6, 1, 3, 5, 7]
    """
    return [j for level in _Order(nd).chunks() for j in level]


class _Order:
    """OMPL's order for one ``nd`` as its levels (the queue of halves runs level by level: all the middles
    of one depth, in order, before the next), each level a list, built when a walk first needs it (a
    blocked motion needs the first few) and kept: iterate :meth:`chunks` for the lists in order."""

    __slots__ = ("levels", "fractions", "nd", "_lo", "_hi")

    def __init__(self, nd):
        self.levels = []
        self.fractions = []      # the levels' j / nd, as the walk computes them
        self.nd = nd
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
        nd = self.nd
        self.fractions.append([j / nd for j in mids])
        self._lo, self._hi = nlo, nhi

    def chunks(self, fractions=False):
        """The levels' lists (``fractions``: their ``j / nd``) in order, building the missing ones as they are reached."""
        lists = self.fractions if fractions else self.levels
        i = 0
        while True:
            if i < len(lists):
                yield lists[i]
                i += 1
            elif self._lo:
                self._grow()
            else:
                return


_ORDERS: dict[int, _Order] = {}   # nd -> _Order, shared by every walk: the segment counts of one space recur
_ORDERS_MAX = 1 << 15    # nd values kept at most (about 64 MB at the worst: indices and fractions; a bounded
                         # space's counts are fewer)


def _order(nd):
    order = _ORDERS.get(nd)
    if order is None:
        if len(_ORDERS) >= _ORDERS_MAX:
            _ORDERS.clear()
        order = _ORDERS[nd] = _Order(nd)
    return order


class DiscreteWalker:
    """Motion tests on the discrete validator's own states, with cached state answers, under a budget.

    ``is_valid(x)`` is the user's checker, ``interpolate(a, b, t)`` a new
    state, ``segment_count(a, b)`` the validator's ``nd``, ``key(x)`` a
    hashable key of a state (None: no cache); ``check_motion(a, b)``, when
    given, must also accept every motion (a motion validator of the user's);
    ``probe(a, b, t)`` gives a state for one validity test only (it may be a
    reused scratch state; default ``interpolate``). ``key=tuple`` says the states
    are tuples of values already: each is its own key. ``linear=True`` promises
    that ``interpolate(a, b, t)`` is ``a[k] + (b[k] - a[k]) * t`` for every value
    (tuples of floats in R^n, as OMPL's ``RealVectorStateSpace`` computes it): with
    ``key=tuple`` the walk then makes the probes of a 2-value motion itself, the
    same floats without a call per probe. ``under_budget`` (True) says whether
    calls now are granted by ``budget`` or only charged to it.
    """

    def __init__(self, is_valid, interpolate, segment_count, key=None, *, stats=None, budget=None,
                 check_motion=None, probe=None, linear=False):
        self._is_valid = is_valid
        self.linear = bool(linear)
        self.interpolate = interpolate
        self._probe = probe if probe is not None else interpolate
        self.segment_count = segment_count
        self.key = key
        self.cache = {}
        self.stats = stats if stats is not None else Stats()
        if self.stats.extras is None:
            self.stats.extras = DropInCounts()
        self.counts = self.stats.extras
        self.budget = budget if budget is not None else Budget(unit="max_calls")
        self.under_budget = True
        self.check_motion = check_motion

    def _spend(self):
        """The budget's ``spend`` when a call must be granted now, else None (the calls are charged)."""
        return self.budget.spend if self.under_budget and not self.budget.unlimited else None

    def valid(self, x):
        """Whether the state ``x`` is valid (one validity call, or a cache hit)."""
        key = self.key
        k = None if key is None else x if key is tuple else key(x)
        if k is not None:
            hit = self.cache.get(k)
            if hit is not None:
                self.counts.cache_hits += 1
                return hit
        spend = self._spend()
        if spend is not None:
            spend()
        else:
            self.budget.charge(1)
        self.stats.validity_calls += 1
        answer = bool(self._is_valid(x))
        if k is not None:
            self.cache[k] = answer
        return answer

    def motion(self, a, b, *, refine=1):
        """``(free, t)``: whether ``a -> b`` passes (``a`` assumed valid); ``t`` the fraction of the blocked state.

        With ``refine`` k > 1 the motion is tested on ``k * nd`` pieces (and so
        also on the validator's own ``nd`` states).
        """
        self.stats.checks += 1
        counts = self.counts
        if not self.valid(b):
            counts.blocked += 1
            return False, 1.0
        nd = int(self.segment_count(a, b))
        if refine != 1:
            nd *= int(refine)
        order = _ORDERS.get(nd) or _order(nd)
        levels = order.fractions if order.complete else order.chunks(fractions=True)
        # valid() inlined, its counts kept in locals: this loop is where the Python time per validity call goes
        key, cache, is_valid, budget = self.key, self.cache, self._is_valid, self.budget
        own = key is tuple                   # tuples of values are their own keys
        spend = budget.spend if self.under_budget and not budget.unlimited else None
        calls = hits = 0
        try:
            probe = self._probe
            line = own and self.linear and len(a) == 2
            # a 2-value line's probes made here, interpolate(a, b, t)'s own operations: no call per probe
            a0, a1 = a if line else (0.0, 0.0)
            d0, d1 = (b[0] - a0, b[1] - a1) if line else (0.0, 0.0)
            for ts in levels:
                for t in ts:
                    x = (a0 + d0 * t, a1 + d1 * t) if line else probe(a, b, t)
                    if key is not None:
                        kx = x if own else key(x)
                        answer = cache.get(kx)
                        if answer is None:
                            if spend is not None:
                                spend()
                            calls += 1
                            answer = cache[kx] = bool(is_valid(x))
                        else:
                            hits += 1
                    else:
                        if spend is not None:
                            spend()
                        calls += 1
                        answer = bool(is_valid(x))
                    if not answer:
                        counts.blocked += 1
                        return False, t
        finally:
            self.stats.validity_calls += calls
            counts.cache_hits += hits
            if spend is None and calls:
                budget.charge(calls)
        if self.check_motion is not None:
            counts.validator_motions += 1
            if not self.check_motion(a, b):
                counts.blocked += 1
                return False, 0.5
        return True, None
