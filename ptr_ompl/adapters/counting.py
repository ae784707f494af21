"""The one counting validity checker: a state test that counts its calls and the seconds spent inside it.

OMPL's own counters are out of Python's reach (``OMPL-NOTES.md``), so whoever
wants to know what a post-processor cost a checker wraps the test in a
:class:`CountingValidityChecker`: the bench does for every trial, the studies
and examples may.

>>> from ompl import base as ob
>>> si = ob.SpaceInformation(ob.RealVectorStateSpace(2))
>>> checker = CountingValidityChecker(si, lambda state: state[0] < 1.0)
>>> state = si.allocState(); state[0], state[1] = 0.5, 0.0
>>> checker.isValid(state), checker.calls, checker.seconds >= 0.0
(True, 1, True)
>>> checker.reset(); checker.calls
0
"""

from __future__ import annotations

import time
from collections.abc import Callable

from ompl import base as ob

__all__ = ["CountingValidityChecker"]


class CountingValidityChecker(ob.StateValidityChecker):
    """``test(state)`` as an OMPL ``StateValidityChecker``, counting ``calls`` and ``seconds`` inside the test.

    It only counts: it answers what ``test`` answers. ``test`` may be any
    callable, or another checker's ``isValid``.
    """

    def __init__(self, si: ob.SpaceInformation, test: Callable[[ob.State], bool]) -> None:
        super().__init__(si)
        self.test = test
        self.calls = 0
        self.seconds = 0.0

    def isValid(self, state: ob.State, clock: Callable[[], float] = time.perf_counter) -> bool:
        self.calls += 1
        start = clock()
        valid = self.test(state)
        self.seconds += clock() - start
        return valid

    def reset(self) -> None:
        """Set ``calls`` and ``seconds`` back to 0."""
        self.calls, self.seconds = 0, 0.0
