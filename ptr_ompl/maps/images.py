"""Images and ROS ``map_server`` YAML files as exact polygon maps.

Two sources, both turned into a :class:`~ptr_ompl.maps.polygon_map.PolygonMap`
whose obstacles are the exact union of the occupied pixels
(:mod:`ptr_ompl.maps.raster`, pinch points included):

* **A bare image** (``.pgm``, ``.ppm``, ``.png``), in pixel units as OMPL's
  ``Point2DPlanning`` PPM demo uses them: x is the column and y the row, so
  pixel ``(r, c)`` is the square ``[c, c+1] x [r, r+1]`` and the map is
  ``[0, W] x [0, H]``. A pixel is free when every channel is above 127
  (alpha included; a palette image is expanded to RGB first).
* **A ROS map_server YAML** (``image``, ``resolution``, ``origin``,
  ``negate``, ``occupied_thresh``, ``free_thresh``, ``mode``), in ROS's
  convention: x right, y up, metres, ``origin`` the world position of the
  image's lower-left corner, so the map is
  ``[x0, x0 + W res] x [y0, y0 + H res]`` and row 0 of the image is its top.
  As map_server does, a pixel's value ``v`` is the mean of its colour
  channels (alpha ignored), ``occ = (255 - v) / 255`` (``v / 255`` when
  ``negate``), occupied when ``occ > occupied_thresh``, free when
  ``occ < free_thresh``, unknown otherwise. ``mode`` may be ``trinary``
  (the default) or ``scale`` (same three classes here: a binary map has no
  use for the scaled probabilities); ``raw`` is refused. Unknown cells are
  occupied unless ``unknown_free=True``. A non-zero yaw in ``origin`` is
  refused (the map would not be axis-aligned). The image path is relative
  to the YAML's folder; only that one file is read. Floats may be written
  ``5e-2`` or ``1e-05`` (YAML 1.2, as map_server's yaml-cpp reads them).

Images carry no start or goal: they are arguments, and a missing one is a
:class:`~ptr_ompl.errors.MapError` that says what to pass. ``step`` (the
planner's range) defaults to 1/20 of the map's larger side.

Limits: an image above :data:`MAX_PIXELS` pixels is refused from its header,
before it is decoded (Pillow opens images lazily, so ``size`` is known
first; its own decompression-bomb check is turned into the same error). A
YAML file above :data:`MAX_YAML_BYTES` bytes is refused before it is parsed.
Values quoted in error messages are abridged (a YAML alias can make a tiny
file hold a list of billions of shared items).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..errors import MapError
from .map_file import check_fields, check_format_version
from .polygon_map import PolygonMap
from .raster import RasterGrid, occupancy_to_polygons, world_to_pixel
from .yaml_text import parse_yaml, real
from .yaml_text import show as _show

__all__ = ["MAX_PIXELS", "MAX_YAML_BYTES", "IMAGE_SUFFIXES", "YAML_SUFFIXES", "load_image_map", "read_ros_yaml",
           "read_image", "polygon_map_from_grid", "image_occupancy", "ros_occupancy", "load_image_source",
           "make_bundled_image_maps"]

#: Largest image accepted, in pixels (width x height): 25 megapixels, a 5000 x 5000 grid.
MAX_PIXELS = 25_000_000
#: Largest ROS map YAML accepted, in bytes (map_saver writes about 150). PyYAML's pure-Python
#: parser takes about 3 s on 64 KiB of flow list, 40 s on 1 MiB: larger files are refused unread.
MAX_YAML_BYTES = 65_536
IMAGE_SUFFIXES = (".pgm", ".ppm", ".png")
YAML_SUFFIXES = (".yaml", ".yml")
_FORMATS = {".pgm": "PPM", ".ppm": "PPM", ".png": "PNG"}   # Pillow's plugin names
_MODES = ("1", "L", "LA", "P", "RGB", "RGBA")
_ROS_FIELDS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")
_ROS_MODES = ("trinary", "scale")


def read_image(path):
    """The pixels of a ``.pgm``/``.ppm``/``.png`` file as a ``(H, W, C)`` uint8 array; errors name the file."""
    from PIL import Image

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in IMAGE_SUFFIXES:
        raise MapError(f"{path}: unsupported image format {path.suffix or '(no suffix)'!r}; "
                       f"supported: {', '.join(IMAGE_SUFFIXES)}")
    if not path.is_file():
        raise MapError(f"{path}: no such image file")
    if path.stat().st_size == 0:
        raise MapError(f"{path}: the image file is empty")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            image = Image.open(path, formats=[_FORMATS[suffix]])
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise MapError(f"{path}: the image is larger than the limit of {MAX_PIXELS} pixels "
                       "(ptr_ompl.maps.images.MAX_PIXELS); refused before decoding") from None
    except (OSError, ValueError, SyntaxError) as exc:
        raise MapError(f"{path}: not a readable {suffix[1:].upper()} image ({exc})") from None
    with image:
        width, height = image.size
        if width < 1 or height < 1:
            raise MapError(f"{path}: the image has size {width} x {height}; it must have pixels")
        if width * height > MAX_PIXELS:
            raise MapError(f"{path}: the image is {width} x {height} = {width * height} pixels, above the limit "
                           f"of {MAX_PIXELS} (ptr_ompl.maps.images.MAX_PIXELS); refused before decoding")
        if image.mode not in _MODES:
            raise MapError(f"{path}: image mode {image.mode!r} is not supported (8-bit images only: "
                           f"{', '.join(_MODES)})")
        try:
            image.load()
        except (OSError, ValueError, SyntaxError) as exc:
            raise MapError(f"{path}: the image is corrupt or truncated ({exc})") from None
        if image.mode == "P":
            image = image.convert("RGBA" if "transparency" in image.info else "RGB")
        elif image.mode == "1":
            image = image.convert("L")
        pixels = np.asarray(image, dtype=np.uint8)
    return pixels.reshape(pixels.shape[0], pixels.shape[1], -1)


def image_occupancy(pixels):
    """Bare-image rule: occupied unless every channel is above 127."""
    return ~(pixels > 127).all(axis=2)


def ros_occupancy(pixels, *, negate=False, occupied_thresh=0.65, free_thresh=0.196, unknown_free=False):
    """map_server's trinary rule on a ``(H, W, C)`` array: True where the cell counts as occupied."""
    channels = pixels.shape[2]
    colour = pixels[:, :, :3] if channels >= 3 else pixels[:, :, :1]   # alpha (LA, RGBA) ignored
    value = colour.astype(np.float64).mean(axis=2)
    occ = value / 255.0 if negate else (255.0 - value) / 255.0
    occupied = occ > occupied_thresh
    if not unknown_free:
        occupied |= ~(occ < free_thresh)
    return occupied


def _real(value, what, where):
    return real(value, what, where, MapError)


def read_ros_yaml(path):
    """Parse and check a map_server YAML; returns ``(image_path, resolution, (x0, y0), negate, occ, free, mode)``."""
    path = Path(path)
    try:
        if path.is_file() and path.stat().st_size > MAX_YAML_BYTES:
            raise MapError(f"{path}: the YAML file has {path.stat().st_size} bytes, above the limit of "
                           f"{MAX_YAML_BYTES} (ptr_ompl.maps.images.MAX_YAML_BYTES); refused before parsing")
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapError(f"{path}: no such map file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MapError(f"{path}: cannot be read as UTF-8 text ({exc})") from None
    data = parse_yaml(text, path, MapError, kind="map")
    if not isinstance(data, dict):
        raise MapError(f"{path}: a ROS map YAML must be a mapping of fields, not {type(data).__name__}")
    check_fields(data, path, ("image", "resolution"), needs="a ROS map YAML needs image and resolution")
    image = data["image"]
    if not isinstance(image, str) or not image:
        raise MapError(f"{path}: image {_show(image)} must be a file name")
    resolution = _real(data["resolution"], "resolution", path)
    if resolution <= 0:
        raise MapError(f"{path}: resolution {resolution!r} must be > 0 (metres per pixel)")
    origin = data.get("origin", [0.0, 0.0, 0.0])
    if isinstance(origin, (str, bytes, dict)) or not isinstance(origin, (list, tuple)) or len(origin) not in (2, 3):
        raise MapError(f"{path}: origin {_show(origin)} must be [x, y, yaw]")
    x0, y0 = (_real(v, f"origin {label}", path) for v, label in zip(origin[:2], "xy"))
    if len(origin) == 3 and _real(origin[2], "origin yaw", path) != 0.0:
        raise MapError(f"{path}: origin yaw {_show(origin[2])} is not supported; ptr_ompl maps are axis-aligned "
                       "(yaw must be 0)")
    negate = data.get("negate", 0)
    if negate not in (0, 1) or isinstance(negate, float):
        raise MapError(f"{path}: negate {_show(negate)} must be 0 or 1")
    occ = _real(data.get("occupied_thresh", 0.65), "occupied_thresh", path)
    free = _real(data.get("free_thresh", 0.196), "free_thresh", path)
    for label, v in (("occupied_thresh", occ), ("free_thresh", free)):
        if not 0.0 <= v <= 1.0:
            raise MapError(f"{path}: {label} {v!r} must lie in [0, 1]")
    if free >= occ:
        raise MapError(f"{path}: free_thresh {free!r} must be below occupied_thresh {occ!r}")
    mode = data.get("mode", "trinary")
    if mode not in _ROS_MODES:
        raise MapError(f"{path}: mode {_show(mode)} is not supported; use one of {', '.join(_ROS_MODES)}")
    image_path = Path(image) if Path(image).is_absolute() else path.parent / image
    return image_path, resolution, (x0, y0), bool(negate), occ, free, mode


def _need_point(value, label, where):
    if value is None:
        flag = "--start X Y" if label == "start" else "--goal X Y"
        raise MapError(f"{where}: an image map has no {label}; pass {label}=(x, y) (on the command line "
                       f"{flag}) in the map's coordinates")
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise MapError(f"{where}: {label} {_show(value)} must be a pair of numbers (x, y)")
    return (_real(value[0], f"{label} x", where), _real(value[1], f"{label} y", where))


def polygon_map_from_grid(occupied, *, start, goal, origin=(0.0, 0.0), resolution=1.0, flip_y=False,
                          step=None, name=None, description="", source=None, units="px"):
    """A :class:`PolygonMap` whose obstacles are the occupied pixels of ``occupied`` (H x W, True = occupied).

    Start and goal are checked against the pixels first, so an error names
    the cell ``(row, col)`` they fall in.
    """
    where = str(source) if source is not None else (name or "map")
    grid = np.asarray(occupied, dtype=bool)
    if grid.all():
        raise MapError(f"{where}: every cell of the {grid.shape[1]} x {grid.shape[0]} image is occupied; "
                       "there is no free space")
    start = _need_point(start, "start", where)
    goal = _need_point(goal, "goal", where)
    h, w = grid.shape
    x0, y0 = float(origin[0]), float(origin[1])
    for label, (x, y) in (("start", start), ("goal", goal)):
        cell = world_to_pixel(x, y, grid.shape, origin=(x0, y0), resolution=resolution, flip_y=flip_y)
        if cell is None:
            raise MapError(f"{where}: {label} ({x:g}, {y:g}) lies outside the map "
                           f"[{x0:g}, {x0 + w * resolution:g}] x [{y0:g}, {y0 + h * resolution:g}]")
        if grid[cell] and _all_touching_occupied(grid, x, y, (x0, y0), resolution, flip_y):
            raise MapError(f"{where}: {label} ({x:g}, {y:g}) lies in occupied cell (row {cell[0]}, column "
                           f"{cell[1]}); start and goal must be in free cells")
    raster = occupancy_to_polygons(grid, origin=(x0, y0), resolution=resolution, flip_y=flip_y)
    if step is None:
        step = max(raster.width, raster.height) / 20.0
    world = PolygonMap.from_obstacle_region(raster.width, raster.height, raster.region, start, goal, step=step,
                                            name=name, description=description, source=source,
                                            origin=(x0, y0), pinches=raster.pinches, units=units)
    world.raster = RasterGrid(grid, (x0, y0), float(resolution), bool(flip_y))
    return world


def _all_touching_occupied(grid, x, y, origin, resolution, flip_y):
    """Whether every pixel whose closed square holds (x, y) is occupied (a point on a free pixel's edge is free)."""
    h, w = grid.shape
    gx = (x - origin[0]) / resolution
    gy = (y - origin[1]) / resolution
    cols = {c for c in (math.floor(gx) - (gx == math.floor(gx)), math.floor(gx)) if 0 <= c < w}
    rows_up = {r for r in (math.floor(gy) - (gy == math.floor(gy)), math.floor(gy)) if 0 <= r < h}
    rows = {(h - 1 - r) if flip_y else r for r in rows_up}
    return all(grid[r, c] for r in rows for c in cols)


def load_image_map(path, *, start=None, goal=None, step=None, unknown_free=False, name=None):
    """Load a bare image or a ROS map YAML (see the module docstring) as a :class:`PolygonMap`.

    ``name`` defaults to the file's stem. Errors are :class:`MapError` naming the file and the rule.
    """
    path = Path(path)
    name = path.stem if name is None else name
    suffix = path.suffix.lower()
    if suffix in YAML_SUFFIXES:
        image_path, resolution, origin, negate, occ, free, _mode = read_ros_yaml(path)
        pixels = read_image(image_path)
        grid = ros_occupancy(pixels, negate=negate, occupied_thresh=occ, free_thresh=free,
                             unknown_free=unknown_free)
        return polygon_map_from_grid(grid, start=start, goal=goal, origin=origin, resolution=resolution,
                                     flip_y=True, step=step, name=name, source=path.name, units="m")
    if suffix in IMAGE_SUFFIXES:
        grid = image_occupancy(read_image(path))
        return polygon_map_from_grid(grid, start=start, goal=goal, step=step, name=name, source=path.name)
    raise MapError(f"{path}: unsupported map format {path.suffix or '(no suffix)'!r}; supported: .json, "
                   f"{', '.join(YAML_SUFFIXES + IMAGE_SUFFIXES)}")


IMAGE_SOURCE_REQUIRED = ("version", "image", "start", "goal")
IMAGE_SOURCE_OPTIONAL = ("format", "name", "description", "step", "unknown_free")


def load_image_source(data, path):
    """The map of a JSON map file with an image source: ``data`` (the file's object) names an image or ROS YAML.

    ``"image"`` is relative to the JSON file's folder; ``"start"``, ``"goal"``
    (world coordinates) and the optional ``"step"`` and ``"unknown_free"`` are
    passed to :func:`load_image_map`. See ``docs/maps.md``.
    """
    path = Path(path)
    where = path.name
    check_fields(data, where, IMAGE_SOURCE_REQUIRED, IMAGE_SOURCE_OPTIONAL,
                 needs=f"an image source needs {', '.join(IMAGE_SOURCE_REQUIRED)}", kind=" for an image source")
    check_format_version(data, where, show=_show)
    image = data["image"]
    if not isinstance(image, str) or not image or Path(image).is_absolute():
        raise MapError(f"{where}: image {_show(image)} must be a path relative to the map file's folder")
    unknown_free = data.get("unknown_free", False)
    if not isinstance(unknown_free, bool):
        raise MapError(f"{where}: unknown_free {_show(unknown_free)} must be true or false")
    world = load_image_map(path.parent / image, start=data["start"], goal=data["goal"], step=data.get("step"),
                           unknown_free=unknown_free, name=data.get("name", path.stem))
    if "description" in data:
        if not isinstance(data["description"], str):
            raise MapError(f"{where}: description {_show(data['description'])} must be a string")
        world.description = data["description"]
    return world


def make_bundled_image_maps(directory):
    """Write the two bundled image maps (seeded, reproducible) into ``directory``.

    ``maze.pgm``/``maze.yaml``: :func:`ptr_ompl.maps.raster.maze_grid` (12 x 12 cells,
    6-px corridors, 2-px walls, seed 0: 98 x 98 px), 0.1 m per pixel,
    origin (0, 0): small enough for stock RRT to solve in well under a second. ``floorplan.pgm``/``floorplan.yaml``:
    :func:`ptr_ompl.maps.raster.floorplan_grid` (240 x 360 px, seed 0) with a
    band of unknown cells (value 205) along one inner wall and two diagonal
    pixel pairs (pinches), 0.05 m per pixel, origin (-9, -6). Free pixels are
    254, occupied 0, as ROS's map_saver writes them.
    """
    from PIL import Image

    from .raster import floorplan_grid, maze_grid

    directory = Path(directory)
    maze = maze_grid(12, corridor=6, wall=2, seed=0)
    Image.fromarray(np.where(maze, 0, 254).astype(np.uint8)).save(directory / "maze.pgm")
    (directory / "maze.yaml").write_text(
        "image: maze.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n", encoding="utf-8")
    plan = floorplan_grid(seed=0)
    values = np.where(plan, 0, 254).astype(np.uint8)
    values[100:104, 40:80] = 205                         # unknown: occupied unless unknown_free
    for r, c in ((60, 300), (180, 200)):                 # two diagonal pairs: pinch points
        values[r, c] = values[r + 1, c + 1] = 0
    Image.fromarray(values).save(directory / "floorplan.pgm")
    (directory / "floorplan.yaml").write_text(
        "image: floorplan.pgm\nresolution: 0.05\norigin: [-9.0, -6.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n", encoding="utf-8")
