"""A raster StateValidityChecker: one pixel lookup per state, as OMPL's ``Point2DPlanning.py`` demo does.

For comparison with the exact polygon checks: OMPL's discrete motion
validator samples states along a motion and asks this checker about each, so
a motion can cut the corner of an occupied pixel (or pass between two pixels
touching at a corner) between samples. ``calls`` counts the lookups.
"""

from __future__ import annotations

import numpy as np
from ompl import base as ob

from ..maps.raster import RasterGrid

__all__ = ["RasterValidityChecker"]


class RasterValidityChecker(ob.StateValidityChecker):
    """Valid when the state lies in the grid and its pixel is free.

    Parameters
    ----------
    si : ob.SpaceInformation
    grid : array_like of bool, shape (H, W)
        True = occupied.
    origin, resolution, flip_y
        The pixel-to-world mapping of :func:`ptr_ompl.maps.raster.occupancy_to_polygons`
        (``flip_y=True`` for ROS maps). A state on an edge between pixels
        takes the pixel above/right of it (``floor``), as the demo's ``int()`` does
        for non-negative coordinates; the map's far border takes the last pixel.
    """

    def __init__(self, si, grid, *, origin=(0.0, 0.0), resolution=1.0, flip_y=False):
        super().__init__(si)
        self.grid = RasterGrid(np.asarray(grid, dtype=bool), (float(origin[0]), float(origin[1])), float(resolution),
                               bool(flip_y))
        self.calls = 0

    def isValid(self, state):
        self.calls += 1
        return self.grid.is_free(state[0], state[1])
