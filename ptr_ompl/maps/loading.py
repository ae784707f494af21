"""Loading maps: the bundled ones by name, map files by path.

>>> bundled_map_names()
['map1', 'map2', 'map3', 'map4']
>>> load_map("map3").name
'map3'
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import MapError
from .polygon_map import PolygonMap

__all__ = ["BUNDLED_DIR", "bundled_dir", "bundled_map_names", "load_map"]

# Where the wheel puts the repository's maps/ folder (pyproject.toml's force-include).
BUNDLED_DIR = "bundled_maps"


def bundled_dir():
    """The folder of the bundled map files: inside the installed package, or ``maps/`` in a source checkout."""
    installed = resources.files("ptr_ompl") / BUNDLED_DIR
    if installed.is_dir():
        return Path(str(installed))
    return Path(__file__).resolve().parents[2] / "maps"  # a source checkout


def bundled_map_names():
    """Names of the maps shipped with ptr_ompl, sorted (``["map1", ..., "map4"]``)."""
    directory = bundled_dir()
    return sorted(p.stem for p in directory.glob("*.json")) if directory.is_dir() else []


def load_map(name_or_path):
    """Load a bundled map by name (``"map1"`` .. ``"map4"``) or a map file by path.

    >>> load_map("map3").name
    'map3'
    """
    if isinstance(name_or_path, PolygonMap):
        return name_or_path
    if not isinstance(name_or_path, (str, Path)):
        raise MapError(f"map {name_or_path!r} must be a bundled map name or a file path")
    text = str(name_or_path)
    if text in bundled_map_names():
        return PolygonMap.from_file(bundled_dir() / f"{text}.json")
    path = Path(name_or_path)
    if path.is_file():
        return PolygonMap.from_file(path)
    raise MapError(f"map {text!r} is neither a bundled map ({', '.join(bundled_map_names()) or 'none'}) "
                   "nor an existing file")
