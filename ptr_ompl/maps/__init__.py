"""Maps: polygon worlds checked exactly, their file format, and loading them.

* :class:`PolygonMap` (:mod:`.polygon_map`): a rectangle with polygon obstacles,
  a start and a goal; exact point and segment tests (one GEOS predicate each).
* :mod:`.map_file`: the JSON map format (version 1), read strictly and written
  one obstacle per line.
* :mod:`.validation`: checks of the numbers, points and polygons a map is made of.
* :func:`load_map` and :func:`bundled_map_names` (:mod:`.loading`): the bundled
  maps by name, map files by path.
* :func:`shortest_path` and :func:`shortest_path_length` (:mod:`.optimum`): the
  exact optimum of a map given by name, file or object.

Nothing here imports OMPL; :meth:`PolygonMap.simple_setup` imports the OMPL
glue when it is called.
"""

from .loading import bundled_map_names, load_map
from .map_file import FORMAT_NAME, FORMAT_VERSION
from .optimum import shortest_path, shortest_path_length
from .polygon_map import DEFAULT_STEP, MAX_MAP_SIZE, MIN_MAP_SIZE, PolygonMap
from .validation import check_clearance

__all__ = ["PolygonMap", "load_map", "bundled_map_names", "shortest_path", "shortest_path_length", "check_clearance", "FORMAT_NAME", "FORMAT_VERSION",
           "DEFAULT_STEP", "MIN_MAP_SIZE", "MAX_MAP_SIZE"]
