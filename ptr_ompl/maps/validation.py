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

__all__ = ["check_clearance", "number", "is_unicode_text", "point", "obstacle", "extent_text"]


def check_clearance(clearance: object) -> float:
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


def _ring(value, what, where):
    """A list of vertex tuples without the optional closing repeat, with at least 3 distinct vertices."""
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__"):
        raise MapError(f"{where}: {what} {value!r} must be a list of [x, y] vertices")
    coords = [point(v, f"{what} vertex {k}", where) for k, v in enumerate(value)]
    if len(coords) > 1 and coords[0] == coords[-1]:
        coords = coords[:-1]
    if len(set(coords)) < 3:
        raise MapError(f"{where}: {what} has {len(set(coords))} distinct vertices; a polygon needs at least 3")
    return coords


def obstacle(value, index, where, width, height, origin=(0.0, 0.0)):
    """Turn one obstacle into a valid Polygon inside the map, and the record the file format writes for it.

    ``value`` is a shapely Polygon (holes allowed), a vertex list ``[[x, y], ...]``,
    or a mapping ``{"shell": [...], "holes": [[...], ...]}``. The record is the
    vertex list of a polygon without holes, else that mapping.
    """
    what = f"obstacle {index}"
    holes = []
    if isinstance(value, Polygon):
        shell = list(value.exterior.coords)
        holes = [list(ring.coords) for ring in value.interiors]
    elif isinstance(value, shapely.Geometry):
        raise MapError(f"{where}: {what} is a {value.geom_type}; obstacles must be Polygons")
    elif isinstance(value, Mapping):
        keys = set(value)
        if "shell" not in keys or keys - {"shell", "holes"}:
            raise MapError(f"{where}: {what} {sorted(keys)!r} must have a 'shell' and may have 'holes', "
                           "and nothing else")
        shell, holes = value["shell"], value.get("holes", [])
        if not isinstance(holes, (list, tuple)):
            raise MapError(f"{where}: {what} holes {holes!r} must be a list of vertex lists")
    else:
        shell = value
    coords = _ring(shell, what, where)
    hole_coords = [_ring(h, f"{what} hole {k}", where) for k, h in enumerate(holes)]
    # The map is convex, so vertices inside it put the polygon inside it; testing them before
    # GEOS sees the polygon keeps vertices like 1e308 from overflowing its validity test.
    x0, y0 = origin
    if not all(x0 <= x <= x0 + width and y0 <= y <= y0 + height for x, y in coords):
        raise MapError(f"{where}: {what} extends outside the map {extent_text(origin, width, height)}; "
                       "obstacles must lie inside it")
    if Polygon(coords).convex_hull.area <= 0.0:
        raise MapError(f"{where}: {what} has zero area (its vertices are collinear); an obstacle must "
                       "enclose a region")
    polygon = Polygon(coords, hole_coords)
    if not polygon.is_valid:
        raise MapError(
            f"{where}: {what} is not a simple polygon ({shapely.is_valid_reason(polygon)}); "
            "its edges must not cross or touch each other" + (", and its holes must lie inside it" if holes else "")
        )
    if not hole_coords:
        return polygon, [list(v) for v in coords]
    return polygon, {"shell": [list(v) for v in coords], "holes": [[list(v) for v in h] for h in hole_coords]}


def extent_text(origin, width, height):
    """The map's rectangle as messages write it: ``[x0, x0 + width] x [y0, y0 + height]``."""
    x0, y0 = origin
    return f"[{x0:g}, {x0 + width:g}] x [{y0:g}, {y0 + height:g}]"
