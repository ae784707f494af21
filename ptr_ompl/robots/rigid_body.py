"""A rigid body in SE(3): a 0.6 x 0.1 x 0.1 rod that must pass a small square window in a wall.

The room is the box ``ROOM_LOW .. ROOM_HIGH`` (metres); a wall ``WALL_THICKNESS``
thick stands across it at x = 0, pierced by a square window ``WINDOW`` wide
centred at (y, z) = (0, 0); a pillar stands on the start side, off the window's axis. The rod's
cross-section (0.1 x 0.1) fits the window with 0.1 to spare on each side, so
it passes only roughly end-on (tilted at most about 50 degrees, centred). Start and goal
lie on either side of the wall, the rod lying across the room; the straight
motion between them hits the pillar and the wall.

The state test is exact: the rod (an oriented box) must lie inside the room
(its axis-aligned extent, ``|R| @ half``, within the room's walls) and be
separated from every obstacle box by one of the 15 axes of the
separating-axis theorem (Gottschalk et al. 1996; Ericson, *Real-Time Collision
Detection*, 4.4.1). Touching counts as a collision. In pure Python: one box at
a time is cheaper than numpy's per-call overhead.

>>> scene = RodThroughWindow()
>>> space = scene.make_space()
>>> test = scene.make_state_test()
>>> from ompl import base as ob
>>> from ptr_ompl.adapters import state_writer
>>> si = ob.SpaceInformation(space)
>>> state = si.allocState()
>>> write = state_writer(space)
>>> write(state, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0))      # in the window, end-on
>>> test(state)
True
>>> write(state, (0.0, 0.0, 0.0, 0.0, 0.0, 0.7071067811865476, 0.7071067811865476))   # sideways
>>> test(state)
False
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from ompl import base as ob

from .base import RobotScene

__all__ = ["OBSTACLES", "ROD_HALF", "ROOM_HIGH", "ROOM_LOW", "RodThroughWindow", "rod_is_free"]

ROD_HALF = (0.3, 0.05, 0.05)                    # half extents of the 0.6 x 0.1 x 0.1 rod, body x along its length
ROOM_LOW, ROOM_HIGH = (-1.0, -0.75, -0.75), (1.0, 0.75, 0.75)
WALL_THICKNESS = 0.1
WINDOW = 0.3                                    # the window's side: the rod's 0.1 cross-section with 0.1 either side


def _box(low, high):
    """``(centre, half extents)`` of the axis-aligned box ``low .. high``."""
    return (tuple((a + b) / 2 for a, b in zip(low, high)), tuple((b - a) / 2 for a, b in zip(low, high)))


_W, _H = WALL_THICKNESS / 2, WINDOW / 2
OBSTACLES = (
    _box((-_W, ROOM_LOW[1], ROOM_LOW[2]), (_W, -_H, ROOM_HIGH[2])),     # the wall left of the window
    _box((-_W, _H, ROOM_LOW[2]), (_W, ROOM_HIGH[1], ROOM_HIGH[2])),     # right of it
    _box((-_W, -_H, ROOM_LOW[2]), (_W, _H, -_H)),                        # below it
    _box((-_W, -_H, _H), (_W, _H, ROOM_HIGH[2])),                        # above it
    _box((-0.6, 0.12, ROOM_LOW[2]), (-0.4, 0.45, ROOM_HIGH[2])),         # a pillar between the start and the window
)

# start: the rod lying along y, left of the pillar; goal: along z, beyond the wall and off to the other side
START = (-0.7, 0.35, 0.2, 0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))
GOAL = (0.6, -0.35, -0.2, 0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5))
_EPS = 1e-12                                    # keeps a cross-product axis of parallel edges from reading as free


def _rotation(qx, qy, qz, qw):
    """Rows of the rotation matrix of a unit quaternion: ``R[i][j]`` = world axis i . body axis j."""
    return ((1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)),
            (2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)),
            (2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)))


def _separated(c, r, extent, box):
    """True when the rod (centre ``c``, rotation rows ``r``, world extent) and the axis-aligned ``box`` are apart."""
    (b0, b1, b2), (e0, e1, e2) = box
    t0, t1, t2 = b0 - c[0], b1 - c[1], b2 - c[2]
    # the three world axes: the rod's axis-aligned extent against the box
    if abs(t0) > extent[0] + e0 or abs(t1) > extent[1] + e1 or abs(t2) > extent[2] + e2:
        return True
    a0, a1, a2 = ROD_HALF
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r
    q00, q01, q02 = abs(r00) + _EPS, abs(r01) + _EPS, abs(r02) + _EPS
    q10, q11, q12 = abs(r10) + _EPS, abs(r11) + _EPS, abs(r12) + _EPS
    q20, q21, q22 = abs(r20) + _EPS, abs(r21) + _EPS, abs(r22) + _EPS
    # the rod's three axes (column j of r is body axis j in world coordinates)
    if abs(t0 * r00 + t1 * r10 + t2 * r20) > a0 + e0 * q00 + e1 * q10 + e2 * q20:
        return True
    if abs(t0 * r01 + t1 * r11 + t2 * r21) > a1 + e0 * q01 + e1 * q11 + e2 * q21:
        return True
    if abs(t0 * r02 + t1 * r12 + t2 * r22) > a2 + e0 * q02 + e1 * q12 + e2 * q22:
        return True
    # the nine cross products world axis i x body axis j, written out as in Ericson's listing (no per-axis call)
    # i = x: axis (0, -u_z, u_y) for body axis u = column j
    if abs(t2 * r10 - t1 * r20) > e1 * q20 + e2 * q10 + a1 * q02 + a2 * q01:
        return True
    if abs(t2 * r11 - t1 * r21) > e1 * q21 + e2 * q11 + a0 * q02 + a2 * q00:
        return True
    if abs(t2 * r12 - t1 * r22) > e1 * q22 + e2 * q12 + a0 * q01 + a1 * q00:
        return True
    # i = y: axis (u_z, 0, -u_x)
    if abs(t0 * r20 - t2 * r00) > e0 * q20 + e2 * q00 + a1 * q12 + a2 * q11:
        return True
    if abs(t0 * r21 - t2 * r01) > e0 * q21 + e2 * q01 + a0 * q12 + a2 * q10:
        return True
    if abs(t0 * r22 - t2 * r02) > e0 * q22 + e2 * q02 + a0 * q11 + a1 * q10:
        return True
    # i = z: axis (-u_y, u_x, 0)
    if abs(t1 * r00 - t0 * r10) > e0 * q10 + e1 * q00 + a1 * q22 + a2 * q21:
        return True
    if abs(t1 * r01 - t0 * r11) > e0 * q11 + e1 * q01 + a0 * q22 + a2 * q20:
        return True
    return abs(t1 * r02 - t0 * r12) > e0 * q12 + e1 * q02 + a0 * q21 + a1 * q20


def rod_is_free(x, y, z, qx, qy, qz, qw, obstacles=OBSTACLES):
    """True when the rod at ``(x, y, z)``, turned by the quaternion, lies in the room and touches no obstacle."""
    n = qx * qx + qy * qy + qz * qz + qw * qw
    if n == 0.0:
        return False
    if n != 1.0:
        n = 1.0 / math.sqrt(n)
        qx, qy, qz, qw = qx * n, qy * n, qz * n, qw * n
    r = _rotation(qx, qy, qz, qw)
    a0, a1, a2 = ROD_HALF
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r
    ex = abs(r00) * a0 + abs(r01) * a1 + abs(r02) * a2
    ey = abs(r10) * a0 + abs(r11) * a1 + abs(r12) * a2
    ez = abs(r20) * a0 + abs(r21) * a1 + abs(r22) * a2
    if (x - ex < ROOM_LOW[0] or x + ex > ROOM_HIGH[0] or y - ey < ROOM_LOW[1] or y + ey > ROOM_HIGH[1]
            or z - ez < ROOM_LOW[2] or z + ez > ROOM_HIGH[2]):
        return False
    c, extent = (x, y, z), (ex, ey, ez)
    for box in obstacles:
        if not _separated(c, r, extent, box):
            return False
    return True


class RodThroughWindow(RobotScene):
    """The scene: an SE(3) space over the room, the rod's exact state test, a start and a goal.

    Attributes ``kind``, ``space_name``, ``units`` and ``planner_range``
    (None: OMPL's default range) describe it to a study's report.
    """

    kind = "rod"
    space_name = "SE3StateSpace: a 0.6 x 0.1 x 0.1 rod through a window"
    units = "m"
    planner_range: float | None = None

    def make_space(self) -> ob.StateSpace:
        """A new ``ob.SE3StateSpace`` whose position bounds are the room's."""
        space = ob.SE3StateSpace()
        bounds = ob.RealVectorBounds(3)
        for k in range(3):
            bounds.setLow(k, ROOM_LOW[k])
            bounds.setHigh(k, ROOM_HIGH[k])
        space.setBounds(bounds)
        return space

    def make_state_test(self) -> Callable[[ob.State], bool]:
        """``test(state)``: the exact rod test of an SE(3) state (:func:`rod_is_free`)."""
        def test(state):
            r = state.rotation()
            return rod_is_free(state.getX(), state.getY(), state.getZ(), r.x, r.y, r.z, r.w)
        return test

    def start_goal(self) -> tuple[Sequence[float], Sequence[float]]:
        """``(start, goal)`` as ``(x, y, z, qx, qy, qz, qw)``, unit quaternions."""
        return START, GOAL

    def tip_xy(self, rows) -> np.ndarray:
        """The rod's centre ``(x, y)`` per row of ``(x, y, z, qx, qy, qz, qw)``: an ``(n, 2)`` array for plots."""
        rows = np.asarray(rows, dtype=float).reshape(-1, 7)
        return rows[:, :2].copy()
