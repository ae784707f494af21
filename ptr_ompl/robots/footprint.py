"""The exact footprint test of a rigid box moving in the plane, shared by the box and the car."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["box_footprint_test", "box_footprint_batch"]


def _corners_and_free(world, length, width):
    import shapely

    corners = np.array([(-length / 2, -width / 2), (length / 2, -width / 2), (length / 2, width / 2),
                        (-length / 2, width / 2)])
    free = world.free_region
    shapely.prepare(free)
    return corners, free


def box_footprint_test(world, length, width):
    """``test(x, y, yaw)``: the ``length x width`` box centred at (x, y), rotated by yaw, lies in the free region.

    Exact (shapely ``covers`` on the map's prepared free region), not sampled: a box that grazes an
    obstacle's corner between two of its own corners is caught.
    """
    import shapely

    corners, free = _corners_and_free(world, length, width)

    def test(x, y, yaw):
        c, s = math.cos(yaw), math.sin(yaw)
        ring = corners @ np.array([[c, s], [-s, c]]) + (x, y)
        return bool(free.covers(shapely.polygons(ring)))

    return test


def box_footprint_batch(world, length, width):
    """``test(rows)``: :func:`box_footprint_test` for the ``(n, 3)`` rows ``x, y, yaw`` at once (a bool array).

    The same corners and the same ``covers`` predicate, one vectorized GEOS call for all rows.
    """
    import shapely

    corners, free = _corners_and_free(world, length, width)

    def test(rows):
        rows = np.asarray(rows, dtype=float).reshape(-1, 3)
        c, s = np.cos(rows[:, 2:3]), np.sin(rows[:, 2:3])
        x = corners[:, 0] * c - corners[:, 1] * s + rows[:, 0:1]
        y = corners[:, 0] * s + corners[:, 1] * c + rows[:, 1:2]
        return shapely.covers(free, shapely.polygons(np.stack([x, y], axis=2)))

    return test
