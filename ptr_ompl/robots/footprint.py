"""The exact footprint test of a rigid box moving in the plane, shared by the box and the car."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["box_footprint_test"]


def box_footprint_test(world, length, width):
    """``test(x, y, yaw)``: the ``length x width`` box centred at (x, y), rotated by yaw, lies in the free region.

    Exact (shapely ``covers`` on the map's prepared free region), not sampled: a box that grazes an
    obstacle's corner between two of its own corners is caught.
    """
    import shapely

    corners = np.array([(-length / 2, -width / 2), (length / 2, -width / 2), (length / 2, width / 2),
                        (-length / 2, width / 2)])
    free = world.free_region
    shapely.prepare(free)

    def test(x, y, yaw):
        c, s = math.cos(yaw), math.sin(yaw)
        ring = corners @ np.array([[c, s], [-s, c]]) + (x, y)
        return bool(free.covers(shapely.polygons(ring)))

    return test
