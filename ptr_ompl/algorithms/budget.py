"""The one budget of ptr_ompl: at most so many checks of one declared unit, and so many seconds.

A post-processor states the unit it counts (:data:`UNITS`): ``max_checks``,
motion checks (segment tests), for the methods that test motions; or
``max_calls``, validity calls, for TautDropIn, which calls ``si.isValid``
itself. One :class:`Budget` is made per call and handed to the algorithm.

The algorithms ask before every test (a batch asks for all its tests at once)
with :meth:`Budget.grant`, which grants as many as are left. A test it
refuses is answered "blocked" without being run: every algorithm here changes
the path only where a test said "free", so a refused test changes nothing and
the path stays valid, no longer than before, with its end points kept. Once a
test was refused the algorithms stop at the end of the step they are in. So
the checks run never exceed the budget (no overshoot), and the same path with
the same budget always gives the same result. Checks that must run whatever
the budget (an input's validation) are counted with :meth:`Budget.charge`.
``max_time`` is read on a monotonic clock before each test (or batch).

>>> budget = Budget(3)
>>> budget.grant(2), budget.grant(2), budget.grant(1), budget.stopped
(2, 1, 0, 'max_checks')
>>> Budget(max_time=0.0).grant(1)
0
>>> Budget().grant(10**6)
1000000
>>> calls = Budget(2, unit="max_calls")
>>> calls.charge(2); calls.grant(1), calls.stopped
(0, 'max_calls')
"""

from __future__ import annotations

from collections.abc import Callable

import time

from ..errors import ParameterError
from .options import check_budgets

__all__ = ["Budget", "Exhausted", "UNITS"]

UNITS = {
    "max_checks": "motion checks (segment tests: si.checkMotion calls, exact segment tests)",
    "max_calls": "validity calls (si.isValid calls made by the post-processor itself)",
}


class Exhausted(Exception):
    """Raised by :meth:`Budget.spend` inside a search when the budget is used up (``args[0]``: which)."""


class Budget:
    """``max_count`` checks of ``unit`` and ``max_time`` seconds (None: unlimited); ``stopped`` says which ran out.

    ``used`` counts the checks granted or charged; ``stopped`` is ``""``
    until a check is refused, then ``unit`` or ``"max_time"``. A run that
    spends exactly ``max_count`` checks and needs no more is not stopped.
    """

    __slots__ = ("max_count", "max_time", "unit", "used", "stopped", "_clock", "_deadline")

    def __init__(self, max_count: int | None = None, max_time: float | None = None, *, unit: str = "max_checks",
                 clock: Callable[[], float] = time.perf_counter) -> None:
        if unit not in UNITS:
            raise ParameterError(f"budget unit {unit!r} is not one of {', '.join(UNITS)}")
        self.max_count, self.max_time = check_budgets(max_count, max_time, unit)
        self.unit = unit
        self._clock = clock
        self._deadline = None if self.max_time is None else clock() + self.max_time
        self.used = 0
        self.stopped = ""

    @property
    def unlimited(self) -> bool:
        """True when neither limit is set (every check is granted)."""
        return self.max_count is None and self.max_time is None

    def grant(self, count: int) -> int:
        """How many of ``count`` checks may run now (from 0 to ``count``); they are counted as used."""
        if self.stopped:
            return 0
        if self._deadline is not None and self._clock() >= self._deadline:
            self.stopped = "max_time"
            return 0
        allowed = count if self.max_count is None else max(0, min(count, self.max_count - self.used))
        if allowed < count:
            self.stopped = self.unit
        self.used += allowed
        return allowed

    def charge(self, count: int = 1) -> None:
        """Count ``count`` checks that run whatever the budget says (an input's validation)."""
        self.used += count

    def spend(self) -> None:
        """Grant one check or raise :class:`Exhausted` (for a search that unwinds when the budget ends)."""
        if not self.grant(1):
            raise Exhausted(self.stopped)
