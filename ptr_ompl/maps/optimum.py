"""The exact shortest path of a map given by name, by file or as a :class:`PolygonMap`.

The algorithm is :mod:`ptr_ompl.algorithms.visibility_graph`, which takes a map
object; these two accept whatever :func:`~ptr_ompl.maps.load_map` accepts, and
are the ones ``ptr_ompl`` exports.

>>> round(shortest_path_length("map3"), 1)
426.2
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ..algorithms import visibility_graph
from .loading import load_map
from .polygon_map import PolygonMap

__all__ = ["shortest_path", "shortest_path_length"]


def shortest_path(world: str | os.PathLike[str] | PolygonMap, start: Sequence[float] | None = None,
                  goal: Sequence[float] | None = None) -> NDArray[np.float64]:
    """:func:`ptr_ompl.algorithms.visibility_graph.shortest_path` on ``load_map(world)``: a PolygonMap, a
    bundled map name or a map file."""
    return visibility_graph.shortest_path(load_map(world), start, goal)


def shortest_path_length(world: str | os.PathLike[str] | PolygonMap, start: Sequence[float] | None = None,
                         goal: Sequence[float] | None = None) -> float:
    """The length of :func:`shortest_path` ``(world, start, goal)``."""
    return visibility_graph.shortest_path_length(load_map(world), start, goal)
