"""Checks of the algorithms' numeric options: each returns the value as a float or int, or raises
:class:`~ptr_ompl.errors.ParameterError` naming the option, its value and the rule.

>>> check_fraction(0.25, "fraction")
0.25
>>> check_int(None, "window", 2, allow_none=True) is None
True
>>> check_budgets(100, None)
(100, None)
>>> check_positive(0, "resolution")
Traceback (most recent call last):
...
ptr_ompl.errors.ParameterError: resolution 0.0 must be a finite number > 0
"""

from __future__ import annotations

import math
import numbers

from ..errors import ParameterError

__all__ = ["check_fraction", "check_positive", "check_tolerance", "check_int", "check_budgets"]


def check_fraction(value, what):
    """``value`` as a float strictly between 0 and 1."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0.0 < float(value) < 1.0:
        raise ParameterError(f"{what} {value!r} must be a number strictly between 0 and 1")
    return float(value)


def check_positive(value, what, *, allow_none=False):
    """``value`` as a finite float > 0 (or None when ``allow_none``)."""
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{what} {value!r} must be a positive number" + (" or None" if allow_none else ""))
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ParameterError(f"{what} {value!r} must be a finite number > 0" + (" or None" if allow_none else ""))
    return value


def check_tolerance(value):
    """``value`` as a float in [0, 1): a share of the path length."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0.0 <= float(value) < 1.0:
        raise ParameterError(f"tolerance {value!r} must be a number in [0, 1)")
    return float(value)


def check_int(value, what, minimum, *, allow_none=False):
    """``value`` as an int >= ``minimum`` (or None when ``allow_none``)."""
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ParameterError(f"{what} {value!r} must be an integer >= {minimum}" + (" or None" if allow_none else ""))
    return int(value)



def check_budgets(max_count, max_time, name="max_checks"):
    """``(max_count, max_time)`` checked: an int >= 0 and a number >= 0 (not NaN; inf: unlimited), or None each.

    The budgets of every iterating post-processor (``name``: ``max_checks``,
    motion checks, or ``max_calls``, validity calls; ``max_time``: seconds);
    ``max_time`` comes back as a float.

    >>> check_budgets(None, 0)
    (None, 0.0)
    >>> check_budgets(-1, None)
    Traceback (most recent call last):
    ...
    ptr_ompl.errors.ParameterError: max_checks -1 must be an integer >= 0 or None
    >>> check_budgets(2.5, None, "max_calls")
    Traceback (most recent call last):
    ...
    ptr_ompl.errors.ParameterError: max_calls 2.5 must be an integer >= 0 or None
    >>> check_budgets(None, float("nan"))
    Traceback (most recent call last):
    ...
    ptr_ompl.errors.ParameterError: max_time nan must be a number of seconds >= 0 (not NaN) or None
    """
    max_count = check_int(max_count, name, 0, allow_none=True)
    if max_time is not None:
        if isinstance(max_time, bool) or not isinstance(max_time, numbers.Real) or not float(max_time) >= 0.0:
            raise ParameterError(f"max_time {max_time!r} must be a number of seconds >= 0 (not NaN) or None")
        max_time = float(max_time)
    return max_count, max_time
