"""Polygon worlds: a rectangle with polygonal obstacles, a start and a goal.

Geometry semantics (the same in every module of ptr_ompl):

* The map is the rectangle ``[x0, x0 + width] x [y0, y0 + height]`` with
  ``origin = (x0, y0)``, default ``(0, 0)`` (x to the right, y up). Leaving it
  is a collision.
* Collision means overlap with the *interior* of the obstacle region (the
  union of the obstacles and everything outside the map). The free space is
  the closure of what is left: a point on an obstacle's boundary is free, and
  a segment may touch a corner or slide along an edge, so shortest paths touch
  obstacle corners. Where no free space is adjacent there is no zero-width
  gap: an edge shared by two abutting obstacles, or an obstacle edge lying on
  the map's border, is inside the obstacle region. Two obstacles that meet at
  a single corner leave that point free, unless it is one of the map's
  ``pinches``: a pinch point is blocked, and no free point or segment touches
  it (image maps list every corner where occupied pixels touch diagonally).
* Obstacles may overlap or touch each other.
* With a clearance ``epsilon > 0`` a point or segment is free when it lies in
  the map and its distance to every obstacle is ``>= epsilon``.

The free region (the closed rectangle minus the obstacles' open interiors) is
built once with shapely and prepared, so that every point and segment test is
one exact GEOS predicate with no sampling resolution.
"""

from __future__ import annotations

import copy
import math
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely import lib

from ..errors import MapError, ParameterError
from .map_file import FORMAT_NAME, FORMAT_VERSION, check_map_fields, format_map_json, read_map_json
from .validation import check_clearance, extent_text, is_unicode_text, number, obstacle
from .validation import point as as_point

if TYPE_CHECKING:      # for the annotation of simple_setup only: the maps never import OMPL at run time
    from ompl import geometric as og

__all__ = [
    "DEFAULT_STEP",
    "MIN_MAP_SIZE",
    "MAX_MAP_SIZE",
    "PolygonMap",
]

DEFAULT_STEP = 30.0
# Measured limits: GEOS predicates overflow on maps near 1e150 wide and OMPL's
# SpaceInformation.setup() refuses spaces below ~1e-13; these leave wide margins.
MIN_MAP_SIZE = 1e-6
MAX_MAP_SIZE = 1e9

_UNITS = re.compile(r"[A-Za-z]{1,16}")
_NAN_ALLOW = np.intc(0)  # shapely.lib's code for HandleNaN.allow


def _record(polygon):
    """The file format's record of one obstacle: its vertex list, or shell and holes."""
    shell = [list(v) for v in shapely.get_coordinates(polygon.exterior)[:-1].tolist()]
    if not len(polygon.interiors):
        return shell
    return {"shell": shell, "holes": [[list(v) for v in shapely.get_coordinates(r)[:-1].tolist()]
                                      for r in polygon.interiors]}


class PolygonMap:
    """A 2-D polygon world with a start and a goal, checked exactly.

    Parameters
    ----------
    width, height : float
        Size of the map; it spans ``[0, width] x [0, height]``.
    obstacles : sequence
        Obstacles as shapely ``Polygon`` objects (holes allowed), vertex lists
        ``[[x, y], ...]`` or mappings ``{"shell": [...], "holes": [[...], ...]}``.
        They may overlap; each must be a valid polygon that lies inside the map.
    start, goal : (float, float)
        The planning query; both must be free and distinct.
    step : float, keyword-only
        The planner's step length (RRT range) this map was designed for.
    name : str or None, keyword-only
        A short name used in messages and tables.
    description : str, keyword-only
        Free text kept with the map.
    origin : (float, float), keyword-only
        The map's lower-left corner (default ``(0, 0)``): it spans
        ``[x0, x0 + width] x [y0, y0 + height]`` (ROS maps have a non-zero one).
    pinches : sequence of (x, y), keyword-only
        Blocked points: a point or segment touching one is never free (with
        any clearance). Raster maps put one where two occupied pixels touch
        only at a corner (see :mod:`ptr_ompl.maps.raster`); empty by default.
    units : str, keyword-only
        The name of the map's length unit (default ``"px"``; ROS YAML maps are
        in ``"m"``). Only tables and figures use it; nothing is rescaled.

    Examples
    --------
    >>> world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], (10, 10), (90, 10))
    >>> world.is_free((50, 50))
    False
    >>> world.is_free((40, 50))          # on the boundary: free
    True
    >>> world.segment_free((10, 10), (90, 10))
    False
    >>> world.segment_free((10, 90), (90, 90))
    True
    >>> world.segment_free((40, 80), (60, 80))   # along an edge: free
    True
    >>> world.segment_free((10, 90), (90, 90), clearance=15.0)
    False
    """

    #: The pixel grid an image map was made from (:class:`ptr_ompl.maps.raster.RasterGrid`), None for
    #: other maps: what a pixel-lookup checker needs. Not written to map files.
    raster = None

    def __init__(self, width: float, height: float, obstacles: Iterable[Any], start: Sequence[float],
                 goal: Sequence[float], *, step: float = DEFAULT_STEP, name: str | None = None,
                 description: str = "", source: str | os.PathLike[str] | None = None,
                 origin: Sequence[float] = (0.0, 0.0), pinches: Iterable[Sequence[float]] = (),
                 units: str = "px") -> None:
        where = self._init_header(width, height, step, name, description, source, origin, units)
        if isinstance(obstacles, (str, bytes, shapely.Geometry)) or not hasattr(obstacles, "__iter__"):
            raise MapError(f"{where}: obstacles {obstacles!r} must be a list of polygons")
        polygons, records = [], []
        for index, value in enumerate(obstacles):
            polygon, record = obstacle(value, index, where, self.width, self.height, self.origin)
            polygons.append(polygon)
            records.append(record)
        union = shapely.union_all(polygons) if polygons else shapely.Polygon()
        self._init_geometry(polygons, records, union, pinches, where)
        self._init_query(start, goal, where)

    @classmethod
    def from_obstacle_region(cls, width: float, height: float, region: shapely.Polygon | shapely.MultiPolygon,
                             start: Sequence[float], goal: Sequence[float], *, step: float = DEFAULT_STEP,
                             name: str | None = None, description: str = "",
                             source: str | os.PathLike[str] | None = None, origin: Sequence[float] = (0.0, 0.0),
                             pinches: Iterable[Sequence[float]] = (), units: str = "px") -> PolygonMap:
        """A map whose obstacle region is one valid shapely (Multi)Polygon, holes allowed.

        The fast path for raster maps (:mod:`ptr_ompl.maps.images`): the
        region is used as the union of the obstacles without splitting or
        re-unioning it; its polygons (with their holes) are :attr:`obstacles`.
        """
        self = cls.__new__(cls)
        where = self._init_header(width, height, step, name, description, source, origin, units)
        if not isinstance(region, (shapely.Polygon, shapely.MultiPolygon)):
            raise MapError(f"{where}: the obstacle region must be a Polygon or MultiPolygon")
        if not region.is_empty:
            x0, y0 = self.origin
            xmin, ymin, xmax, ymax = region.bounds
            if not (x0 <= xmin and y0 <= ymin and xmax <= x0 + self.width and ymax <= y0 + self.height):
                raise MapError(f"{where}: the obstacle region extends outside the map "
                               f"{extent_text(self.origin, self.width, self.height)}")
            if not region.is_valid:
                raise MapError(f"{where}: the obstacle region is not valid ({shapely.is_valid_reason(region)})")
        polygons = list(shapely.get_parts(region)) if not region.is_empty else []
        self._init_geometry(polygons, [_record(p) for p in polygons], region, pinches, where)
        self._init_query(start, goal, where)
        return self

    def _init_header(self, width, height, step, name, description, source, origin, units):
        where = str(source) if source is not None else (name or "map")
        self.width = number(width, "width", where)
        self.height = number(height, "height", where)
        if self.width <= 0 or self.height <= 0:
            raise MapError(f"{where}: size {self.width} x {self.height} must be positive")
        if not all(MIN_MAP_SIZE <= v <= MAX_MAP_SIZE for v in (self.width, self.height)):
            raise MapError(f"{where}: size {self.width:g} x {self.height:g} must lie in [{MIN_MAP_SIZE:g}, "
                           f"{MAX_MAP_SIZE:g}]; outside it GEOS overflows or OMPL refuses the space (rescale the map)")
        self.step = number(step, "step", where)
        if self.step <= 0:
            raise MapError(f"{where}: step {self.step} must be positive")
        if name is not None and not isinstance(name, str):
            raise MapError(f"{where}: name {name!r} must be a string")
        if not isinstance(description, str):
            raise MapError(f"{where}: description {description!r} must be a string")
        for label, text in (("name", name), ("description", description)):
            # JSON's \ud800 escapes give str values that cannot be printed or written back as UTF-8
            if text is not None and not is_unicode_text(text):
                raise MapError(f"{where}: {label} {text!r} holds a lone surrogate; it must be valid Unicode text")
        self.name = name
        self.description = description
        self.source = source
        self.origin = as_point(origin, "origin", where)
        if not all(abs(v) <= MAX_MAP_SIZE for v in self.origin):
            raise MapError(f"{where}: origin {self.origin} must lie within {MAX_MAP_SIZE:g} of (0, 0)")
        if not (isinstance(units, str) and _UNITS.fullmatch(units)):
            raise MapError(f"{where}: units {units!r} must be a unit name of 1 to 16 ASCII letters, such as 'px' or 'm'")
        self.units = units
        return where

    def _init_geometry(self, polygons, records, union, pinches, where):
        self.obstacles = tuple(polygons)
        self._records = records
        box = shapely.box(*self.bounds)
        self._union = union
        self._free = box.difference(self._union) if polygons else box
        self._boundary = self._union.boundary
        for geometry in (self._union, self._free, self._boundary):
            shapely.prepare(geometry)
        # Pinch points (blocked points; raster maps): None when there are none, so other maps pay nothing.
        if isinstance(pinches, (str, bytes)) or not hasattr(pinches, "__iter__"):
            raise MapError(f"{where}: pinches {pinches!r} must be a list of [x, y] points")
        pinch_xy = [as_point(p, f"pinch {k}", where) for k, p in enumerate(pinches)]
        self.pinches = tuple(pinch_xy)
        self._pinches = None
        if pinch_xy:
            self._pinches = shapely.multipoints(np.array(pinch_xy, dtype=float))
            shapely.prepare(self._pinches)

    def with_query(self, *, start: Sequence[float] | None = None, goal: Sequence[float] | None = None,
                   step: float | None = None) -> PolygonMap:
        """A copy of the map with another start, goal or step (None keeps the map's own), checked as usual.

        >>> world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], (10, 10), (90, 10))
        >>> world.with_query(goal=(90, 90), step=5).goal
        (90.0, 90.0)
        """
        other = copy.copy(self)          # the prepared geometry is shared: nothing changes it
        where = str(self.source) if self.source is not None else (self.name or "map")
        if step is not None:
            other.step = number(step, "step", where)
            if other.step <= 0:
                raise MapError(f"{where}: step {other.step} must be positive")
        other._init_query(self.start if start is None else start, self.goal if goal is None else goal, where)
        return other

    def _init_query(self, start, goal, where):
        self.start = as_point(start, "start", where)
        self.goal = as_point(goal, "goal", where)
        for label, xy in (("start", self.start), ("goal", self.goal)):
            self.check_query_point(xy, label, where)
        if self.start == self.goal:
            raise MapError(f"{where}: start and goal are both {self.start}; they must differ")

    def check_query_point(self, value: Sequence[float], label: str = "point",
                          where: str | None = None) -> tuple[float, float]:
        """``value`` as an ``(x, y)`` tuple of floats if it is a free point of the map, else a MapError.

        The rule for a start, a goal or any query point: a finite pair inside
        the map and in the free space (on an obstacle's boundary is fine).
        ``label`` and ``where`` (default: the map's name) name it in the message.

        >>> world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], (10, 10), (90, 10), name="wall")
        >>> world.check_query_point([40, 50], "goal")
        (40.0, 50.0)
        >>> world.check_query_point((50, 50), "goal")
        Traceback (most recent call last):
        ...
        ptr_ompl.errors.MapError: wall: goal (50.0, 50.0) lies inside obstacle 0; start and goal must be free
        """
        where = where if where is not None else (self.name or "map")
        xy = as_point(value, label, where)
        x, y = xy
        x0, y0, x1, y1 = self.bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            raise MapError(
                f"{where}: {label} {xy} lies outside the map {extent_text(self.origin, self.width, self.height)}"
            )
        if self._pinches is not None and xy in self.pinches:
            raise MapError(f"{where}: {label} {xy} lies on a pinch point (two obstacles touching at a "
                           "corner there block it); start and goal must be free")
        if not self.is_free(xy):
            inside = [i for i, p in enumerate(self.obstacles) if p.contains(shapely.Point(xy))]
            place = f"inside obstacle {inside[0]}" if inside else "in the obstacle region (no free space around it)"
            raise MapError(f"{where}: {label} {xy} lies {place}; start and goal must be free")
        return xy

    def __repr__(self) -> str:
        label = f"{self.name!r}, " if self.name else ""
        return (f"PolygonMap({label}{self.width:g} x {self.height:g}, {len(self.obstacles)} obstacles, "
                f"start={self.start}, goal={self.goal}, step={self.step:g})")

    # -- geometry ---------------------------------------------------------------------------------

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the map."""
        x0, y0 = self.origin
        return (x0, y0, x0 + self.width, y0 + self.height)

    @property
    def free_region(self) -> shapely.Geometry:
        """The closed free space as a shapely geometry (map rectangle minus obstacle interiors)."""
        return self._free

    @property
    def obstacle_union(self) -> shapely.Geometry:
        """The union of all obstacles as one shapely geometry."""
        return self._union

    def _in_bounds(self, xy):
        x0, y0, x1, y1 = self.bounds
        return ((xy[:, 0] >= x0) & (xy[:, 0] <= x1)
                & (xy[:, 1] >= y0) & (xy[:, 1] <= y1))

    def points_free(self, points: ArrayLike, clearance: float = 0.0) -> NDArray[np.bool_]:
        """Vectorized :meth:`is_free`: a boolean array, one entry per row of ``points`` (n x 2).

        Non-finite coordinates are never free.
        """
        eps = check_clearance(clearance)
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        ok = np.isfinite(xy).all(axis=1)
        idx = np.flatnonzero(ok)
        if idx.size == 0:
            return ok
        if eps == 0.0:
            ok[idx] = shapely.intersects_xy(self._free, xy[idx, 0], xy[idx, 1])
        else:
            ok[idx] = self._in_bounds(xy[idx])
            if self.obstacles:
                ok[idx] &= shapely.distance(self._union, shapely.points(xy[idx])) >= eps
        if self._pinches is not None:
            ok[idx] &= ~shapely.intersects_xy(self._pinches, xy[idx, 0], xy[idx, 1])
        return ok

    def segments_free(self, starts: ArrayLike, ends: ArrayLike, clearance: float = 0.0) -> NDArray[np.bool_]:
        """Vectorized :meth:`segment_free`: one boolean per pair of rows of ``starts`` and ``ends``.

        Each segment is tested exactly (one GEOS predicate per segment, no
        sampling); a segment with a non-finite coordinate is never free.
        """
        eps = check_clearance(clearance)
        a = np.asarray(starts, dtype=float).reshape(-1, 2)
        b = np.asarray(ends, dtype=float).reshape(-1, 2)
        if a.shape != b.shape:
            raise ParameterError(f"starts ({len(a)} rows) and ends ({len(b)} rows) must have the same length")
        ok = np.isfinite(a).all(axis=1) & np.isfinite(b).all(axis=1)
        if ok.all():
            return self.finite_segments_free(np.stack([a, b], axis=1), eps)
        idx = np.flatnonzero(ok)
        if idx.size:
            ok[idx] = self.finite_segments_free(np.stack([a[idx], b[idx]], axis=1), eps)
        return ok

    def motion_free(self, x1: float, y1: float, x2: float, y2: float, clearance: float = 0.0) -> bool:
        """:meth:`segment_free` for one segment given as four floats: the OMPL motion validator's fast path."""
        if clearance == 0.0 and math.isfinite(x1 + y1 + x2 + y2):
            line = lib.linestrings(np.array([[x1, y1], [x2, y2]]), _NAN_ALLOW)
            if self._pinches is not None:
                return bool(lib.covers(self._free, line)) and not bool(lib.intersects(self._pinches, line))
            return bool(lib.covers(self._free, line))
        return self.segment_free((x1, y1), (x2, y2), clearance)

    def pairs_free(self, points: ArrayLike, pairs: ArrayLike, clearance: float = 0.0) -> NDArray[np.bool_]:
        """Whether the segments ``points[i]``-``points[j]`` for the ``(i, j)`` rows of ``pairs`` are free.

        The fast form the post-processors use: ``points`` (n x 2) must be
        finite (they are a validated path's coordinates).
        """
        eps = check_clearance(clearance)
        return self.finite_segments_free(np.asarray(points, dtype=float)[np.asarray(pairs, dtype=np.intp)], eps)

    def finite_segments_free(self, coords: NDArray[np.float64], clearance: float = 0.0) -> NDArray[np.bool_]:
        """The unchecked batch test: one boolean per segment of ``coords``, a ``(k, 2, 2)`` float array.

        The fast form for callers that already hold validated, finite
        coordinates (a post-processor's path, a visibility graph's corners):
        no conversion, no finiteness test, and ``clearance`` must already be
        a float >= 0 (see :func:`~ptr_ompl.maps.validation.check_clearance`). A
        non-finite coordinate here gives an unspecified answer; use
        :meth:`segments_free` for anything a user handed in.

        >>> world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], (10, 10), (90, 10))
        >>> world.finite_segments_free(np.array([[[10, 10], [90, 10]], [[10, 90], [90, 90]]], dtype=float)).tolist()
        [False, True]
        """
        # The closed free region already excludes everything outside the map, and GEOS treats a
        # zero-length segment as its point, so one `covers` is the whole test (plus the pinch
        # points, on maps that have them).
        eps = clearance
        if len(coords) == 0:
            return np.zeros(0, dtype=bool)
        if eps == 0.0:
            # shapely.lib is shapely's C layer: the public wrappers add ~4 us per call, which is
            # most of the cost of testing a few segments (measured on map3).
            lines = lib.linestrings(coords, _NAN_ALLOW)
            free = lib.covers(self._free, lines)
            if self._pinches is not None:
                free &= ~lib.intersects(self._pinches, lines)
            return free
        # With a clearance, the distance to the union keeps a segment off the pinch points too:
        # they lie on the union's boundary.
        lines = shapely.linestrings(coords)
        flat = coords.reshape(-1, 2)
        inside = self._in_bounds(flat).reshape(-1, 2).all(axis=1)
        if not self.obstacles:
            return inside
        return inside & (shapely.distance(self._union, lines) >= eps)

    def finite_polyline_free(self, xy: NDArray[np.float64], clearance: float = 0.0) -> bool:
        """The unchecked whole-path test: True when every segment of the polyline ``xy`` (``(n, 2)``, n >= 2) is free.

        Same answer as ``finite_segments_free`` on its ``n - 1`` segments, all
        True, in one GEOS predicate on one linestring (a polyline is the union
        of its segments): on a 60-state RRT path ~30 us instead of ~170 us.
        The same preconditions as :meth:`finite_segments_free`.

        >>> world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 80), (40, 80)]], (10, 10), (90, 10))
        >>> world.finite_polyline_free(np.array([[10, 10], [30, 90], [90, 90], [90, 10]], dtype=float))
        True
        >>> world.finite_polyline_free(np.array([[10, 10], [30, 90], [90, 10]], dtype=float))
        False
        """
        if clearance == 0.0:
            line = lib.linestrings(xy, _NAN_ALLOW)
            if not lib.covers(self._free, line):
                return False
            return self._pinches is None or not bool(lib.intersects(self._pinches, line))
        if not self._in_bounds(xy).all():
            return False
        return not self.obstacles or bool(shapely.distance(self._union, shapely.linestrings(xy)) >= clearance)

    def is_free(self, point: Sequence[float], clearance: float = 0.0) -> bool:
        """True when ``point`` lies in the map and outside every obstacle's interior
        (at distance ``>= clearance`` from every obstacle when ``clearance > 0``)."""
        return bool(self.points_free(np.asarray(point, dtype=float).reshape(1, 2), clearance)[0])

    def segment_free(self, a: Sequence[float], b: Sequence[float], clearance: float = 0.0) -> bool:
        """True when the whole segment ``a``-``b`` is free (see :meth:`is_free`), tested exactly."""
        return bool(self.segments_free(np.asarray(a, dtype=float).reshape(1, 2),
                                       np.asarray(b, dtype=float).reshape(1, 2), clearance)[0])

    def signed_distance(self, point: Sequence[float]) -> float:
        """Distance from ``point`` to the nearest obstacle boundary, negative inside an obstacle.

        ``inf`` on a map without obstacles.
        """
        if not self.obstacles:
            return math.inf
        x, y = float(point[0]), float(point[1])
        d = float(shapely.distance(self._boundary, shapely.Point(x, y)))
        return -d if bool(shapely.contains_xy(self._union, x, y)) else d

    def path_free(self, points: ArrayLike, clearance: float = 0.0) -> bool:
        """True when every segment of the polyline ``points`` is free (a 1-point path: that point)."""
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(xy) == 0:
            return False
        if len(xy) == 1:
            return bool(self.points_free(xy, clearance)[0])
        return bool(self.segments_free(xy[:-1], xy[1:], clearance).all())

    # -- OMPL ---------------------------------------------------------------------------------------

    def simple_setup(self, clearance: float = 0.0) -> og.SimpleSetup:
        """An ``og.SimpleSetup`` over this map: R^2 bounds, exact checkers, start and goal set.

        See :func:`ptr_ompl.adapters.make_simple_setup`. The one place the maps call up into the OMPL
        glue, imported here so that the maps never need OMPL for pure geometry use.
        """
        from ..adapters.setup import make_simple_setup

        return make_simple_setup(self, clearance=clearance)

    # -- files ----------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The map as a JSON-ready dict in the documented file format."""
        data = {"format": FORMAT_NAME, "version": FORMAT_VERSION}
        if self.name is not None:
            data["name"] = self.name
        if self.description:
            data["description"] = self.description
        data.update({"width": self.width, "height": self.height, "step": self.step})
        if self.origin != (0.0, 0.0):
            data["origin"] = list(self.origin)
        if self.units != "px":
            data["units"] = self.units
        data.update({"start": list(self.start), "goal": list(self.goal)})
        if self.pinches:
            data["pinches"] = [list(p) for p in self.pinches]
        data["obstacles"] = self._records
        return data

    def to_file(self, path: str | os.PathLike[str]) -> None:
        """Write the map as JSON (format version 1, one obstacle per line)."""
        Path(path).write_text(format_map_json(self.to_dict()), encoding="utf-8")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, source: str | os.PathLike[str] | None = None) -> PolygonMap:
        """Build a map from a dict in the file format; ``source`` names it in error messages."""
        check_map_fields(data, str(source) if source is not None else "map")
        return cls(data["width"], data["height"], data["obstacles"], data["start"], data["goal"],
                   step=data.get("step", DEFAULT_STEP), name=data.get("name"),
                   description=data.get("description", ""), source=source,
                   origin=data.get("origin", (0.0, 0.0)), pinches=data.get("pinches", ()),
                   units=data.get("units", "px"))

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> PolygonMap:
        """Read a map file (JSON, see ``docs/maps.md``); errors name the file."""
        return cls.from_dict(read_map_json(path), source=Path(path).name)
