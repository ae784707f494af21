"""The worlds and OMPL set-ups the reliability measurements share.

* :func:`thin_wall_world`: walls a discrete checker's samples can straddle.
* :func:`fan_world`: the worst case of Algorithm 1's repeated passes.
* :func:`plan_exact_path`: an RRT path planned with the exact checkers.
* :func:`space_information`: any space's state test behind OMPL's default discrete motion validator,
  counted or not (the studies' cost, counted in the checker as a user would, by the package's
  :class:`~ptr_ompl.adapters.CountingValidityChecker`);
* :func:`discrete_space_information`, :func:`counted_space_information`: a map so.
"""

from __future__ import annotations

import math

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from ptr_ompl.adapters import CountingValidityChecker, path_to_array
from ptr_ompl.errors import ParameterError
from ptr_ompl.maps import PolygonMap

__all__ = ["DEFAULT_PLAN_TIME", "DEFAULT_RESOLUTION", "MIN_FAN", "THIN_WALL_GAP", "thin_wall_world", "fan_world",
           "plan_exact_path", "space_information", "discrete_space_information",
           "counted_space_information"]

DEFAULT_PLAN_TIME = 2.0
DEFAULT_RESOLUTION = 0.01        # OMPL's default validity-checking resolution (share of the maximum extent)
MIN_FAN = 10
THIN_WALL_GAP = 80.0


# -- worlds --------------------------------------------------------------------------------------------

def thin_wall_world(thickness, *, size=600.0, walls=5, step=30.0):
    """A ``size`` square crossed by ``walls`` vertical walls ``thickness`` thick, gaps alternating ends.

    The path from the lower-left to the upper-right corner has to weave
    through the gaps, and every shortcut across a wall is a collision that a
    discrete checker misses when its samples straddle the wall.
    """
    obstacles = []
    for k in range(walls):
        x = size * (k + 1) / (walls + 1) - thickness / 2
        y0, y1 = (0.0, size - THIN_WALL_GAP) if k % 2 == 0 else (THIN_WALL_GAP, size)
        obstacles.append([(x, y0), (x + thickness, y0), (x + thickness, y1), (x, y1)])
    return PolygonMap(size, size, obstacles, (size * 0.05, size * 0.05), (size * 0.95, size * 0.95), step=step,
                      name=f"walls {thickness:g} px")


def fan_world(n, *, size=600.0, span=1.5 * math.pi):
    """A world and an ``n``-waypoint valid path on which Algorithm 1 needs ``n - 1`` passes.

    The goal sits at the centre; waypoints ``p_0 .. p_{n-2}`` lie on a circle
    around it, each seeing the goal and its neighbours, while a tiny square
    on every chord ``p_i p_{i+2}`` blocks it. A pass can then only delete
    the waypoint before the goal (the chord from its predecessor to the goal
    is free), and that deletion only frees the next triangle back, which the
    pass has already passed: one deletion per pass.

    Returns ``(world, points)``; ``points`` ends at the goal.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < MIN_FAN:
        raise ParameterError(f"fan size {n!r} must be an integer >= {MIN_FAN} (fewer leave chords too wide)")
    m = n - 1                                        # waypoints on the circle
    centre = np.array([size / 2, size / 2])
    radius = 0.4 * size
    dtheta = span / (m - 1)
    theta = np.arange(m) * dtheta
    circle = centre + radius * np.column_stack([np.cos(theta), np.sin(theta)])
    # the chord p_i p_{i+2} is radius * sin^2(dtheta/2) / cos(dtheta/2) inside the segments p_{i+1} p_{i+2}
    gap = radius * math.sin(dtheta / 2) ** 2 / math.cos(dtheta / 2)
    half = gap / 4
    obstacles = []
    for i in range(m - 2):
        a, b = circle[i], circle[i + 2]
        direction = math.atan2(*(b - a)[::-1])
        # the point of the chord at angle theta_{i+1} + dtheta/2: off every ray to the goal
        angle = theta[i + 1] + dtheta / 2
        r = radius * math.cos(dtheta) / math.cos(dtheta / 2)
        cx, cy = centre + r * np.array([math.cos(angle), math.sin(angle)])
        c, s = math.cos(direction), math.sin(direction)
        square = [(cx + half * (c * u - s * v), cy + half * (s * u + c * v))
                  for u, v in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        obstacles.append(square)
    points = [tuple(p) for p in circle] + [tuple(centre)]
    world = PolygonMap(size, size, obstacles, points[0], points[-1], name=f"fan {n}")
    return world, points


# -- OMPL set-ups ----------------------------------------------------------------------------------------

def plan_exact_path(world, *, time_limit=DEFAULT_PLAN_TIME):
    """An RRT path (range ``world.step``) planned with the exact checkers, as an (n, 2) array; None if none."""
    ss = world.simple_setup()
    planner = og.RRT(ss.getSpaceInformation())
    planner.setRange(world.step)
    ss.setPlanner(planner)
    ss.solve(time_limit)
    if not ss.haveExactSolutionPath():
        return None
    return path_to_array(ss.getSolutionPath())


def space_information(space, test, resolution, *, counted=False):
    """``(si, checker)``: ``test(state)`` behind OMPL's default discrete motion validator at ``resolution``, set up.

    With ``counted``, ``checker`` is a :class:`~ptr_ompl.adapters.CountingValidityChecker` around ``test``
    (``calls``, ``seconds``, ``reset()``); else ``test`` itself.
    """
    si = ob.SpaceInformation(space)
    checker = CountingValidityChecker(si, test) if counted else test
    si.setStateValidityChecker(checker)
    si.setStateValidityCheckingResolution(resolution)
    si.setup()
    return si, checker


def discrete_space_information(world, resolution):
    """R^2 over ``world``: ``world.is_free`` as a Python validity callback behind OMPL's default discrete motion
    validator at ``resolution``."""
    return _world_space_information(world, resolution, counted=False)[0]


def counted_space_information(world, resolution):
    """Like :func:`discrete_space_information`, the test counted: ``(si, checker)`` (:func:`space_information`)."""
    return _world_space_information(world, resolution, counted=True)


def _world_space_information(world, resolution, *, counted):
    def free(state):
        return world.is_free((state[0], state[1]))

    # the exact set-up's space, in a SpaceInformation of its own: that one gets OMPL's default validator
    return space_information(world.simple_setup().getStateSpace(), free, resolution, counted=counted)
