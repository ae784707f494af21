"""Polygon worlds: a rectangle with polygonal obstacles, a start and a goal.

Geometry semantics (the same in every module of ptr_ompl):

* The map is the rectangle ``[0, width] x [0, height]`` (x to the right, y
  up). Leaving it is a collision.
* Collision means overlap with the *interior* of the obstacle region (the
  union of the obstacles and everything outside the map). The free space is
  the closure of what is left: a point on an obstacle's boundary is free, and
  a segment may touch a corner or slide along an edge, so shortest paths touch
  obstacle corners. Where no free space is adjacent there is no zero-width
  gap: an edge shared by two abutting obstacles, or an obstacle edge lying on
  the map's border, is inside the obstacle region. Two obstacles that meet at
  a single corner leave that point free.
* Obstacles may overlap or touch each other.
* With a clearance ``epsilon > 0`` a point or segment is free when it lies in
  the map and its distance to every obstacle is ``>= epsilon``.

The free region (the closed rectangle minus the obstacles' open interiors) is
built once with shapely and prepared, so that every point and segment test is
one exact GEOS predicate with no sampling resolution.
"""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

import numpy as np
import shapely
from shapely import lib
from shapely.geometry import Polygon

from .errors import MapError, ParameterError

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "DEFAULT_STEP",
    "MIN_MAP_SIZE",
    "MAX_MAP_SIZE",
    "PolygonMap",
    "load_map",
    "bundled_map_names",
    "check_clearance",
]

FORMAT_NAME = "ptr-ompl-map"
FORMAT_VERSION = 1
DEFAULT_STEP = 30.0
# Measured limits: GEOS predicates overflow on maps near 1e150 wide and OMPL's
# SpaceInformation.setup() refuses spaces below ~1e-13; these leave wide margins.
MIN_MAP_SIZE = 1e-6
MAX_MAP_SIZE = 1e9

_NAN_ALLOW = np.intc(0)  # shapely.lib's code for HandleNaN.allow
_REQUIRED_FIELDS = ("version", "width", "height", "start", "goal", "obstacles")
_OPTIONAL_FIELDS = ("format", "name", "description", "step")
_BUNDLED_DIR = "bundled_maps"
_IMAGE_MAP_SUFFIXES = (".yaml", ".yml", ".pgm", ".ppm", ".png")  # load_map hands these to image_maps


def check_clearance(clearance):
    """Return ``clearance`` as a float, or raise if it is not a finite number >= 0."""
    if isinstance(clearance, bool) or not isinstance(clearance, numbers.Real):
        raise ParameterError(f"clearance {clearance!r} must be a real number >= 0")
    value = float(clearance)
    if not math.isfinite(value) or value < 0.0:
        raise ParameterError(f"clearance {clearance!r} must be a finite number >= 0")
    return value


def _number(value, what, where):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise MapError(f"{where}: {what} {value!r} must be a number")
    try:
        value = float(value)
    except OverflowError:  # an integer beyond the float range (JSON allows 1 followed by 400 zeros)
        raise MapError(f"{where}: {what} is too large for a float; it must be finite") from None
    if not math.isfinite(value):
        raise MapError(f"{where}: {what} {value!r} must be finite")
    return value


def _is_unicode_text(text):
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def _point(value, what, where):
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__") or len(value) != 2:
        raise MapError(f"{where}: {what} {value!r} must be a pair of numbers [x, y]")
    return (_number(value[0], f"{what} x", where), _number(value[1], f"{what} y", where))


def _obstacle(value, index, where, width, height, origin=(0.0, 0.0)):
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
        coords = [_point(v, f"{what} vertex {k}", where) for k, v in enumerate(value)]
        if len(coords) > 1 and coords[0] == coords[-1]:
            coords = coords[:-1]
    coords = [_point(v, f"{what} vertex {k}", where) for k, v in enumerate(coords)]
    if len(set(coords)) < 3:
        raise MapError(f"{where}: {what} has {len(set(coords))} distinct vertices; a polygon needs at least 3")
    # The map is convex, so vertices inside it put the polygon inside it; testing them before
    # GEOS sees the polygon keeps vertices like 1e308 from overflowing its validity test.
    x0, y0 = origin
    if not all(x0 <= x <= x0 + width and y0 <= y <= y0 + height for x, y in coords):
        raise MapError(f"{where}: {what} extends outside the map {_extent_text(origin, width, height)}; "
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


def _extent_text(origin, width, height):
    x0, y0 = origin
    return f"[{x0:g}, {x0 + width:g}] x [{y0:g}, {y0 + height:g}]"


class PolygonMap:
    """A 2-D polygon world with a start and a goal, checked exactly.

    Parameters
    ----------
    width, height : float
        Size of the map; it spans ``[0, width] x [0, height]``.
    obstacles : sequence
        Obstacles as shapely ``Polygon`` objects (no holes) or vertex lists
        ``[[x, y], ...]``. They may overlap; each must be a valid polygon
        that lies inside the map.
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
        only at a corner (see :mod:`ptr_ompl.raster`); empty by default.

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

    def __init__(self, width, height, obstacles, start, goal, *, step=DEFAULT_STEP, name=None,
                 description="", source=None, origin=(0.0, 0.0), pinches=()):
        where = self._init_header(width, height, step, name, description, source, origin)
        if isinstance(obstacles, (str, bytes, shapely.Geometry)) or not hasattr(obstacles, "__iter__"):
            raise MapError(f"{where}: obstacles {obstacles!r} must be a list of polygons")
        polygons, vertex_lists = [], []
        for index, value in enumerate(obstacles):
            polygon, coords = _obstacle(value, index, where, self.width, self.height, self.origin)
            polygons.append(polygon)
            vertex_lists.append(coords)
        union = shapely.union_all(polygons) if polygons else shapely.Polygon()
        self._init_geometry(polygons, vertex_lists, union, pinches, where)
        self._init_query(start, goal, where)

    @classmethod
    def from_obstacle_region(cls, width, height, region, start, goal, *, step=DEFAULT_STEP, name=None,
                             description="", source=None, origin=(0.0, 0.0), pinches=()):
        """A map whose obstacle region is one valid shapely (Multi)Polygon, holes allowed.

        The fast path for raster maps (:mod:`ptr_ompl.image_maps`): the
        region is used as the union of the obstacles without splitting or
        re-unioning it; its polygons (with their holes) are :attr:`obstacles`.
        """
        self = cls.__new__(cls)
        where = self._init_header(width, height, step, name, description, source, origin)
        if not isinstance(region, (shapely.Polygon, shapely.MultiPolygon)):
            raise MapError(f"{where}: the obstacle region must be a Polygon or MultiPolygon")
        if not region.is_empty:
            x0, y0 = self.origin
            xmin, ymin, xmax, ymax = region.bounds
            if not (x0 <= xmin and y0 <= ymin and xmax <= x0 + self.width and ymax <= y0 + self.height):
                raise MapError(f"{where}: the obstacle region extends outside the map "
                               f"{_extent_text(self.origin, self.width, self.height)}")
            if not region.is_valid:
                raise MapError(f"{where}: the obstacle region is not valid ({shapely.is_valid_reason(region)})")
        polygons = list(shapely.get_parts(region)) if not region.is_empty else []
        vertex_lists = [[tuple(v) for v in shapely.get_coordinates(p.exterior)[:-1].tolist()] for p in polygons]
        self._init_geometry(polygons, vertex_lists, region, pinches, where)
        self._init_query(start, goal, where)
        return self

    def _init_header(self, width, height, step, name, description, source, origin):
        where = str(source) if source is not None else (name or "map")
        self.width = _number(width, "width", where)
        self.height = _number(height, "height", where)
        if self.width <= 0 or self.height <= 0:
            raise MapError(f"{where}: size {self.width} x {self.height} must be positive")
        if not all(MIN_MAP_SIZE <= v <= MAX_MAP_SIZE for v in (self.width, self.height)):
            raise MapError(f"{where}: size {self.width:g} x {self.height:g} must lie in [{MIN_MAP_SIZE:g}, "
                           f"{MAX_MAP_SIZE:g}]; outside it GEOS overflows or OMPL refuses the space (rescale the map)")
        self.step = _number(step, "step", where)
        if self.step <= 0:
            raise MapError(f"{where}: step {self.step} must be positive")
        if name is not None and not isinstance(name, str):
            raise MapError(f"{where}: name {name!r} must be a string")
        if not isinstance(description, str):
            raise MapError(f"{where}: description {description!r} must be a string")
        for label, text in (("name", name), ("description", description)):
            # JSON's \ud800 escapes give str values that cannot be printed or written back as UTF-8
            if text is not None and not _is_unicode_text(text):
                raise MapError(f"{where}: {label} {text!r} holds a lone surrogate; it must be valid Unicode text")
        self.name = name
        self.description = description
        self.source = source
        self.origin = _point(origin, "origin", where)
        if not all(abs(v) <= MAX_MAP_SIZE for v in self.origin):
            raise MapError(f"{where}: origin {self.origin} must lie within {MAX_MAP_SIZE:g} of (0, 0)")
        return where

    def _init_geometry(self, polygons, vertex_lists, union, pinches, where):
        self.obstacles = tuple(polygons)
        self._vertex_lists = vertex_lists
        box = shapely.box(*self.bounds)
        self._union = union
        self._free = box.difference(self._union) if polygons else box
        self._boundary = self._union.boundary
        for geometry in (self._union, self._free, self._boundary):
            shapely.prepare(geometry)
        # Pinch points (blocked points; raster maps): None when there are none, so other maps pay nothing.
        pinch_xy = [_point(p, f"pinch {k}", where) for k, p in enumerate(pinches)]
        self.pinches = tuple(pinch_xy)
        self._pinches = None
        if pinch_xy:
            self._pinches = shapely.multipoints(np.array(pinch_xy, dtype=float))
            shapely.prepare(self._pinches)

    def _init_query(self, start, goal, where):
        self.start = _point(start, "start", where)
        self.goal = _point(goal, "goal", where)
        for label, point in (("start", self.start), ("goal", self.goal)):
            self._check_query_point(label, point, where)
        if self.start == self.goal:
            raise MapError(f"{where}: start and goal are both {self.start}; they must differ")

    def _check_query_point(self, label, point, where):
        x, y = point
        x0, y0, x1, y1 = self.bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            raise MapError(
                f"{where}: {label} {point} lies outside the map {_extent_text(self.origin, self.width, self.height)}"
            )
        if self._pinches is not None and point in self.pinches:
            raise MapError(f"{where}: {label} {point} lies on a pinch point (two obstacles touching at a "
                           "corner there block it); start and goal must be free")
        if not self.is_free(point):
            inside = [i for i, p in enumerate(self.obstacles) if p.contains(shapely.Point(point))]
            place = f"inside obstacle {inside[0]}" if inside else "in the obstacle region (no free space around it)"
            raise MapError(f"{where}: {label} {point} lies {place}; start and goal must be free")

    def __repr__(self):
        label = f"{self.name!r}, " if self.name else ""
        return (f"PolygonMap({label}{self.width:g} x {self.height:g}, {len(self.obstacles)} obstacles, "
                f"start={self.start}, goal={self.goal}, step={self.step:g})")

    # -- geometry ---------------------------------------------------------------------------------

    @property
    def bounds(self):
        """``(xmin, ymin, xmax, ymax)`` of the map."""
        x0, y0 = self.origin
        return (x0, y0, x0 + self.width, y0 + self.height)

    @property
    def free_region(self):
        """The closed free space as a shapely geometry (map rectangle minus obstacle interiors)."""
        return self._free

    @property
    def obstacle_union(self):
        """The union of all obstacles as one shapely geometry."""
        return self._union

    def _in_bounds(self, xy):
        x0, y0, x1, y1 = self.bounds
        return ((xy[:, 0] >= x0) & (xy[:, 0] <= x1)
                & (xy[:, 1] >= y0) & (xy[:, 1] <= y1))

    def points_free(self, points, clearance=0.0):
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

    def segments_free(self, starts, ends, clearance=0.0):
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
            return self._finite_segments_free(np.stack([a, b], axis=1), eps)
        idx = np.flatnonzero(ok)
        if idx.size:
            ok[idx] = self._finite_segments_free(np.stack([a[idx], b[idx]], axis=1), eps)
        return ok

    def motion_free(self, x1, y1, x2, y2, clearance=0.0):
        """:meth:`segment_free` for one segment given as four floats: the OMPL motion validator's fast path."""
        if clearance == 0.0 and math.isfinite(x1 + y1 + x2 + y2):
            line = lib.linestrings(np.array([[x1, y1], [x2, y2]]), _NAN_ALLOW)
            if self._pinches is not None:
                return bool(lib.covers(self._free, line)) and not bool(lib.intersects(self._pinches, line))
            return bool(lib.covers(self._free, line))
        return self.segment_free((x1, y1), (x2, y2), clearance)

    def pairs_free(self, points, pairs, clearance=0.0):
        """Whether the segments ``points[i]``-``points[j]`` for the ``(i, j)`` rows of ``pairs`` are free.

        The fast form the post-processors use: ``points`` (n x 2) must be
        finite (they are a validated path's coordinates).
        """
        eps = check_clearance(clearance)
        return self._finite_segments_free(np.asarray(points, dtype=float)[np.asarray(pairs, dtype=np.intp)], eps)

    def _finite_segments_free(self, coords, eps):
        # coords: (k, 2, 2) finite segment end points. The closed free region
        # already excludes everything outside the map, and GEOS treats a
        # zero-length segment as its point, so one `covers` is the whole test.
        if len(coords) == 0:
            return np.zeros(0, dtype=bool)
        if self._pinches is not None:
            lines = lib.linestrings(coords, _NAN_ALLOW)
            free = lib.covers(self._free, lines) if eps == 0.0 else self._finite_segments_free_eps(coords, lines, eps)
            return free & ~lib.intersects(self._pinches, lines)
        if eps == 0.0:
            # shapely.lib is shapely's C layer: the public wrappers add ~4 us per call, which is
            # most of the cost of testing a few segments (measured on map3).
            return lib.covers(self._free, lib.linestrings(coords, _NAN_ALLOW))
        return self._finite_segments_free_eps(coords, shapely.linestrings(coords), eps)

    def _finite_segments_free_eps(self, coords, lines, eps):
        flat = coords.reshape(-1, 2)
        inside = self._in_bounds(flat).reshape(-1, 2).all(axis=1)
        if not self.obstacles:
            return inside
        return inside & (shapely.distance(self._union, lines) >= eps)

    def is_free(self, point, clearance=0.0):
        """True when ``point`` lies in the map and outside every obstacle's interior
        (at distance ``>= clearance`` from every obstacle when ``clearance > 0``)."""
        return bool(self.points_free(np.asarray(point, dtype=float).reshape(1, 2), clearance)[0])

    def segment_free(self, a, b, clearance=0.0):
        """True when the whole segment ``a``-``b`` is free (see :meth:`is_free`), tested exactly."""
        return bool(self.segments_free(np.asarray(a, dtype=float).reshape(1, 2),
                                       np.asarray(b, dtype=float).reshape(1, 2), clearance)[0])

    def signed_distance(self, point):
        """Distance from ``point`` to the nearest obstacle boundary, negative inside an obstacle.

        ``inf`` on a map without obstacles.
        """
        if not self.obstacles:
            return math.inf
        x, y = float(point[0]), float(point[1])
        d = float(shapely.distance(self._boundary, shapely.Point(x, y)))
        return -d if bool(shapely.contains_xy(self._union, x, y)) else d

    def path_free(self, points, clearance=0.0):
        """True when every segment of the polyline ``points`` is free (a 1-point path: that point)."""
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(xy) == 0:
            return False
        if len(xy) == 1:
            return bool(self.points_free(xy, clearance)[0])
        return bool(self.segments_free(xy[:-1], xy[1:], clearance).all())

    # -- OMPL ---------------------------------------------------------------------------------------

    def simple_setup(self, clearance=0.0):
        """An ``og.SimpleSetup`` over this map: R^2 bounds, exact checkers, start and goal set.

        See :func:`ptr_ompl.ompl_adapters.make_simple_setup`.
        """
        from .ompl_adapters import make_simple_setup  # OMPL stays optional for pure geometry use

        return make_simple_setup(self, clearance=clearance)

    # -- files ----------------------------------------------------------------------------------

    def to_dict(self):
        """The map as a JSON-ready dict in the documented file format."""
        data = {"format": FORMAT_NAME, "version": FORMAT_VERSION}
        if self.name is not None:
            data["name"] = self.name
        if self.description:
            data["description"] = self.description
        data.update({
            "width": self.width, "height": self.height, "step": self.step,
            "start": list(self.start), "goal": list(self.goal),
            "obstacles": [[list(v) for v in coords] for coords in self._vertex_lists],
        })
        return data

    def to_file(self, path):
        """Write the map as JSON (format version 1, one obstacle per line)."""
        data = self.to_dict()
        obstacles = data.pop("obstacles")
        head = json.dumps(data, indent=2)[:-2]
        rows = ",\n".join("    " + json.dumps(o) for o in obstacles)
        text = head + ',\n  "obstacles": [\n' + rows + ("\n" if rows else "") + "  ]\n}\n"
        Path(path).write_text(text, encoding="utf-8")

    @classmethod
    def from_dict(cls, data, *, source=None):
        """Build a map from a dict in the file format; ``source`` names it in error messages."""
        where = str(source) if source is not None else "map"
        if not isinstance(data, dict):
            raise MapError(f"{where}: the top level must be a JSON object, not {type(data).__name__}")
        missing = [f for f in _REQUIRED_FIELDS if f not in data]
        if missing:
            raise MapError(f"{where}: missing field(s) {', '.join(map(repr, missing))}; "
                           f"required: {', '.join(_REQUIRED_FIELDS)}")
        extra = sorted(set(data) - set(_REQUIRED_FIELDS) - set(_OPTIONAL_FIELDS))
        if extra:
            raise MapError(f"{where}: unknown field(s) {', '.join(map(repr, extra))}; "
                           f"allowed: {', '.join(_REQUIRED_FIELDS + _OPTIONAL_FIELDS)}")
        if "format" in data and data["format"] != FORMAT_NAME:
            raise MapError(f"{where}: format {data['format']!r} is not {FORMAT_NAME!r}")
        version = data["version"]
        if isinstance(version, bool) or version != FORMAT_VERSION:
            raise MapError(f"{where}: version {version!r} is not supported; this ptr_ompl reads version "
                           f"{FORMAT_VERSION}")
        obstacles = data["obstacles"]
        if not isinstance(obstacles, list):
            raise MapError(f"{where}: obstacles {obstacles!r} must be a list of polygons")
        return cls(data["width"], data["height"], obstacles, data["start"], data["goal"],
                   step=data.get("step", DEFAULT_STEP), name=data.get("name"),
                   description=data.get("description", ""), source=source)

    @classmethod
    def from_file(cls, path):
        """Read a map file (JSON, see ``docs/maps.md``); errors name the file."""
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise MapError(f"{path}: no such map file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise MapError(f"{path}: cannot be read as UTF-8 text ({exc})") from None

        def reject_constant(token):
            raise MapError(f"{path}: {token} is not allowed; map numbers must be finite")

        def reject_duplicates(pairs):
            # json keeps the last of two equal keys: a second "obstacles" would silently drop the first
            seen = set()
            for key, _ in pairs:
                if key in seen:
                    raise MapError(f"{path}: field {key!r} appears twice; each field may appear only once")
                seen.add(key)
            return dict(pairs)

        try:
            data = json.loads(text, parse_constant=reject_constant, object_pairs_hook=reject_duplicates)
        except json.JSONDecodeError as exc:
            raise MapError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno} column {exc.colno})") from None
        except MapError:
            raise
        except ValueError as exc:  # e.g. an integer literal beyond Python's 4300-digit conversion limit
            raise MapError(f"{path}: not a valid map file ({exc})") from None
        except RecursionError:
            raise MapError(f"{path}: nested too deeply to be a map file") from None
        if isinstance(data, dict) and "name" not in data:
            data = dict(data, name=path.stem)
        return cls.from_dict(data, source=path.name)


def _bundled_dir():
    installed = resources.files("ptr_ompl") / _BUNDLED_DIR
    if installed.is_dir():
        return Path(str(installed))
    return Path(__file__).resolve().parent.parent / "maps"  # a source checkout


def bundled_map_names():
    """Names of the maps shipped with ptr_ompl, sorted (``["map1", ..., "map4"]``)."""
    directory = _bundled_dir()
    return sorted(p.stem for p in directory.glob("*.json")) if directory.is_dir() else []


def load_map(name_or_path, *, start=None, goal=None, step=None):
    """Load a bundled map by name (``"map1"`` .. ``"map4"``) or a map file by path.

    A ``.yaml``/``.yml`` (ROS map_server) or ``.pgm``/``.ppm``/``.png`` path is
    an image map (:func:`ptr_ompl.image_maps.load_image_map`): it needs
    ``start`` and ``goal``, and takes ``step``. They are ignored for JSON maps.

    >>> load_map("map3").name
    'map3'
    """
    if isinstance(name_or_path, PolygonMap):
        return name_or_path
    if isinstance(name_or_path, (str, Path)) and Path(name_or_path).suffix.lower() in _IMAGE_MAP_SUFFIXES:
        from .image_maps import load_image_map  # Pillow and PyYAML are only imported for image maps

        return load_image_map(name_or_path, start=start, goal=goal, step=step)
    if not isinstance(name_or_path, (str, Path)):
        raise MapError(f"map {name_or_path!r} must be a bundled map name or a file path")
    text = str(name_or_path)
    if text in bundled_map_names():
        return PolygonMap.from_file(_bundled_dir() / f"{text}.json")
    path = Path(name_or_path)
    if path.is_file():
        return PolygonMap.from_file(path)
    raise MapError(f"map {text!r} is neither a bundled map ({', '.join(bundled_map_names()) or 'none'}) "
                   "nor an existing file")
