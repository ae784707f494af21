"""Checks of the algorithms' numeric options: each returns the value as a float or int, or raises
:class:`~ptr_ompl.errors.ParameterError` naming the option, its value and the rule.

>>> check_fraction(0.25, "fraction")
0.25
>>> check_int(None, "window", 2, allow_none=True) is None
True
>>> check_positive(0, "resolution")
Traceback (most recent call last):
...
ptr_ompl.errors.ParameterError: resolution 0.0 must be a finite number > 0
"""

from __future__ import annotations

import math
import numbers

from ..errors import ParameterError

__all__ = ["check_fraction", "check_positive", "check_tolerance", "check_int"]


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

