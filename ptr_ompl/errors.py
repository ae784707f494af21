"""The exceptions ptr_ompl raises.

Every error the project raises on bad input is a :class:`PtrOmplError`; the
ones about user-supplied values are also :class:`ValueError`, so code that
already catches ``ValueError`` keeps working. Messages name the offending
value and the rule it broke.
"""

__all__ = ["PtrOmplError", "MapError", "PathError", "ParameterError", "StateSpaceError", "RobotError", "MoveItError"]


class PtrOmplError(Exception):
    """Base class of every exception raised by ptr_ompl."""


class MapError(PtrOmplError, ValueError):
    """A map (file, polygon, start or goal) breaks a rule of the map format."""


class PathError(PtrOmplError, ValueError):
    """A path given to a post-processor cannot be processed (NaN, collision, wrong space)."""


class StateSpaceError(PtrOmplError, ValueError):
    """A state space or SpaceInformation does not offer what an operation needs."""


class ParameterError(PtrOmplError, ValueError):
    """An option passed to a ptr_ompl function is out of its range (negative clearance, ...)."""


class RobotError(PtrOmplError, ValueError):
    """A robot scene cannot be built: a URDF file that is missing or unreadable, a start or goal configuration in collision."""


class MoveItError(RobotError):
    """A MoveIt planning scene or motion-plan request (or a problem set of them) that cannot be used.

    The message names the file (a tar archive's member as ``archive:member``) and the field, e.g.
    ``scene0001.yaml: world.collision_objects[2].primitives[0].dimensions: a box takes 3 values, got 2``.
    """
