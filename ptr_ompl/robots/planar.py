"""Rigid robots over a polygon map: ``box W H`` (SE(2)) and ``car dubins|reeds RADIUS`` (a car-like box).

Both are checked exactly: the footprint (a box) against the map's free region with
shapely (:func:`~ptr_ompl.robots.footprint.box_footprint_test`); OMPL's
``DiscreteMotionValidator`` tests their motions. Start and goal are the map's,
with yaw 0. Their path length is a length in the map's units (SE(2)'s distance
adds half the yaw difference; a car's is the length of its Dubins or
Reeds-Shepp curve), so the map's optimum and taut string stay as a point
robot's bounds.
"""

from __future__ import annotations

import math

from ompl import base as ob

from ..adapters.setup import map_bounds
from ..errors import ParameterError
from .base import RobotScene
from .footprint import box_footprint_batch, box_footprint_test

__all__ = ["BoxRobot", "CarRobot", "make_box", "make_car", "CAR_MODELS"]

# the car's footprint in map steps (world.step): one step long, half a step wide
CAR_LENGTH_STEPS = 1.0
CAR_WIDTH_STEPS = 0.5
CAR_MODELS = {"dubins": "DubinsStateSpace", "reeds": "ReedsSheppStateSpace"}


def _length(text, what, usage):
    try:
        value = float(text)
    except (TypeError, ValueError):
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise ParameterError(f"--robot {usage}: {what} {text!r} must be a finite length > 0 (map units)")
    return value


def _need_map(world, usage):
    if world is None:
        raise ParameterError(f"--robot {usage} moves over a polygon map; give one with --maps")


class _PlanarRobot(RobotScene):
    """A box of ``length x width`` over ``world``, in the SE(2) space (or subclass) ``new_space()`` makes."""

    map_lengths = True

    def __init__(self, world, length, width, new_space):
        self.world = world
        self.length, self.width = float(length), float(width)
        self.units = world.units
        self.planner_range = float(world.step)
        self._new_space = new_space

    def make_space(self):
        space = self._new_space()
        space.setBounds(map_bounds(self.world))
        return space

    def make_state_test(self):
        footprint = box_footprint_test(self.world, self.length, self.width)
        return lambda state: footprint(state.getX(), state.getY(), state.getYaw())

    def make_batch_test(self):
        return box_footprint_batch(self.world, self.length, self.width)

    def start_goal(self):
        return (*self.world.start, 0.0), (*self.world.goal, 0.0)

    def check_query(self):
        """Raise ParameterError naming the start or goal where the footprint collides or leaves the map."""
        footprint = box_footprint_test(self.world, self.length, self.width)
        for what, values in zip(("start", "goal"), self.start_goal()):
            if not footprint(*values):
                raise ParameterError(f"--robot {self.kind}: the {self.length:g} x {self.width:g} {self.units} "
                                     f"footprint at the {what} ({values[0]:g}, {values[1]:g}, yaw 0) of "
                                     f"{self.world.name or 'the map'} collides or leaves the map")
        return self


class BoxRobot(_PlanarRobot):
    """``box W H``: SE(2) over the map, a ``W x H`` box centred at the state and rotated by its yaw."""

    def __init__(self, world, width, height):
        super().__init__(world, width, height, ob.SE2StateSpace)
        self.kind = f"box {width:g} {height:g}"
        self.space_name = f"SE2StateSpace (a {width:g} x {height:g} {self.units} box)"


class CarRobot(_PlanarRobot):
    """``car dubins|reeds RADIUS``: a car (a box one map step long, half a step wide) on Dubins or Reeds-Shepp curves.

    ``RADIUS`` is the turning radius in map units (20 px on the paper's maps, whose step is 30 px).
    Dubins: forward only, its distance and motions are not symmetric; Reeds-Shepp: forward and back.
    """

    def __init__(self, world, model, radius):
        step = float(world.step)
        space_class = ob.DubinsStateSpace if model == "dubins" else ob.ReedsSheppStateSpace
        super().__init__(world, CAR_LENGTH_STEPS * step, CAR_WIDTH_STEPS * step, lambda: space_class(float(radius)))
        self.model, self.radius = model, float(radius)
        self.kind = f"car {model} {radius:g}"
        self.space_name = (f"{CAR_MODELS[model]} (turning radius {radius:g} {self.units}; a "
                           f"{self.length:g} x {self.width:g} {self.units} car)")


def make_box(world, args):
    """The scene of ``--robot box W H`` (``args``: ``["W", "H"]``, map units)."""
    if len(args) != 2:
        raise ParameterError(f"--robot box takes two lengths W H; got {list(args)!r}")
    _need_map(world, "box W H")
    width, height = (_length(v, name, "box W H") for v, name in zip(args, ("W", "H")))
    return BoxRobot(world, width, height).check_query()


def make_car(world, args):
    """The scene of ``--robot car dubins|reeds RADIUS`` (``args``: ``["dubins", "20"]``)."""
    if len(args) != 2 or args[0] not in CAR_MODELS:
        raise ParameterError(f"--robot car takes a model ({' or '.join(CAR_MODELS)}) and a turning radius, "
                             f"e.g. car dubins 20; got {list(args)!r}")
    _need_map(world, "car")
    radius = _length(args[1], "RADIUS", f"car {args[0]} RADIUS")
    return CarRobot(world, args[0], radius).check_query()
