"""Checks of the values a map is built from: numbers, points, obstacle polygons, clearances.

Each returns the value in the form the map keeps (floats, tuples, a valid shapely
Polygon) or raises :class:`~ptr_ompl.errors.MapError` (or ``ParameterError`` for a
clearance) naming ``where`` (the file or map), the value and the rule.

>>> point([1, 2.5], "start", "m.json")
(1.0, 2.5)
>>> point([1], "start", "m.json")
Traceback (most recent call last):
...
ptr_ompl.errors.MapError: m.json: start [1] must be a pair of numbers [x, y]
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

import shapely
from shapely.geometry import Polygon

from ..errors import MapError, ParameterError

__all__ = ["check_clearance", "number", "is_unicode_text", "point", "obstacle"]


def check_clearance(clearance):
    """Return ``clearance`` as a float, or raise if it is not a finite number >= 0."""
    if isinstance(clearance, bool) or not isinstance(clearance, numbers.Real):
        raise ParameterError(f"clearance {clearance!r} must be a real number >= 0")
    value = float(clearance)
    if not math.isfinite(value) or value < 0.0:
        raise ParameterError(f"clearance {clearance!r} must be a finite number >= 0")
    return value


def number(value, what, where):
    """``value`` as a finite float, or a MapError naming ``what`` and ``where``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise MapError(f"{where}: {what} {value!r} must be a number")
    try:
        value = float(value)
    except OverflowError:  # an integer beyond the float range (JSON allows 1 followed by 400 zeros)
        raise MapError(f"{where}: {what} is too large for a float; it must be finite") from None
    if not math.isfinite(value):
        raise MapError(f"{where}: {what} {value!r} must be finite")
    return value


def is_unicode_text(text):
    """True when ``text`` can be written as UTF-8 (JSON's lone-surrogate escapes cannot)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def point(value, what, where):
    """``value`` as an ``(x, y)`` tuple of finite floats, or a MapError naming ``what`` and ``where``."""
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__") or len(value) != 2:
        raise MapError(f"{where}: {what} {value!r} must be a pair of numbers [x, y]")
    return (number(value[0], f"{what} x", where), number(value[1], f"{what} y", where))


def obstacle(value, index, where, width, height):
    """Turn one obstacle (a shapely Polygon or a vertex list) into a valid Polygon inside the map."""
    what = f"obstacle {index}"
    if isinstance(value, Polygon):
        if len(value.interiors):
            raise MapError(
                f"{where}: {what} has {len(value.interiors)} hole(s); obstacles must be "
                "simple polygons without holes (split it into several obstacles)"
            )
        coords = list(value.exterior.coords)[:-1]
    elif isinstance(value, shapely.Geometry):
        raise MapError(f"{where}: {what} is a {value.geom_type}; obstacles must be Polygons")
    else:
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
            raise MapError(f"{where}: {what} {value!r} must be a list of [x, y] vertices")
        coords = [point(v, f"{what} vertex {k}", where) for k, v in enumerate(value)]
        if len(coords) > 1 and coords[0] == coords[-1]:
            coords = coords[:-1]
    coords = [point(v, f"{what} vertex {k}", where) for k, v in enumerate(coords)]
    if len(set(coords)) < 3:
        raise MapError(f"{where}: {what} has {len(set(coords))} distinct vertices; a polygon needs at least 3")
    # The map is convex, so vertices inside it put the polygon inside it; testing them before
    # GEOS sees the polygon keeps vertices like 1e308 from overflowing its validity test.
    if not all(0.0 <= x <= width and 0.0 <= y <= height for x, y in coords):
        raise MapError(f"{where}: {what} extends outside the map [0, {width:g}] x [0, {height:g}]; "
                       "obstacles must lie inside it")
    polygon = Polygon(coords)
    if polygon.convex_hull.area <= 0.0:
        raise MapError(f"{where}: {what} has zero area (its vertices are collinear); an obstacle must "
                       "enclose a region")
    if not polygon.is_valid:
        raise MapError(
            f"{where}: {what} is not a simple polygon ({shapely.is_valid_reason(polygon)}); "
            "its edges must not cross or touch each other"
        )
    return polygon, coords

