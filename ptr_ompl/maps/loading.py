"""Loading maps: the bundled ones by name, map files by path, image maps.

>>> bundled_map_names()
['map1', 'map2', 'map3', 'map4']
>>> bundled_map_names(images=True)
['floorplan', 'map1', 'map2', 'map3', 'map4', 'maze']
>>> bundled_map_names(robots=True)
['doors', 'map1', 'map2', 'map3', 'map4', 'workcell']
>>> load_map("map3").name
'map3'
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from ..errors import MapError
from .map_file import read_map_json
from .polygon_map import PolygonMap

__all__ = ["BUNDLED_DIR", "IMAGE_MAP_SUFFIXES", "ROBOT_MAPS", "bundled_dir", "bundled_map_names", "load_map"]

# Where the wheel puts the repository's maps/ folder (pyproject.toml's force-include).
BUNDLED_DIR = "bundled_maps"
# load_map hands these to maps.images
IMAGE_MAP_SUFFIXES = (".yaml", ".yml", ".pgm", ".ppm", ".png")
# Bundled maps drawn for robots other than a point (maps/workcell.json: the planar arm of ``--robot arm N``;
# maps/doors.json: the 6 x 2 box of ``--robot box 6 2`` through two narrow doors).
# load_map finds them by name; bundled_map_names lists them only with robots=True, so the defaults of the
# bench, the calibration and the studies (the paper's four maps) stay as they were.
ROBOT_MAPS = ("doors", "workcell")


def bundled_dir() -> Path:
    """The folder of the bundled map files: inside the installed package, or ``maps/`` in a source checkout."""
    installed = resources.files("ptr_ompl") / BUNDLED_DIR
    if installed.is_dir():
        return Path(str(installed))
    return Path(__file__).resolve().parents[2] / "maps"  # a source checkout


def bundled_map_names(images: bool = False, robots: bool = False) -> list[str]:
    """Names of the maps shipped with ptr_ompl, sorted: the paper's four (``["map1", ..., "map4"]``).

    With ``images=True`` also the image maps of ``maps/images/`` (a maze and a floor plan, loaded from
    their ROS YAML through the JSON files beside them); with ``robots=True`` also the maps of
    ``ROBOT_MAPS``, drawn for a robot that is not a point (``workcell``: the planar arm; ``doors``: a box).
    """
    directory = bundled_dir()
    names = [p.stem for p in directory.glob("*.json")] if directory.is_dir() else []
    if not robots:
        names = [name for name in names if name not in ROBOT_MAPS]
    if images and (directory / "images").is_dir():
        names += [p.stem for p in (directory / "images").glob("*.json")]
    return sorted(names)


def _bundled_path(name: str) -> Path | None:
    for folder in (bundled_dir(), bundled_dir() / "images"):
        if (folder / f"{name}.json").is_file():
            return folder / f"{name}.json"
    return None


def load_map(name_or_path: str | os.PathLike[str] | PolygonMap, *, start: Sequence[float] | None = None,
             goal: Sequence[float] | None = None, step: float | None = None) -> PolygonMap:
    """Load a map: a bundled one by name, a map file by path, or an image map.

    A ``.yaml``/``.yml`` (ROS ``map_server``) or ``.pgm``/``.ppm``/``.png`` path
    is an image map (:func:`ptr_ompl.maps.images.load_image_map`): it carries no
    start or goal, so ``start`` and ``goal`` are required, and ``step``
    defaults to 1/20 of the map's larger side. A JSON map file is either a
    polygon map or an image source (``"image"``: an image or YAML path relative
    to the file, with ``start``, ``goal`` and ``step``; see ``docs/maps.md``).
    Given ``start``, ``goal`` or ``step`` replace the map's own, checked by the
    same rules.

    >>> load_map("map3", start=(20, 20)).start
    (20.0, 20.0)
    >>> load_map("maze").bounds
    (0.0, 0.0, 9.8, 9.8)
    """
    if isinstance(name_or_path, (str, Path)) and Path(name_or_path).suffix.lower() in IMAGE_MAP_SUFFIXES:
        from .images import load_image_map  # Pillow and PyYAML are imported only for image maps

        return load_image_map(name_or_path, start=start, goal=goal, step=step)
    world = _load_file_or_name(name_or_path)
    if start is None and goal is None and step is None:
        return world
    return world.with_query(start=start, goal=goal, step=step)


def _load_file_or_name(name_or_path: str | os.PathLike[str] | PolygonMap) -> PolygonMap:
    if isinstance(name_or_path, PolygonMap):
        return name_or_path
    if not isinstance(name_or_path, (str, Path)):
        raise MapError(f"map {name_or_path!r} must be a bundled map name or a file path")
    text = str(name_or_path)
    path = _bundled_path(text) if "/" not in text and "\\" not in text else None
    if path is None:
        path = Path(name_or_path)
        if path.suffix and path.suffix.lower() != ".json":
            raise MapError(f"{path}: unsupported map format {path.suffix!r}; supported: .json, "
                           f"{', '.join(IMAGE_MAP_SUFFIXES)}")
        if not path.is_file():
            raise MapError(f"map {text!r} is neither a bundled map "
                           f"({', '.join(bundled_map_names(images=True, robots=True)) or 'none'}) nor an existing file")
    data = read_map_json(path)
    if isinstance(data, dict) and "image" in data:
        from .images import load_image_source

        return load_image_source(data, path)
    return PolygonMap.from_dict(data, source=path.name)
