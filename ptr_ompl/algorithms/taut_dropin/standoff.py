"""The standoff, TautDropIn's safety rule: how far a motion limited by a blocked one backs off.

The checker's samples can miss the corner of an obstacle that a tight motion
clips between two of them (the 10x finer re-check finds it). So a motion
limited by a blocked one (a jump short of a blocked probe, a cut short of a
blocked cut, a merge whose outer probe is blocked) backs off, at least
``margin`` grid pieces, until its line lies ``standoff`` validator steps
farther from the blocked state than the tight line did
(:func:`standoff_backoff`). The distances come from the metric alone
(:func:`line_distance`, Heron's formula), so the rule needs a metric space;
elsewhere the standoff is 0 and the back-off is the margin alone.
"""

from __future__ import annotations

import math

__all__ = ["line_distance", "standoff_backoff"]


def line_distance(g, a, b, distance):
    """The distance from ``g`` to the line through ``a`` and ``b``, from the metric alone (Heron's formula).

    >>> line_distance((0.0, 1.0), (0.0, 0.0), (2.0, 0.0), math.dist)
    1.0
    """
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
