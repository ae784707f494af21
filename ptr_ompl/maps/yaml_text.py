"""Reading a YAML document someone else wrote: the safe loader, bounded errors, abridged values.

One home for what every YAML reader of the project needs: the ROS
``map_server`` YAML of :mod:`.images` and the MoveIt planning scenes and
requests of :mod:`ptr_ompl.robots.moveit_yaml`.

* :func:`yaml_loader`: PyYAML's ``SafeLoader`` (no Python objects built),
  reading ``5e-2`` and ``1e-05`` as floats as YAML 1.2 and yaml-cpp (ROS,
  MoveIt) read them;
* :func:`parse_yaml`: one document parsed, every PyYAML failure (syntax, a
  nesting deeper than Python's stack, an integer beyond Python's digit limit)
  turned into the caller's own error, naming the source;
* :func:`show`: ``repr`` abridged, for messages (a YAML alias, "billion
  laughs", can make a tiny file hold a list of 9**9 shared items, whose full
  ``repr`` would take minutes and gigabytes);
* :func:`real`: a finite float from a YAML number, or the caller's error.
"""

from __future__ import annotations

import math
import numbers
import re
import reprlib
from typing import Any

__all__ = ["yaml_loader", "parse_yaml", "show", "real"]

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict, _REPR.maxstring, _REPR.maxother = 2, 4, 4, 4, 60, 60
_REPR.maxlong = 40
_LOADERS: dict[bool, Any] = {}


def show(value: object) -> str:
    """``repr(value)``, abridged (nested, long or huge values are cut with ``...``)."""
    try:
        return _REPR.repr(value)
    except ValueError:                       # an int beyond Python's digit limit for str()
        return f"<{type(value).__name__} too large to show>"


def real(value: object, what: str, where: object, error: type[Exception]) -> float:
    """``value`` as a finite float; ``error("{where}: {what} ... must be ...")`` for a bool, a non-number, inf or NaN."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise error(f"{where}: {what} {show(value)} must be a number")
    try:
        number = float(value)
    except OverflowError:
        raise error(f"{where}: {what} is too large for a float") from None
    if not math.isfinite(number):
        raise error(f"{where}: {what} {number!r} must be finite")
    return number


def yaml_loader(fast: bool = False) -> Any:
    """PyYAML's SafeLoader, reading ``5e-2`` and ``1e-05`` as floats as yaml-cpp does.

    PyYAML follows YAML 1.1, where a float needs a dot: ``1e-05`` (how Python
    writes 0.00001) would be the string ``'1e-05'`` and a valid file refused.
    ``fast``: libyaml's parser where PyYAML was built with it (``CSafeLoader``,
    6x faster on MotionBenchMaker's files, the same values; it refuses nesting
    deeper than 1000 levels itself), else the pure-Python one.
    """
    import yaml

    fast = bool(fast and getattr(yaml, "__with_libyaml__", False))
    if fast not in _LOADERS:
        class Loader(yaml.CSafeLoader if fast else yaml.SafeLoader):  # type: ignore[misc]
            pass

        Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$"),
                                     list("-+0123456789"))
        _LOADERS[fast] = Loader
    return _LOADERS[fast]


def parse_yaml(text: str, where: object, error: type[Exception], *, kind: str, fast: bool = False) -> Any:
    """The one YAML document in ``text``; ``error`` naming ``where`` when PyYAML cannot read it.

    ``kind`` names the file in two messages: "nested too deeply to be a {kind} file" and
    "not a valid {kind} YAML" (an integer of more digits than Python converts). ``fast``: see
    :func:`yaml_loader`.
    """
    import yaml

    try:
        return yaml.load(text, Loader=yaml_loader(fast))
    except yaml.YAMLError as exc:
        raise error(f"{where}: not valid YAML ({str(exc).splitlines()[0]})") from None
    except RecursionError:
        raise error(f"{where}: nested too deeply to be a {kind} file") from None
    except ValueError as exc:                # PyYAML's int() beyond Python's digit limit
        raise error(f"{where}: not a valid {kind} YAML ({exc})") from None
