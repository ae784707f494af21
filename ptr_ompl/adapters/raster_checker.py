"""A raster StateValidityChecker: one pixel lookup per state, as OMPL's ``Point2DPlanning.py`` demo does.

For comparison with the exact polygon checks: OMPL's discrete motion
validator samples states along a motion and asks this checker about each, so
a motion can cut the corner of an occupied pixel (or pass between two pixels
touching at a corner) between samples. ``calls`` counts the lookups.
"""

from __future__ import annotations

import math

import numpy as np
from ompl import base as ob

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
        self._free = ~np.asarray(grid, dtype=bool)
        self._h, self._w = self._free.shape
        self._x0, self._y0 = float(origin[0]), float(origin[1])
        self._res = float(resolution)
        self._flip = bool(flip_y)
        self.calls = 0

    def isValid(self, state):
        self.calls += 1
        gx = (state[0] - self._x0) / self._res
        gy = (state[1] - self._y0) / self._res
        if not (0.0 <= gx <= self._w and 0.0 <= gy <= self._h):
            return False
        c = min(int(math.floor(gx)), self._w - 1)
        r = min(int(math.floor(gy)), self._h - 1)
        if self._flip:
            r = self._h - 1 - r
        return bool(self._free[r, c])
