"""Budgets of the iterating algorithms: at most ``max_checks`` segment tests and ``max_time`` seconds.

A :class:`CheckBudget` is asked before every segment test (a batch asks for
all its tests at once) and grants as many as are left. A test it refuses is
answered "blocked" without being run: every algorithm here changes the path
only where a test said "free", so a refused test changes nothing and the path
stays valid, no longer than before, with its end points kept. Once a test
was refused the algorithms stop at the end of the step they are in. So the
segment tests run never exceed ``max_checks`` (no overshoot), and the same
path with the same ``max_checks`` always gives the same result.
``max_time`` is read on a monotonic clock before each test (or batch).

>>> budget = CheckBudget(max_checks=3)
>>> budget.grant(2), budget.grant(2), budget.grant(1), budget.stopped
(2, 1, 0, 'max_checks')
>>> CheckBudget(max_time=0.0).grant(1)
0
>>> CheckBudget().grant(10**6)
1000000
"""

from __future__ import annotations

import time

from .options import check_budgets

__all__ = ["CheckBudget"]


class CheckBudget:
    """``max_checks`` segment tests and ``max_time`` seconds (None: unlimited); ``stopped`` says which ran out.

    ``used`` counts the tests granted; ``stopped`` is ``""`` until a test is
    refused, then ``"max_checks"`` or ``"max_time"``. A run that spends
    exactly ``max_checks`` tests and needs no more is not stopped.
    """

    def __init__(self, max_checks=None, max_time=None, *, clock=time.monotonic):
        self.max_checks, self.max_time = check_budgets(max_checks, max_time)
        self._clock = clock
        self._deadline = None if self.max_time is None else clock() + self.max_time
        self.used = 0
        self.stopped = ""

    @property
    def unlimited(self):
        """True when neither budget is set (every test is granted)."""
        return self.max_checks is None and self.max_time is None

    def grant(self, count):
        """How many of ``count`` tests may run now (from 0 to ``count``); they are counted as used."""
        if self.stopped:
            return 0
        if self._deadline is not None and self._clock() >= self._deadline:
            self.stopped = "max_time"
            return 0
        allowed = count if self.max_checks is None else min(count, self.max_checks - self.used)
        if allowed < count:
            self.stopped = "max_checks"
        self.used += allowed
        return allowed
