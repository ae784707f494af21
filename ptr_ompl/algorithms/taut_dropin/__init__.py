"""TautDropIn's algorithm: cheap in validity-checker calls, safe at the checker's resolution. No OMPL here.

A motion ``a -> b`` is tested as OMPL's ``DiscreteMotionValidator`` tests it
(``b`` first, then the ``nd - 1`` interior states ``interpolate(a, b, j / nd)``
in bisection order, stopping at the first invalid one), on the very same
states, so a motion accepted here is one ``si.checkMotion`` accepts. A
blocked motion usually costs a few calls; a free one costs ``nd``: the
algorithm is shaped around that. Read in this order:

* :mod:`.shortcutter`: :func:`taut_dropin` and the :class:`Shortcutter`, whose
  methods are the steps in order: 1 input states, 2 greedy galloping jumps,
  3 corner cuts, 4 long shortcuts, 5 final gate;
* :mod:`.schedule`: the steps' numbers, a frozen :class:`Schedule`, with
  :data:`METRIC` and :data:`NONMETRIC` (a space without a metric: Dubins);
* :mod:`.path`: the path's own data structure, :class:`~.path.Segment` (a
  segment on a tested motion, between two of its grid states) in a
  :class:`~.path.SegmentPath`;
* :mod:`.walk`: :class:`~.walk.DiscreteWalker`, the validator's walk, cached,
  under the budget;
* :mod:`.standoff`: the safety rule's geometry (how far a motion limited by
  a blocked one backs off).
"""

from .schedule import METRIC, NONMETRIC, Schedule
from .shortcutter import Shortcutter, taut_dropin

__all__ = ["taut_dropin", "Schedule", "METRIC", "NONMETRIC", "Shortcutter"]
